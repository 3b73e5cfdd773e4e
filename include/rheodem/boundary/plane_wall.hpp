// rheodem/boundary/plane_wall.hpp — a flat wall of infinite mass, normal to one axis.
//
// Particles live on the `side` of the plane (+1: coordinate > position). The wall has its own
// contact parameters of the simulation's law (Table 3.2 gives walls other damping than
// particles) and a velocity: its component along the normal moves the plane, the tangential
// components shear the particles. Contacts use the particle law with a_j = ∞, m_eff = m_i and
// d = 2 a_i in f(δ/d) (the wall is the mirror image of the particle; contact/wall_loop.hpp). The
// force the particles exert on the wall is accumulated every step (few walls, one add per
// touching particle) so wall stresses can be measured at any time.
#pragma once

#include <cmath>

#include "rheodem/contact/spring_dashpot.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/core/vec3.hpp"

namespace rheodem::boundary {

template <class Params>
struct basic_plane_wall {
  using params_type = Params;
  int axis = 2;        // 0, 1, 2 for a wall normal to x, y, z
  double position = 0; // plane coordinate along axis
  int side = +1;       // +1: particles above the plane, −1: below
  vec3 velocity{};     // lab velocity of the wall
  Params params{};

  void validate() const {
    if (axis < 0 || axis > 2) throw domain_error("wall axis", axis, "0, 1 or 2");
    if (side != 1 && side != -1) throw domain_error("wall side", side, "+1 or -1");
    detail::require_finite("wall position", position);
    params.validate("wall");
  }
  /// Unit normal pointing into the particle side.
  vec3 normal() const noexcept {
    vec3 n{};
    n[axis] = side;
    return n;
  }
  /// Signed distance from the plane to x, positive on the particle side.
  double gap(const vec3& x) const noexcept { return side * (x[axis] - position); }
  void advance(double dt) noexcept { position += velocity[axis] * dt; }
};

/// The wall of the spring–dashpot laws.
using plane_wall = basic_plane_wall<contact::spring_dashpot_params>;

}  // namespace rheodem::boundary
