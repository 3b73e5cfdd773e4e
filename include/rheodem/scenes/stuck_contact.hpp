// rheodem/scenes/stuck_contact.hpp — a long stuck contact with an exact solution: the tangential
// oscillation of a sphere resting on a floor (a verification scene for the tangential history
// under each integrator).
//
// A sphere of mass m, radius a rests on a floor at its static overlap m g / k_n and is launched
// along x with its contact point at speed v0, no spin; μ is so large that the contact stays stuck
// and γ_t = 0. The floor's normal is fixed, so the tangential motion is an exact free oscillator:
// the contact point of a solid sphere has the mass m_t = m / (1 + m a²/I) = 2m/7 and k_t = 2/7 k_n,
// so ω_t = sqrt(k_n/m) and u_t(t) = (v0/ω_t) sin(ω_t t). The contact exists at t = 0, so the
// evaluate-only initial force evaluation must leave u_t = 0 for this to hold from the first step.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "rheodem/boundary/periodic_box.hpp"
#include "rheodem/contact/collision.hpp"
#include "rheodem/contact/spring_dashpot.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/simulation.hpp"

namespace rheodem::scenes {

struct stuck_oscillation_result {
  double max_error = 0;   // max over the run of |u_t − u_exact| / (v0/ω_t)
  double final_error = 0; // the same at the end of the run
  bool stayed_stuck = true;
};

/// Run the oscillation for `periods` periods at `steps_per_period` steps per period of ω_t with
/// the linear law and the given integrator.
template <class Integrator>
stuck_oscillation_result stuck_oscillation(double steps_per_period, double periods) {
  rheodem::detail::require_closed("steps_per_period", steps_per_period, 8.0, 1e7);
  rheodem::detail::require_positive("periods", periods);
  using floor_box = boundary::orthogonal_box<true, true, false>;
  simulation<contact::linear_spring_dashpot, floor_box, Integrator, features<scene_features{.walls = 1, .gravity = true}>> s;
  s.box = floor_box({0, 0, 0}, {6, 6, 6});
  const double kn = 2e5, m = 1.0, a = 0.5, g = 1.0, v0 = 1e-3, mu = 100;
  s.contact = {kn, contact::default_kt(kn), 0, 0, mu};
  s.walls[0] = {2, 0.0, +1, {}, {kn, contact::default_kt(kn), 0, 0, mu}};
  s.gravity.g = {0, 0, -g};
  s.parts.add({3, 3, a - m * g / kn}, a, m, {v0, 0, 0});
  const double w = std::sqrt(kn / m), period = 2 * std::numbers::pi / w;
  s.dt = period / steps_per_period;
  s.force_dt = true;  // ω dt = 2π/steps: Gear's bound 1.1 needs ≥ 6 steps per period
  s.initialize();
  stuck_oscillation_result out;
  const auto n = static_cast<std::uint64_t>(std::llround(periods * steps_per_period));
  for (std::uint64_t k = 0; k < n; ++k) {
    s.advance();
    const double u = s.wall_records[0][0].history().ut.x;
    out.final_error = std::abs(u - v0 / w * std::sin(w * s.time)) / (v0 / w);
    out.max_error = std::max(out.max_error, out.final_error);
    out.stayed_stuck = out.stayed_stuck && s.wall_records[0][0].stuck;
  }
  return out;
}

}  // namespace rheodem::scenes
