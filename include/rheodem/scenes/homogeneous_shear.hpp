// rheodem/scenes/homogeneous_shear.hpp — the thesis' homogeneous-shear scene (§4.3): a cubic
// Lees–Edwards box of side L at solid fraction ν, shear rate γ̇ = 1 (shear scaling: d = m = 1),
// k_n from k* = k_n/(ρ_s d³ γ̇²), γ_n from e (A.9–A.10), k_t = 2/7 k_n, γ_t = 0, μ_p,
// dt = t_c/N, no gravity.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "rheodem/boundary/lees_edwards.hpp"
#include "rheodem/contact/collision.hpp"
#include "rheodem/core/packing.hpp"
#include "rheodem/core/rng.hpp"
#include "rheodem/core/units.hpp"
#include "rheodem/simulation.hpp"

namespace rheodem::scenes {

struct homogeneous_shear_params {
  double nu = 0.62;          // solid fraction
  double mu = 0.5;           // particle friction μ_p
  double e = 0.7;            // restitution
  double kstar = 1e5;        // k* = k_n/(ρ_s d³ γ̇²)
  double box = 14;           // box side in diameters
  double gdot = 1;           // shear rate (the shear scaling's unit)
  double dt_fraction = 50;   // dt = t_c/N
  double initial_temperature = 0.01;  // of the random peculiar velocities, in (γ̇ d)²
  std::uint64_t seed = 1;
  double skin = 0.3;

  [[gnu::cold]] void validate() const {  // (cold: run once, compiled for size)
    rheodem::detail::require_open("nu", nu, 0.0, 0.66);
    rheodem::detail::require_non_negative("mu", mu);
    rheodem::detail::require_half_open("e", e, 0.0, 1.0);
    rheodem::detail::require_positive("kstar", kstar);
    rheodem::detail::require_positive("gdot", gdot);
    rheodem::detail::require_closed("dt_fraction", dt_fraction, 2.0, 1e7);
    rheodem::detail::require_non_negative("initial_temperature", initial_temperature);
    if (!(box >= 2 * (1 + skin))) throw domain_error("box", box, ">= 2 neighbour cutoffs (2 (d + skin))");
  }
};

/// Contact parameters of the scene for a particle of unit diameter and mass: the law's parameters
/// for the normal stiffness k_n of k*, restitution e at the impact speed γ̇ d (the scale of the
/// relative speeds in the flow; Hertz: e is set there), friction μ_p, k_t = 2/7 k_n, γ_t = 0.
template <class Law>
typename Law::params homogeneous_shear_contact(const homogeneous_shear_params& p) {
  static_assert(requires { Law::from_stiffness(1.0, 1.0, 1.0, 1.0, 1.0, 1.0); },
                "the homogeneous-shear scene states its contacts by stiffness, restitution and friction: the law "
                "needs from_stiffness(kn, e, mu, meff, d, speed)");
  return Law::from_stiffness(units::kn_from_kstar(p.kstar, units::unit_sphere_density, 1.0, p.gdot), p.e, p.mu, 0.5,
                             1.0, p.gdot);
}

/// Random peculiar velocities of temperature p.initial_temperature (γ̇ d)² with zero mean, a pure
/// function of (seed, particle id): reproducible whatever the particle order.
inline void draw_peculiar_velocities(particles& parts, const homogeneous_shear_params& p) {
  const counter_rng rng(p.seed, 0x5eed);
  const double sd = std::sqrt(p.initial_temperature) * p.gdot;
  vec3 mean{};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::uint64_t c = 3 * static_cast<std::uint64_t>(parts.id[i]);
    parts.velocity[i] = sd * vec3{rng.normal(c), rng.normal(c + 1), rng.normal(c + 2)};
    mean += parts.velocity[i];
  }
  mean *= 1.0 / static_cast<double>(parts.size());
  for (auto& v : parts.velocity) v -= mean;
}

/// Build (but do not initialize) the scene's system: packing, contact parameters, dt, velocities.
template <class Sys>
void setup_homogeneous_shear(Sys& s, const homogeneous_shear_params& p, packing_report* report = nullptr) {
  p.validate();
  const double L = p.box;
  s.box = boundary::lees_edwards({0, 0, 0}, {L, L, L}, p.gdot);
  packing_params pp;
  pp.solid_fraction = p.nu;
  pp.seed = p.seed;
  // Packed in a Lees–Edwards box at rest, whose images are then the periodic box's: the same
  // particles bit for bit (tests/core/packing_test.cpp), and a TU compiles one neighbour list, the
  // scene's, instead of a second one for the packing (docs/performance.md, Compile time).
  s.parts = make_packing(boundary::lees_edwards({0, 0, 0}, {L, L, L}, 0.0), pp, report);
  s.contact = homogeneous_shear_contact<typename Sys::law_type>(p);
  s.nlist.skin = p.skin;
  s.dt = s.collision_time() / p.dt_fraction;
  draw_peculiar_velocities(s.parts, p);
}

}  // namespace rheodem::scenes
