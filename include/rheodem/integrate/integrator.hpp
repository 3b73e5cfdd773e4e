// rheodem/integrate/integrator.hpp — what an integrator is (in the manner of Boost.Odeint's
// stepper concepts): a policy that the simulation calls around the force evaluation, and that
// states its own accuracy and stability, so that dt checks, reports and the examples' dispatch
// read them instead of knowing the integrators by name. It provides
//   name                            e.g. "velocity_verlet" (the examples' --integrator value)
//   order                           of the trajectory for smooth forces
//   normal_order                    of the restitution coefficient of a damped normal impact
//                                   (the damping's velocity decides: docs/physics.md, measured)
//   tangential_order                of a long stuck tangential contact (the history increment)
//   stability_limit                 the largest stable ω dt on an undamped spring (the dt check
//                                   of simulation::validate(); von Neumann analysis of the step
//                                   map, tests/reliability/guard_test.cpp)
//   separate_step_velocity          whether the force sees other velocities than the drift; then
//                                   step_velocity()/step_omega() give the drift's, which the
//                                   contacts' history follows (contact/law.hpp, vt_step)
//   reset(particles, dt)            forget internal state (before the first step, after a
//                                   restart with other dt)
//   pre_force(particles, box, dt)   everything before the force evaluation of the step
//   post_force(particles, box, dt)  everything after it
//   permute(order), for_each_array(f)  its per-particle arrays follow the spatial sort, and are
//                                   written to checkpoints field by field.
//   for_each_step_array(f)          (optional) per-particle arrays that one step's predictor
//                                   fills and its force evaluation reads, not checkpointed
//                                   (Gear's chord velocities): they migrate with their particles
//                                   when a rebuild falls inside the step (parallel/grid_domain.hpp).
// Every per-particle array holds one row per owned particle (particles::n_owned()), or none before
// the first step: the ghosts of a domain decomposition have no integrator state.
#pragma once

#include <concepts>
#include <utility>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rheodem/boundary/periodic_box.hpp"
#include "rheodem/core/particles.hpp"
#include "rheodem/core/vec3.hpp"

namespace rheodem::integrate {

template <class I>
concept integrator = requires(I i, particles& p, const boundary::periodic_box& b, double dt,
                              const std::vector<std::uint32_t>& order) {
  { I::name } -> std::convertible_to<const char*>;
  { I::order } -> std::convertible_to<int>;
  { I::normal_order } -> std::convertible_to<int>;
  { I::tangential_order } -> std::convertible_to<int>;
  { I::stability_limit } -> std::convertible_to<double>;
  { I::separate_step_velocity } -> std::convertible_to<bool>;
  i.reset(p, dt);
  i.pre_force(p, b, dt);
  i.post_force(p, b, dt);
  i.permute(order);
  i.for_each_array([](auto&) {});  // checkpoints write and read its per-particle arrays
  std::as_const(i).for_each_array([](const auto&) {});  // (and write them from a const one)
} && (!I::separate_step_velocity || requires(const I& c) {
  // the drift velocities the contacts' history follows: one per particle, translational and spin
  { c.step_velocity() } -> std::convertible_to<const vec3*>;
  { c.step_omega() } -> std::convertible_to<const vec3*>;
});

namespace detail {
template <class I, class F>
concept has_step_arrays = requires(I& i, F& f) { i.for_each_step_array(f); };
}  // namespace detail

/// An integrator's step arrays (for_each_step_array), if it has any.
template <class I, class F>
void for_each_step_array(I& integ, F&& f) {
  if constexpr (detail::has_step_arrays<I, F>) integ.for_each_step_array(f);
}
/// Every per-particle array of an integrator: its state (for_each_array) and its step arrays.
/// What migrates with a particle and follows the sort.
template <class I, class F>
void for_each_row_array(I& integ, F&& f) {
  integ.for_each_array(f);
  for_each_step_array(integ, f);
}

/// A list of integrator types (the examples' --integrator choices: integrate/all.hpp).
template <class... I>
struct integrator_list {
  static constexpr std::size_t size = sizeof...(I);
  /// Calls f.template operator()<I>() for the integrator named `name`; false if none is.
  template <class F>
  static bool visit(std::string_view name, F&& f) {
    return ((name == I::name ? (f.template operator()<I>(), true) : false) || ...);
  }
  static std::vector<std::string> names() { return {I::name...}; }
};

}  // namespace rheodem::integrate
