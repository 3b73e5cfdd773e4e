// rheodem/integrate/gear.hpp — Gear predictor–corrector (Allen & Tildesley, §3.2 and App. E):
// five values for the positions (a second-order ODE: r̈ = F/m), four values for the angular
// velocities (a first-order ODE: ω̇ = τ/I). The classic choice of granular DEM codes (e.g. the
// Cundall–Strack family) for velocity-dependent forces: the forces see the *predicted* velocities.
//
// State per particle, scaled: r_k = dt^k/k! d^k r/dt^k, k = 2..4 (r_0 is the position, r_1 is
// dt × the lab velocity); w_k likewise for ω. Under SLLOD the lab acceleration of planar shear is
// exactly F/m (the streaming terms cancel in r̈), so the predictor/corrector act on the lab
// velocity, rebuilt from the stored peculiar velocity at the current position — which also makes
// a Lees–Edwards wrap between predictor and corrector harmless.
//
// The forces see the predicted velocities (damping), but a contact's tangential history must
// advance by the relative displacement over the step: the predictor's chord Δx = r1 + r2 + r3 + r4
// from the corrected state (exact for the predicted polynomial) and the mean predicted spin
// ω + w1/2 + w2/3 + w3/4, kept per particle as step_velocity()/step_omega() (peculiar under SLLOD:
// Δx/dt minus the streaming velocity at the mid-step height). Advanced with the predicted
// velocity instead, u_t ran half a step ahead (a spurious tangential dashpot k_t dt/(2 m_eff)).
//
// Corrector coefficients: {19/120, 3/4, 1, 1/2, 1/12} (second order, 5 values) and
// {3/8, 1, 3/4, 1/6} (first order, 4 values). Local truncation error O(dt⁵) for smooth forces;
// for contact forces with a kink at first touch the realised order is lower (see docs/performance.md).
#pragma once

#include <vector>

#include "rheodem/integrate/sllod.hpp"

namespace rheodem::integrate {

class gear {
public:
  static constexpr int order = 4;
  static constexpr const char* name = "gear";
  static constexpr int normal_order = 1;      // restitution of a damped impact (docs/physics.md)
  static constexpr int tangential_order = 2;  // a long stuck contact
  static constexpr double stability_limit = 1.1;  // ω dt (Gear-5 turns strongly unstable at ω dt = 1.106; below it grows by at most 2.3 % per period, which any contact damping absorbs)
  /// The step's mean velocities (the chord of the predictor) differ from the predicted ones.
  static constexpr bool separate_step_velocity = true;
  const vec3* step_velocity() const noexcept { return step_v_.data(); }
  const vec3* step_omega() const noexcept { return step_w_.data(); }

  void reset(const particles&, double) { r2_.clear(); }

  template <class Boundary>
  void pre_force(particles& p, const Boundary& b, double dt) {
    const std::size_t n = p.n_owned();
    if (r2_.size() != n) initialise(p, b.streaming(), dt);
    step_v_.resize(n);
    step_w_.resize(n);
    const auto flow = b.streaming();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const vec3 r1 = dt * detail::lab_velocity(p, flow, i);
      vec3& r2 = r2_[i]; vec3& r3 = r3_[i]; const vec3& r4 = r4_[i];
      const vec3 chord = r1 + r2 + r3 + r4;
      p.position[i] += chord;
      step_v_[i] = (1.0 / dt) * chord;
      step_v_[i] = flow.to_peculiar(step_v_[i], p.position[i] - 0.5 * chord);  // at the chord's mid-point
      const vec3 r1p = r1 + 2.0 * r2 + 3.0 * r3 + 4.0 * r4;
      r2 += 3.0 * r3 + 6.0 * r4;
      r3 += 4.0 * r4;
      p.velocity[i] = flow.to_peculiar((1.0 / dt) * r1p, p.position[i]);
      vec3& w1 = w1_[i]; vec3& w2 = w2_[i]; const vec3& w3 = w3_[i];
      step_w_[i] = p.omega[i] + 0.5 * w1 + (1.0 / 3.0) * w2 + 0.25 * w3;
      p.omega[i] += w1 + w2 + w3;
      w1 += 2.0 * w2 + 3.0 * w3;
      w2 += 3.0 * w3;
    }
  }

  template <class Boundary>
  void post_force(particles& p, const Boundary& b, double dt) {
    const std::size_t n = p.n_owned();
    constexpr double c0 = 19.0 / 120.0, c1 = 3.0 / 4.0, c3 = 1.0 / 2.0, c4 = 1.0 / 12.0;
    constexpr double d0 = 3.0 / 8.0, d2 = 3.0 / 4.0, d3 = 1.0 / 6.0;
    const auto flow = b.streaming();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const vec3 r1p = dt * detail::lab_velocity(p, flow, i);
      vec3 delta = (0.5 * dt * dt * p.inv_mass[i]) * p.force[i] - r2_[i];
      if constexpr (has_lab_acceleration<decltype(flow)>) delta += (0.5 * dt * dt) * flow.lab_acceleration(p.position[i]);
      p.position[i] += c0 * delta;
      const vec3 r1 = r1p + c1 * delta;
      r2_[i] += delta;
      r3_[i] += c3 * delta;
      r4_[i] += c4 * delta;
      p.velocity[i] = flow.to_peculiar((1.0 / dt) * r1, p.position[i]);
      const vec3 dw = (dt * p.inv_inertia[i]) * p.torque[i] - w1_[i];
      p.omega[i] += d0 * dw;
      w1_[i] += dw;
      w2_[i] += d2 * dw;
      w3_[i] += d3 * dw;
    }
  }

  /// The step arrays are permuted too: a rebuild (and its re-sort) falls between the predictor
  /// and the force evaluation that reads them.
  void permute(const std::vector<std::uint32_t>& order) {
    for_each_array([&](auto& a) { detail::permute_array(a, order); });
    for_each_step_array([&](auto& a) { detail::permute_array(a, order); });
  }
  template <class F> void for_each_array(F&& f) { list(*this, f); }
  template <class F> void for_each_array(F&& f) const { list(*this, f); }
  /// The chord velocities of the current step: not state, but a rebuild (and a migration) falls
  /// between the predictor that writes them and the force evaluation that reads them.
  template <class F> void for_each_step_array(F&& f) { f(step_v_); f(step_w_); }
  template <class F> void for_each_step_array(F&& f) const { f(step_v_); f(step_w_); }

private:
  template <class Self, class F> static void list(Self& s, F& f) {
    f(s.r2_); f(s.r3_); f(s.r4_); f(s.w1_); f(s.w2_); f(s.w3_);
  }
  /// Gear works on lab positions: a streaming field with L² ≠ 0 adds L² (x − x_c) to F/m.
  template <class Flow>
  static constexpr bool has_lab_acceleration = requires(const Flow& f, const vec3& x) { f.lab_acceleration(x); };

  template <class Flow>
  void initialise(const particles& p, const Flow& flow, double dt) {
    const std::size_t n = p.n_owned();
    r2_.resize(n); r3_.assign(n, {}); r4_.assign(n, {});
    w1_.resize(n); w2_.assign(n, {}); w3_.assign(n, {});
    for (std::size_t i = 0; i < n; ++i) {
      r2_[i] = (0.5 * dt * dt * p.inv_mass[i]) * p.force[i];
      if constexpr (has_lab_acceleration<Flow>) r2_[i] += (0.5 * dt * dt) * flow.lab_acceleration(p.position[i]);
      w1_[i] = (dt * p.inv_inertia[i]) * p.torque[i];
    }
  }
  std::vector<vec3> r2_, r3_, r4_, w1_, w2_, w3_;
  std::vector<vec3> step_v_, step_w_;  // recomputed by every predictor (not checkpointed)
};

}  // namespace rheodem::integrate
