// rheodem/boundary/lees_edwards.hpp — homogeneous simple shear u_x = γ̇ (y − y_c):
// Lees–Edwards images with SLLOD peculiar velocities (thesis §4.3; Lois et al. 2005).
//
// The box is periodic in x, y, z. The y-image above the box slides by +offset in x, with
// offset = γ̇ L_y t, and moves with +γ̇ L_y in x. Particles carry *peculiar* velocities c (lab
// velocity minus the streaming velocity γ̇ (y − y_c) x̂, y_c the box centre, so the lab frame has
// no net momentum); the integrators add the SLLOD terms ṙ = c + γ̇ (y − y_c) x̂, ċ = F/m − γ̇ c_y x̂.
// A particle crossing y keeps its peculiar velocity and is shifted by ∓offset in x — that is the
// Lees–Edwards velocity jump ∓γ̇ L_y in the lab frame, automatically.
//
// For a pair, the lab relative velocity is c_i − c_j + γ̇ r_ij,y x̂ whatever the image, so the
// force loop needs only `relative_streaming_velocity(r_ij)`.
// The offset is kept continuous between neighbour-list rebuilds (so stored images stay valid) and
// folded back into [−L_x/2, L_x/2) at each rebuild.
#pragma once

#include <array>
#include <cmath>

#include "rheodem/boundary/image.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/core/vec3.hpp"

namespace rheodem::boundary {

struct lees_edwards {
  static constexpr std::array<bool, 3> periodic{true, true, true};
  static constexpr bool sheared = true;
  static constexpr const char* name = "lees_edwards";

  vec3 lo{0, 0, 0};
  vec3 hi{1, 1, 1};
  double gdot = 0;    // shear rate γ̇ = du_x/dy
  double offset = 0;  // x-shift of the upper y-image, continuous between rebuilds
  double strain = 0;  // accumulated γ̇ t

  lees_edwards() = default;
  lees_edwards(const vec3& lo_, const vec3& hi_, double shear_rate)
      : lo(lo_), hi(hi_), gdot(shear_rate) {
    for (int a = 0; a < 3; ++a)
      if (!(hi[a] > lo[a])) throw domain_error("box length", hi[a] - lo[a], "> 0");
    detail::require_finite("shear rate", shear_rate);
  }

  vec3 length() const noexcept { return hi - lo; }
  double volume() const noexcept { const vec3 L = length(); return L.x * L.y * L.z; }
  double shear_rate() const noexcept { return gdot; }
  double y_centre() const noexcept { return 0.5 * (lo.y + hi.y); }
  /// The streaming (mean) velocity at height y.
  vec3 streaming_velocity(double y) const noexcept { return {gdot * (y - y_centre()), 0, 0}; }

  vec3 image_shift(pair_image s) const noexcept {
    const vec3 L = length();
    return {s.sx * L.x + s.sy * offset, s.sy * L.y, s.sz * L.z};
  }
  double y_image_x_offset() const noexcept { return offset; }
  vec3 relative_streaming_velocity(const vec3& r) const noexcept { return {gdot * r.y, 0, 0}; }

  void wrap(vec3& x, vec3& /*peculiar v: unchanged*/) const noexcept {
    const vec3 L = length();
    const double ny = std::floor((x.y - lo.y) / L.y);
    x.y -= ny * L.y;
    x.x -= ny * offset;
    x.x -= L.x * std::floor((x.x - lo.x) / L.x);
    x.z -= L.z * std::floor((x.z - lo.z) / L.z);
    for (int a = 0; a < 3; ++a)
      if (x[a] >= hi[a]) x[a] = lo[a];
  }
  void advance(double dt) noexcept {
    offset += gdot * length().y * dt;
    strain += gdot * dt;
  }
  /// Fold the offset into [−L_x/2, L_x/2) before a neighbour build: then every pair vector
  /// x_i − x_j − s_y·offset lies within 1.5 L_x, so the images of listed pairs have |s_x| ≤ 1
  /// (the force loop tabulates the image shifts). Between rebuilds the offset grows on
  /// continuously and the stored images stay valid.
  void on_rebuild() noexcept {
    const double Lx = length().x;
    offset -= Lx * std::floor(offset / Lx + 0.5);
  }
};

}  // namespace rheodem::boundary
