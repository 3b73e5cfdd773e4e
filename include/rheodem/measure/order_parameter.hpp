// rheodem/measure/order_parameter.hpp — which contacts are enduring (thesis Eq. 4.1, Volfson et
// al. 2003).
//
// A contact is enduring (solidlike) when it is stuck — the untruncated tangential force was below
// the Coulomb limit at its last evaluation — AND it has lasted longer than t*, by default 1.1 t_c
// with t_c the binary collision time (A.10; for the Hertzian law the contact time at the law's
// reference impact speed, params.reference_speed: γ̇ d in the homogeneous-shear scene). Ages are
// counted in steps: see enduring_threshold(). Otherwise it is fluidlike:
// short collisions and long sliding contacts alike. The order parameter is then
//   ρ = ⟨Z_s⟩ / ⟨Z⟩                                                        (4.1)
// evaluated as a ratio of space–time sums (Σ enduring contacts / Σ contacts over all samples and
// all particles of a region), never as a mean of per-sample ratios.
//
// Frictionless laws never report a stuck contact (there is no tangential force to compare), and
// with μ = 0 the Coulomb limit is 0, so ρ = 0 for both, as for a fluidised gas.
#pragma once

#include <cmath>

#include "rheodem/core/error.hpp"

namespace rheodem::measure {

/// The default t* = 1.1 t_c of Volfson et al. (2003).
inline constexpr double default_t_star_factor = 1.1;

/// t* for a simulation: the factor times sim.collision_time().
template <class Sim>
double default_t_star(const Sim& sim, double factor = default_t_star_factor) {
  rheodem::detail::require_positive("t* factor", factor);
  return factor * sim.collision_time();
}

/// The age a contact must exceed to be enduring, given t* and the time step. A contact's age is
/// the sum of the dt's of the steps it has lasted, so "age > t*" would be decided by the last
/// bits of that sum whenever t* is a whole number of steps — as it is for the default t* =
/// 1.1 t_c at dt = t_c/50 (55 steps): moving the boundary by one step shifts the OP by ±1.4e-3 at
/// ν = 0.57, about its standard error. The rule instead: a contact is enduring once it has lasted
/// strictly longer than t*, i.e. from its step ⌊t*/dt⌋ + 1 on (t*/dt rounded down with a relative
/// tolerance of 1e-9, so that 55 − 1e-14 counts as 55), which the age compares against halfway
/// between two steps.
inline double enduring_threshold(double t_star, double dt) {
  rheodem::detail::require_non_negative("t*", t_star);
  rheodem::detail::require_positive("dt", dt);
  return (std::floor(t_star / dt * (1 + 1e-9)) + 0.5) * dt;
}

/// Whether a contact record (with tracked age, see neighbor/pair_history.hpp) is enduring:
/// touching, stuck at its last evaluation, and older than `age_threshold` (enduring_threshold()).
template <class Record>
constexpr bool is_enduring(const Record& r, double age_threshold) noexcept {
  if constexpr (Record::tracked) return r.touching && r.stuck && r.age > age_threshold;
  else return false;
}

}  // namespace rheodem::measure
