// rheodem/integrate/leapfrog.hpp — leapfrog with half-step velocities:
// v_{n+1/2} = v_{n−1/2} + dt F_n/m, x_{n+1} = x_n + dt v_{n+1/2}.
// The positions are those of velocity Verlet; what differs is the velocity the forces see. The
// dissipative forces at t_{n+1} need v(t_{n+1}), which leapfrog does not have: it is predicted as
// v_{n+1/2} + dt/2 F_n/m (one step of extrapolation with the last acceleration), which keeps the
// damping second order. The tangential history, on the other hand, must advance by the relative
// displacement over the step, i.e. with the drift velocities v_{n+1/2} and ω_{n+1/2}
// (step_velocity()/step_omega(), which the force loop reads): advanced with the predicted
// v(t_{n+1}) it would run half a step ahead of the true displacement — a spurious tangential
// dashpot γ_t ≈ k_t dt/(2 m_eff), which cost 4.8 % of the tangential restitution of an elastic
// stuck impact at dt = t_c/50 before this was fixed. After the step `particles::velocity` holds
// the full-step estimate (v_{n+1/2} + v_{n+3/2})/2 for measurements; the true half-step velocities
// are the internal state.
#pragma once

#include <vector>

#include "rheodem/integrate/sllod.hpp"

namespace rheodem::integrate {

class leapfrog {
public:
  static constexpr int order = 2;
  static constexpr const char* name = "leapfrog";
  static constexpr int normal_order = 2;      // restitution of a damped impact (docs/physics.md)
  static constexpr int tangential_order = 2;  // a long stuck contact
  static constexpr double stability_limit = 2.0;  // ω dt (the positions are velocity Verlet's)
  /// The drift velocities differ from the (predicted) velocities the force sees.
  static constexpr bool separate_step_velocity = true;
  const vec3* step_velocity() const noexcept { return half_.data(); }
  const vec3* step_omega() const noexcept { return spin_half_.data(); }

  /// Start from full-step velocities v_0 and forces F_0: v_{1/2} = v_0 + dt/2 F_0/m.
  void reset(const particles& p, double) {
    half_.clear();
    spin_half_.clear();
    (void)p;
  }
  template <class Boundary>
  void pre_force(particles& p, const Boundary& b, double dt) {
    const std::size_t n = p.n_owned();
    if (half_.size() != n) {  // first step: v_{1/2} from v_0 and F_0
      detail::kick_spin(p, b, 0.5 * dt);
      half_.assign(p.velocity.begin(), p.velocity.begin() + static_cast<long>(n));  // owned rows: no ghosts
      spin_half_.assign(p.omega.begin(), p.omega.begin() + static_cast<long>(n));
    }
    // One pass: drift with v_{n+1/2}, then the predicted v(t_{n+1}) = v_{n+1/2} + dt/2 F_n/m (and
    // the same for ω) for the force evaluation, written to particles::velocity/omega.
    const auto flow = b.streaming();
    const double h = 0.5 * dt;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      vec3 c = half_[i];
      flow.drift(p.position[i], c, dt);
      flow.kick(c, p.inv_mass[i] * p.force[i], h);
      p.velocity[i] = c;
      p.omega[i] = spin_half_[i] + (h * p.inv_inertia[i]) * p.torque[i];
    }
  }
  template <class Boundary>
  void post_force(particles& p, const Boundary& b, double dt) {
    // v_{n+3/2} = v_{n+1/2} + dt F_{n+1}/m into the internal state; the reported v_{n+1} is the
    // mean of the two half-step velocities. One pass, no array copies.
    const std::size_t n = p.n_owned();
    const auto flow = b.streaming();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const vec3 c = half_[i];
      vec3 c_new = c;
      flow.kick(c_new, p.inv_mass[i] * p.force[i], dt);
      half_[i] = c_new;
      p.velocity[i] = 0.5 * (c + c_new);
      const vec3 w = spin_half_[i];
      const vec3 w_new = w + (dt * p.inv_inertia[i]) * p.torque[i];
      spin_half_[i] = w_new;
      p.omega[i] = 0.5 * (w + w_new);
    }
  }
  void permute(const std::vector<std::uint32_t>& order) {
    detail::permute_array(half_, order);
    detail::permute_array(spin_half_, order);
  }
  template <class F> void for_each_array(F&& f) { f(half_); f(spin_half_); }
  template <class F> void for_each_array(F&& f) const { f(half_); f(spin_half_); }

private:
  std::vector<vec3> half_;
  std::vector<vec3> spin_half_;
};

}  // namespace rheodem::integrate
