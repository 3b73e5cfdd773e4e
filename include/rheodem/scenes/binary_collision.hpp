// rheodem/scenes/binary_collision.hpp — a collision of two equal spheres, head-on or oblique,
// measured precisely: the normal restitution from the normal relative velocity after and before,
// the tangential restitution from the contact-point tangential velocity, and the contact time from
// the exact free-flight instants of first and last touch (the distance between the centres is a
// known function of time outside the contact, so the crossing times are interpolated, not rounded
// to a step).
//
// Set-up: at first touch the line of centres is the x axis, the normal approach speed is vn and
// the contact points slide past each other along y at vt (no initial spin). Conventions:
//   restitution             e   = −(v_ij' · n') / (v_ij · n)   (n, n' the normals at first/last touch)
//   tangential_restitution  β_t = −(v_t' · t̂') / |v_t|         (Walton 1993: +1 for an elastic
//                                                               contact that stays stuck, whose
//                                                               tangential velocity reverses;
//                                                               −1 for a frictionless one)
// with v_t the relative velocity of the contact points (A.3), t̂' the initial tangent direction
// projected into the final tangent plane.
//
// Analytic tangential restitution for the linear law (Walton's two regimes): while a contact is
// stuck, the contact points of two solid spheres form a tangential oscillator of mass
// m_t = m_eff / (1 + 5/2) (each sphere's a²/I = 5/(2m)) and stiffness k_t, free because γ_t = 0
// here, so β_t = −cos(ω_t t_c), ω_t = sqrt(k_t/m_t); with k_t = 2/7 k_n, ω_t = ω_n, and an elastic
// stuck contact reverses exactly (β_t = 1). In gross sliding the tangential impulse is μ times the
// normal one, so β_t = −1 + (7/2) μ (1 + e) vn/vt. Walton's estimate is the smaller of the two;
// it neglects the rotation of the normal during the contact (O(δ/d)) and is exact only in the
// two limits (the transition is a mix of both).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "rheodem/boundary/periodic_box.hpp"
#include "rheodem/contact/collision.hpp"
#include "rheodem/contact/spring_dashpot.hpp"
#include "rheodem/simulation.hpp"

namespace rheodem::scenes {

struct binary_collision_params {
  double kn = 2e5;         // normal stiffness (either law)
  double e = 0.7;          // restitution: sets γ_n through (A.9)–(A.10) (Hertz: at speed vn)
  double dt_fraction = 50; // dt = t_c / N
  double vn = 1;           // relative normal approach speed
  double vt = 0;           // relative tangential speed of the contact points at first touch
  double mu = 0.5;         // friction coefficient (frictional laws)
  double d = 1, m = 1;     // diameter and mass of each sphere
  double spin = 0;         // initial spins +spin ẑ (sphere 0), −spin ẑ (sphere 1): a relative
                           // rolling 2·spin about z with no sliding (their contact points move
                           // together), which only a rolling resistance acts on
};

struct binary_collision_result {
  double restitution = 0, restitution_analytic = 0;
  double contact_time = 0, contact_time_analytic = 0;
  // NaN for a head-on collision (vt = 0); the analytic value only for the linear law
  double tangential_restitution = std::numeric_limits<double>::quiet_NaN();
  double tangential_restitution_analytic = std::numeric_limits<double>::quiet_NaN();
  // adhesive laws: the largest tensile normal force during the contact, and (3/2) π w R*
  double pull_off_force = 0;
  double pull_off_force_analytic = std::numeric_limits<double>::quiet_NaN();
  // with spin ≠ 0: (ω_0 − ω_1)_z after the collision over its value before (1: no rolling
  // resistance; a rolling spring alone, stuck: cos(ω_r t_c), ω_r² = 2 R*² k_r / I)
  double spin_restitution = std::numeric_limits<double>::quiet_NaN();
  double gamma_n = 0, dt = 0;
  std::uint64_t steps = 0;
};

/// Walton's estimate of β_t for the linear law (see the header comment): stuck, −cos(ω_t t_c),
/// or gross sliding, −1 + (7/2) μ (1 + e) vn/vt, whichever is smaller (two equal solid spheres).
inline double tangential_restitution_linear(double kn, double kt, double gamma_n, double meff, double mu, double e,
                                            double vn, double vt) {
  const double tc = contact::contact_time_linear(kn, gamma_n, meff);
  const double mt = meff / 3.5;
  const double stuck = -std::cos(std::sqrt(kt / mt) * tc);
  const double sliding = -1.0 + 3.5 * mu * (1.0 + e) * vn / vt;
  return std::min(stuck, sliding);
}

/// The collision with any law of the contract, its parameters given (contact.reference_speed,
/// where the law has one, is the speed at which its collision time is quoted). dt = t_c/N with
/// t_c the law's collision time; restitution_analytic = in.e is what the caller expects (the
/// spring–dashpot laws set γ_n from it); the contact ends when the centres are farther apart
/// than d + the law's range (adhesive laws hold a contact beyond touching). For laws with
/// pull_off_force(params, a_i, a_j), the largest tensile normal force during the contact is
/// reported with it.
template <class Law, class Integrator>
binary_collision_result binary_collision(const binary_collision_params& in, const typename Law::params& contact) {
  rheodem::detail::require_positive("vn", in.vn);
  rheodem::detail::require_non_negative("vt", in.vt);
  rheodem::detail::require_closed("dt_fraction", in.dt_fraction, 2.0, 1e7);
  rheodem::detail::require_positive("d", in.d);
  rheodem::detail::require_positive("m", in.m);
  rheodem::detail::require_finite("spin", in.spin);
  const double meff = 0.5 * in.m, a = 0.5 * in.d;
  binary_collision_result out;
  out.contact_time_analytic = Law::collision_time(contact, meff, in.d);
  out.restitution_analytic = in.e;
  out.dt = out.contact_time_analytic / in.dt_fraction;
  if constexpr (requires { Law::pull_off_force(contact, a, a); }) out.pull_off_force_analytic = Law::pull_off_force(contact, a, a);

  using box_t = boundary::orthogonal_box<false, false, false>;
  simulation<Law, box_t, Integrator, features<scene_features{.track_age = false}>> s;
  s.box = box_t({-4 * in.d, -4 * in.d, -2 * in.d}, {4 * in.d, 4 * in.d, 2 * in.d});
  s.contact = contact;
  s.dt = out.dt;
  // Start with a gap of a quarter diameter along x, placed so that first touch happens at a
  // known instant between steps, and offset along y so that the line of centres is the x axis
  // at that instant.
  const double gap0 = 0.25 * in.d + 0.37 * out.dt * in.vn;
  const double t_touch = gap0 / in.vn;
  const double x0 = 0.5 * (in.d + gap0), y0 = 0.5 * in.vt * t_touch;
  s.parts.add({-x0, -y0, 0}, a, in.m, {+0.5 * in.vn, +0.5 * in.vt, 0}, {0, 0, +in.spin});
  s.parts.add({+x0, +y0, 0}, a, in.m, {-0.5 * in.vn, -0.5 * in.vt, 0}, {0, 0, -in.spin});
  s.initialize();
  const double reach = in.d + s.law_reach();  // the interaction ends beyond this distance
  // r = x_0 − x_1 (along the normal of sphere 0), v = v_0 − v_1
  struct relative {
    vec3 r, v, w;  // separation, velocity, a(ω_0 + ω_1)
  };
  auto rel = [&]() {
    const auto& p = s.parts;
    const std::size_t i = p.id[0] == 0 ? 0 : 1, j = 1 - i;
    return relative{p.position[i] - p.position[j], p.velocity[i] - p.velocity[j],
                    p.radius[i] * p.omega[i] + p.radius[j] * p.omega[j]};
  };
  bool touched = false;
  double tensile = 0;
  const std::uint64_t max_steps = static_cast<std::uint64_t>(t_touch / out.dt + 50 * in.dt_fraction + 1e4);
  while (s.step < max_steps) {
    s.advance();
    const relative q = rel();
    const double dist = norm(q.r);
    if (dist < in.d) touched = true;
    if (touched) {  // the normal force on sphere 0 along its normal: negative when tensile
      const std::size_t i = s.parts.id[0] == 0 ? 0 : 1;
      tensile = std::max(tensile, -dot(s.parts.force[i], (1.0 / dist) * q.r));
    }
    if (touched && dist > reach) {
      // one free step after separation: extrapolate the last-touch instant
      s.advance();
      const relative f = rel();
      const double d2 = norm(f.r);
      const vec3 n = (1.0 / d2) * f.r;
      const double vn_after = dot(f.v, n);  // > 0: separating
      out.restitution = vn_after / in.vn;
      out.contact_time = (s.time - (d2 - reach) / vn_after) - t_touch;
      if (in.vt > 0) {
        const vec3 vt_after = f.v - vn_after * n - cross(f.w, n);
        vec3 t = vec3{0, 1, 0} - n.y * n;
        t *= 1.0 / norm(t);
        out.tangential_restitution = -dot(vt_after, t) / in.vt;
      }
      if (in.spin != 0) {
        const std::size_t i = s.parts.id[0] == 0 ? 0 : 1;
        out.spin_restitution = (s.parts.omega[i].z - s.parts.omega[1 - i].z) / (2 * in.spin);
      }
      out.pull_off_force = tensile;
      out.steps = s.step;
      return out;
    }
  }
  throw convergence_error("binary_collision: the spheres did not separate (an adhesive contact at too low a speed?)");
}

/// The collision with a law stated by stiffness, restitution and friction (the spring–dashpot
/// laws: Law::from_stiffness; γ_n from e at the impact speed vn), k_t = 2/7 k_n, γ_t = 0.
template <class Law, class Integrator>
binary_collision_result binary_collision(const binary_collision_params& in) {
  rheodem::detail::require_positive("kn", in.kn);
  rheodem::detail::require_half_open("e", in.e, 0.0, 1.0);
  rheodem::detail::require_positive("vn", in.vn);
  rheodem::detail::require_non_negative("mu", in.mu);
  const double meff = 0.5 * in.m;
  const typename Law::params c = Law::from_stiffness(in.kn, in.e, in.mu, meff, in.d, in.vn);
  binary_collision_result out = binary_collision<Law, Integrator>(in, c);
  if constexpr (requires { c.gamma_n; }) out.gamma_n = c.gamma_n;
  if constexpr (requires { Law::shape::constant_stiffness; })
    if constexpr (Law::shape::constant_stiffness && Law::has_tangential)
      if (in.vt > 0)
        out.tangential_restitution_analytic =
            tangential_restitution_linear(in.kn, c.kt, c.gamma_n, meff, in.mu, in.e, in.vn, in.vt);
  return out;
}

}  // namespace rheodem::scenes
