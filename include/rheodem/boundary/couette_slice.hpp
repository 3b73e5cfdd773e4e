// rheodem/boundary/couette_slice.hpp — the walled Couette slice of thesis §3.2, Fig. 3.2.
//
// A representative slice of the annular shear gap, curvature ignored:
//   x  periodic (the azimuthal direction), length L_x;
//   y  the gap: flat frictional walls at y = 0 (moving with v_x: the shear) and y = L; both
//      y-walls also move with v_z along +z (continuous mode: mimics the axial through-flow; v_z = 0
//      is batch mode);
//   z  a flat frictional floor at z = 0, gravity along −z, open top ("shrink wrap" in LAMMPS: no
//      top wall, the bed expands or compacts freely).
// It is composed from existing pieces: an orthogonal_box<true, false, false> (periodic in x only;
// its y and z extents only lay out the neighbour grid — particles above the grid's top fall into
// its top cells, so the grid height is a performance choice, not a confinement) and three
// plane_walls, each with its own contact parameters (Table 3.2: wall γ_t = 20 while particle
// γ_t = 0). Wall velocities along y are zero, so the walls never move their planes; their
// tangential velocities only enter the relative contact velocity.
//
// Stresses on the moving wall (compression positive, docs/physics.md Conventions; the thesis' "force acting on the
// inner wall divided by the bed's cross-section considering its expansion or compaction"):
//   τ_w = −F_x / (L_x H),   σ_w = −F_y / (L_x H),
// with F the force of the particles on the wall (simulation::wall_force) and H the current bed
// height. The wall moves along +x and the bed resists, so F_x < 0 and τ_w > 0; the bed pushes
// the wall towards −y, so σ_w > 0.
#pragma once

#include <array>
#include <cstddef>

#include "rheodem/boundary/periodic_box.hpp"
#include "rheodem/boundary/plane_wall.hpp"
#include "rheodem/contact/spring_dashpot.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/core/vec3.hpp"

namespace rheodem::boundary {

/// The box of the slice: periodic along x only.
using couette_box = orthogonal_box<true, false, false>;

/// The box of the closed gap: periodic along x and z.
using closed_gap_box = orthogonal_box<true, false, true>;

/// Shear and normal stress on a y-wall, compression positive.
struct wall_stress {
  double shear = 0;   // τ_w
  double normal = 0;  // σ_w
};

struct couette_slice {
  // Wall indices in simulation::walls / wall_force.
  static constexpr std::size_t moving_wall = 0;  // y = 0, velocity (v_x, 0, v_z)
  static constexpr std::size_t fixed_wall = 1;   // y = L, velocity (0, 0, v_z)
  static constexpr std::size_t floor_wall = 2;   // z = 0, at rest
  static constexpr std::size_t wall_count = 3;
  static constexpr std::size_t closed_wall_count = 2;  // closed gap: the two y-walls only

  double length_x = 14;     // L_x, periodic
  double gap = 14;          // L, distance between the y-walls
  double grid_height = 28;  // z extent of the neighbour grid (choose it above the bed)
  double vx = 0;            // moving-wall speed along +x (nominal shear rate v_x / L)
  double vz = 0;            // both y-walls along +z (0: batch mode)
  double length_z = 0;      // > 0: closed gap, periodic along z with this length (no floor)
  contact::spring_dashpot_params side_wall{};  // the two y-walls
  contact::spring_dashpot_params floor{};      // the z = 0 floor

  void validate() const {
    detail::require_positive("length_x", length_x);
    detail::require_positive("gap", gap);
    detail::require_positive("grid_height", grid_height);
    detail::require_finite("vx", vx);
    detail::require_finite("vz", vz);
    detail::require_non_negative("length_z", length_z);
    side_wall.validate("side wall");
    floor.validate("floor");
  }

  bool closed() const noexcept { return length_z > 0; }

  couette_box box() const { return couette_box({0, 0, 0}, {length_x, gap, grid_height}); }
  closed_gap_box closed_box() const { return closed_gap_box({0, 0, 0}, {length_x, gap, length_z}); }

  /// The three walls, in the index order above, with the current velocities.
  std::array<plane_wall, wall_count> walls() const {
    std::array<plane_wall, wall_count> w{};
    w[moving_wall] = {1, 0.0, +1, {vx, 0, vz}, side_wall};
    w[fixed_wall] = {1, gap, -1, {0, 0, vz}, side_wall};
    w[floor_wall] = {2, 0.0, +1, {0, 0, 0}, floor};
    return w;
  }

  double nominal_shear_rate() const noexcept { return vx / gap; }

  /// Stresses on a y-wall from the force the particles exert on it, for bed height H.
  /// `wall` is moving_wall or fixed_wall; the fixed wall's outward normal is +y, hence the sign.
  wall_stress stress(std::size_t wall, const vec3& force_on_wall, double bed_height) const {
    detail::require_positive("bed height", bed_height);
    const double area = length_x * bed_height;
    // Moving wall: the bed drags it back (−x) and pushes it to −y. Fixed wall: the bed drags it
    // forward (+x) and pushes it to +y. The sign flip makes τ and σ positive on both.
    const double s = wall == fixed_wall ? -1.0 : 1.0;
    return {-s * force_on_wall.x / area, -s * force_on_wall.y / area};
  }

  /// Install box and walls: three walls (floor, open top) or, for the closed gap, two.
  template <class Sys>
  void install(Sys& s) const {
    static_assert(Sys::n_walls == wall_count || Sys::n_walls == closed_wall_count,
                  "the Couette slice needs a simulation with features<scene_features{.walls = 3, ...}> (2 walls for the closed gap)");
    validate();
    const auto w = walls();
    if constexpr (Sys::n_walls == wall_count) {
      if (closed()) throw configuration_error("couette_slice: a closed gap (length_z > 0) needs a two-wall simulation");
      s.box = box();
      s.walls = w;
    } else {
      if (!closed()) throw configuration_error("couette_slice: a two-wall simulation needs a closed gap (length_z > 0)");
      s.box = closed_box();
      s.walls = {w[moving_wall], w[fixed_wall]};
    }
  }

  /// Set the wall velocities (e.g. start shearing a settled bed) without touching the rest.
  template <class Sys>
  void set_motion(Sys& s, double vx_, double vz_) {
    static_assert(Sys::n_walls == wall_count || Sys::n_walls == closed_wall_count,
                  "the Couette slice needs a simulation with features<scene_features{.walls = 3, ...}> (2 walls for the closed gap)");
    detail::require_finite("vx", vx_);
    detail::require_finite("vz", vz_);
    vx = vx_;
    vz = vz_;
    s.walls[moving_wall].velocity = {vx, 0, vz};
    s.walls[fixed_wall].velocity = {0, 0, vz};
  }
};

}  // namespace rheodem::boundary
