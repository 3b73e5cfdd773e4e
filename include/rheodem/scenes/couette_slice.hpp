// rheodem/scenes/couette_slice.hpp — the thesis' Couette-slice scene (§3.2, Fig. 3.2,
// Tables 3.1–3.2): contact and wall parameters, set-up, settling, the closed gap's compression and
// the start of the shear. Its parameters are in scenes/couette_slice_params.hpp, its measurements
// (couette_sampler, couette_series) in measure/couette_measurements.hpp, which this header includes
// so that code written before the split still compiles.
//
// Gravity scaling (Table 3.1): d = m = g = 1, so t0 = sqrt(d/g), velocities in sqrt(g d), forces in
// m g and stresses in m g/d² are the numbers the code holds. Table 3.2 maps onto the parameters as
//   particle density 1.91 m/d³      = 6/π (unit diameter and mass)
//   k_n = 2e5 m g/d, k_t = 2/7 k_n  particles and walls alike
//   γ_n = 40 /t0                    from e = 0.9 through (A.9)–(A.10) with m_eff = m/2: 42.4
//                                   (Table 3.2's 40 is that value rounded: it gives e = 0.905);
//                                   the walls get the same γ_n value, as in the table
//   γ_t = 0 (particles), 20 (walls)
//   μ_p = 0.19, μ_w = 1.0           all walls, floor included ("all the walls ... 1.0", §3.2)
//   dt = 1e-4 t0                    = t_c/50 = 9.94e-5 t0
//   3348 particles                  ν0 L_x L H0 / (π/6) with L_x = L = H0 = 14 and ν0 = 0.64
//
// Set-up: N = ν0 L_x L H0 / (π/6) particles (ν0 is the nominal initial solid fraction of the
// L_x × L × H0 fill: 3348 ≈ 0.64 × 14³/(π/6) in Table 3.2), packed, then settled under gravity
// with friction on and the walls at rest until the kinetic energy per particle is below a bound;
// then the walls start moving (start_shear). A walled box cannot hold a random packing at
// ν0 = 0.64 (the flat walls leave voids in the first layer; random close packing is ≈ 0.64 in
// bulk), and make_packing in a walled box does not converge (its FIRE relaxation keeps the
// velocity of particles clamped at a wall, measured: max δ/d ≈ 0.9 in a 6³ box at ν = 0.55). So the
// fill is a make_packing in a *periodic* L_x × (L − d) × H' box at ν_fill = min(ν0, fill_fraction),
// shifted by one radius in y and z: every centre is then at least a radius from the walls and the
// floor, pairs that touched only through the periodic y and z faces simply open up, and
// H' = ν0 L H0 / (ν_fill (L − d)) keeps N. The bed collapses onto the floor while settling and
// then compacts under its weight and dilates under shear (the thesis: "the solid volume fraction
// no longer remains uniform").
//
// Closed gap (`closed`; thesis Fig. 4.1/B.1, the wall shear of Volfson et al. 2003): no gravity,
// no floor, z periodic with L_z = H0, so ν0 is the solid fraction of the whole run (N spheres in
// L_x × L × L_z, wall-excluded volume included, as in a fixed-volume simulation). The fill is a
// periodic packing at ν_fill = min(ν0 L/(L − d), fill_fraction) in L_x × L'' × L_z with
// L'' = ν0 L/ν_fill, shifted by one radius in y, the fixed wall starting at L'' + d ≥ L; that wall
// then moves in at compress_speed to y = L with friction off (a frictional assembly jams near
// ν ≈ 0.58 and could not be compressed to 0.62), the bed relaxes frictionless for compress_relax,
// and friction is switched on when the shear starts. Stresses and profiles use H = L_z.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "rheodem/boundary/couette_slice.hpp"
#include "rheodem/contact/collision.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/core/message.hpp"
#include "rheodem/core/packing.hpp"
#include "rheodem/core/units.hpp"
#include "rheodem/measure/couette_measurements.hpp"  // the measurements, formerly defined here
#include "rheodem/scenes/couette_slice_params.hpp"
#include "rheodem/simulation.hpp"

namespace rheodem::scenes {

/// Particle–particle contact parameters (Table 3.2) for unit diameter and mass.
inline contact::spring_dashpot_params couette_particle_contact(const couette_slice_params& p) {
  contact::spring_dashpot_params c;
  c.kn = p.kn;
  c.kt = contact::default_kt(p.kn);
  c.gamma_n = p.e == 1.0 ? 0.0 : contact::gamma_n_from_restitution(p.e, p.kn, 0.5);
  c.gamma_t = 0;
  c.mu = p.mu;
  return c;
}

/// Wall (and floor) contact parameters (Table 3.2).
inline contact::spring_dashpot_params couette_wall_contact(const couette_slice_params& p) {
  contact::spring_dashpot_params c = couette_particle_contact(p);
  if (p.wall_gamma_n) c.gamma_n = *p.wall_gamma_n;
  c.gamma_t = p.wall_gamma_t;
  c.mu = p.mu_wall;
  return c;
}

/// The slice's geometry for these parameters, walls at rest (the settling configuration).
inline boundary::couette_slice couette_geometry(const couette_slice_params& p) {
  boundary::couette_slice g;
  g.length_x = p.length_x;
  g.gap = p.gap;
  // Grid above the fill: shear dilates the bed by a few per cent; the grid only has to cover
  // the bulk (particles above it are binned into its top cells, still correctly).
  g.grid_height = 1.5 * p.fill_height + 2;
  if (p.closed) g.length_z = p.fill_height;
  g.side_wall = couette_wall_contact(p);
  g.floor = couette_wall_contact(p);
  return g;
}

/// Translational kinetic energy Σ m v²/2 (lab frame: the walls are at rest while settling) of the
/// particles this process owns (all of them on one process; ghosts are their owners' to count).
inline double translational_kinetic_energy(const particles& p) {
  double k = 0;
  for (std::size_t i = 0; i < p.n_owned(); ++i) k += 0.5 * p.mass[i] * norm2(p.velocity[i]);
  return k;
}

/// The same per particle over the whole system (every MPI rank gets it; a collective there).
template <class Sys>
double kinetic_energy_per_particle(const Sys& s) {
  return s.domain.sum(translational_kinetic_energy(s.parts)) / s.domain.sum(static_cast<double>(s.parts.n_owned()));
}

/// Build (but do not initialize) the scene: packing, contact and wall parameters, gravity, dt.
/// Returns the geometry (walls at rest; start_shear sets them moving after settling).
template <class Sys>
boundary::couette_slice setup_couette_slice(Sys& s, const couette_slice_params& p,
                                            packing_report* report = nullptr) {
  static_assert(Sys::features_type::gravity || Sys::n_walls == boundary::couette_slice::closed_wall_count,
                "the open-top Couette slice needs gravity (features<scene_features{.walls = 3, .gravity = true}>)");
  p.validate();
  const boundary::couette_slice g = couette_geometry(p);
  s.contact = couette_particle_contact(p);
  s.nlist.skin = p.skin;
  if (p.closed) {
    if constexpr (Sys::features_type::gravity) s.gravity.g = {0, 0, 0};
    const double nu_fill = std::min(p.nu0 * p.gap / (p.gap - 1), p.fill_fraction);
    const double width_fill = p.nu0 * p.gap / nu_fill;  // L'' (centres), ≥ L − d
    packing_params pp;
    pp.solid_fraction = nu_fill;
    pp.seed = p.seed;
    s.parts = make_packing(boundary::periodic_box({0, 0, 0}, {p.length_x, width_fill, p.fill_height}), pp, report);
    for (auto& x : s.parts.position) x.y += 0.5;
    boundary::couette_slice start = g;  // the fixed wall (and the grid) at L'' + d until compressed
    start.gap = width_fill + 1;
    start.install(s);
    s.dt = s.collision_time() / p.dt_fraction;
    return g;
  }
  // The periodic fill box (see the header comment), shifted by one radius into the slice.
  const double nu_fill = std::min(p.nu0, p.fill_fraction);
  const double gap_fill = p.gap - 1;
  const double height_fill = p.nu0 * p.gap * p.fill_height / (nu_fill * gap_fill);
  packing_params pp;
  pp.solid_fraction = nu_fill;
  pp.seed = p.seed;
  s.parts = make_packing(boundary::periodic_box({0, 0, 0}, {p.length_x, gap_fill, height_fill}), pp, report);
  for (auto& x : s.parts.position) {
    x.y += 0.5;
    x.z += 0.5;
  }
  g.install(s);
  if constexpr (Sys::features_type::gravity) s.gravity.g = {0, 0, -1};
  s.dt = s.collision_time() / p.dt_fraction;
  return g;
}

struct settle_report {
  std::uint64_t steps = 0;
  double time = 0;               // [t0]
  double kinetic_energy = 0;     // translational, per particle, at the end [m g d]
};

/// Let the bed settle under gravity with friction on and the walls at rest, until the
/// translational kinetic energy per particle is below settle_kinetic (checked every 100 steps,
/// after settle_min_time). Rotation is left out on purpose: with no rolling resistance in the
/// model, caged rattlers keep spinning and a sphere alone on the floor rolls for ever (measured in
/// a 6³ bed: rotational energy stalls at 6e-6 per particle while the bed is at rest). The default
/// 1e-5 is an rms speed of 4.5e-3 sqrt(g d), far below any shear speed of the scene.
template <class Sys>
settle_report settle_couette_slice(Sys& s, const couette_slice_params& p) {
  if (!s.initialized()) s.initialize();
  const double t_begin = s.time;
  settle_report r;
  while (true) {
    for (int k = 0; k < 100; ++k) s.advance();
    r.steps += 100;
    r.time = s.time - t_begin;
    r.kinetic_energy = kinetic_energy_per_particle(s);
    if (r.time >= p.settle_min_time && r.kinetic_energy < p.settle_kinetic) return r;
    if (r.time > p.settle_max_time) {
      rheodem::detail::message_builder os;
      os << "couette slice: the bed did not settle within " << p.settle_max_time
         << " t0 (translational kinetic energy per particle " << r.kinetic_energy << " > " << p.settle_kinetic << ")";
      throw convergence_error(os.str());
    }
  }
}

/// Closed gap: move the fixed wall from its fill position to y = L at compress_speed with friction
/// off (particles and walls), relax frictionless for compress_relax, then restore the friction
/// coefficients. Returns the steps and time taken and the final kinetic energy per particle.
template <class Sys>
settle_report compress_closed_gap(Sys& s, const boundary::couette_slice& g, const couette_slice_params& p) {
  if (!p.closed) throw configuration_error("compress_closed_gap: the scene is not a closed gap");
  if (!s.initialized()) s.initialize();
  const double mu = s.contact.mu;
  std::array<double, Sys::n_walls> mu_w{};
  s.contact.mu = 0;
  for (std::size_t w = 0; w < Sys::n_walls; ++w) { mu_w[w] = s.walls[w].params.mu; s.walls[w].params.mu = 0; }
  auto& wall = s.walls[boundary::couette_slice::fixed_wall];
  const double travel = wall.position - g.gap;
  const double t_begin = s.time;
  settle_report r;
  if (travel > 0) {
    const auto n = static_cast<std::uint64_t>(std::ceil(travel / (p.compress_speed * s.dt)));
    wall.velocity = {0, -travel / (static_cast<double>(n) * s.dt), 0};
    for (std::uint64_t k = 0; k < n; ++k) s.advance();
    r.steps += n;
    wall.position = g.gap;  // remove the round-off of n velocity steps
  }
  wall.velocity = {};
  const auto n_relax = static_cast<std::uint64_t>(std::llround(p.compress_relax / s.dt));
  for (std::uint64_t k = 0; k < n_relax; ++k) s.advance();
  r.steps += n_relax;
  s.contact.mu = mu;
  for (std::size_t w = 0; w < Sys::n_walls; ++w) s.walls[w].params.mu = mu_w[w];
  r.time = s.time - t_begin;
  r.kinetic_energy = kinetic_energy_per_particle(s);
  return r;
}

/// Start the walls: v_x = G L on the moving wall, v_z on both y-walls.
template <class Sys>
void start_shear(Sys& s, boundary::couette_slice& g, const couette_slice_params& p) {
  g.set_motion(s, p.shear_rate * p.gap, p.vz);
}

}  // namespace rheodem::scenes
