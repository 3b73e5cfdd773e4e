// rheodem/contact/collision.hpp — analytic two-body results that set the contact parameters:
// restitution ↔ damping and the contact time (Appendix A, A.9–A.10), the Hertzian contact time,
// and the time step rule dt = t_c / N.
#pragma once

#include <cmath>
#include <numbers>

#include "rheodem/core/error.hpp"

namespace rheodem::contact {

/// Effective mass m_i m_j / (m_i + m_j).
inline double effective_mass(double mi, double mj) noexcept { return mi * mj / (mi + mj); }

/// γ_n giving restitution e for the linear law: inverting (A.9)–(A.10),
/// γ_n = 2 ω0 (−ln e) / sqrt(π² + ln² e), ω0 = sqrt(k_n / m_eff).
inline double gamma_n_from_restitution(double e, double kn, double meff) {
  detail::require_half_open("restitution e", e, 0.0, 1.0);
  detail::require_positive("kn", kn);
  detail::require_positive("meff", meff);
  const double w0 = std::sqrt(kn / meff), le = std::log(e);
  return 2.0 * w0 * (-le) / std::sqrt(std::numbers::pi * std::numbers::pi + le * le);
}

/// Contact time of the linear law, t_c = π (k_n/m_eff − γ_n²/4)^{-1/2} (A.10).
inline double contact_time_linear(double kn, double gamma_n, double meff) {
  detail::require_positive("kn", kn);
  detail::require_non_negative("gamma_n", gamma_n);
  detail::require_positive("meff", meff);
  const double w2 = kn / meff - 0.25 * gamma_n * gamma_n;
  if (!(w2 > 0)) throw domain_error("gamma_n", gamma_n, "< 2 sqrt(kn/meff) (underdamped contact)");
  return std::numbers::pi / std::sqrt(w2);
}

/// Restitution of the linear law, e = exp(−γ_n t_c / 2) (A.9).
inline double restitution_linear(double kn, double gamma_n, double meff) {
  return std::exp(-0.5 * gamma_n * contact_time_linear(kn, gamma_n, meff));
}

/// Elastic Hertzian contact time for F = k_n sqrt(δ/d) δ = K δ^{3/2}, K = k_n/sqrt(d), at
/// impact speed v: δ_max = (5 m_eff v² / (4K))^{2/5} and t_c = 2 (δ_max / v) ∫_0^1 dx/sqrt(1−x^{5/2})
/// with the integral (2/5) B(2/5, 1/2) = 1.4716... (t_c ∝ v^{-1/5}).
inline double contact_time_hertz(double kn, double d, double meff, double v) {
  detail::require_positive("kn", kn);
  detail::require_positive("d", d);
  detail::require_positive("meff", meff);
  detail::require_positive("impact speed", v);
  const double K = kn / std::sqrt(d);
  const double dmax = std::pow(1.25 * meff * v * v / K, 0.4);
  const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  return 2.0 * dmax / v * integral;
}

/// Head-on collision of the damped Hertzian law F = sqrt(δ/d)(k_n δ − γ_n m_eff δ̇) at approach
/// speed v, integrated with RK4 at 4000 steps per elastic contact time (relative error ~1e-10):
/// there is no closed form once γ_n > 0, and e then depends on v (as v^{1/5} in its argument).
struct collision_outcome {
  double restitution;
  double contact_time;
};
inline collision_outcome hertz_collision(double kn, double gamma_n, double d, double meff, double v) {
  detail::require_non_negative("gamma_n", gamma_n);
  const double tc0 = contact_time_hertz(kn, d, meff, v);
  const double h = tc0 / 4000.0;
  auto acc = [&](double x, double u) {  // x = overlap, u = dx/dt
    const double xp = x > 0 ? x : 0;
    return -std::sqrt(xp / d) * (kn * xp + gamma_n * meff * u) / meff;
  };
  double x = 0, u = v, t = 0;
  for (int k = 0; k < 400000; ++k) {
    const double k1x = u, k1u = acc(x, u);
    const double k2x = u + 0.5 * h * k1u, k2u = acc(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const double k3x = u + 0.5 * h * k2u, k3u = acc(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const double k4x = u + h * k3u, k4u = acc(x + h * k3x, u + h * k3u);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (xn <= 0 && k > 0) {  // left the contact during this step: interpolate the crossing
      const double s = x / (x - xn);
      return {-(u + s * (un - u)) / v, t + s * h};
    }
    x = xn; u = un; t += h;
  }
  throw convergence_error("hertz_collision: the contact did not end (overdamped?)");
}

/// γ_n that gives restitution e for the Hertzian law at the reference impact speed v_ref
/// (bisection on hertz_collision; e = 1 gives γ_n = 0).
inline double gamma_n_hertz_from_restitution(double e, double kn, double d, double meff, double v_ref) {
  detail::require_half_open("restitution e", e, 0.0, 1.0);
  if (e == 1.0) return 0.0;
  detail::require_open("restitution e (Hertz)", e, 0.02, 1.0);
  auto restitution = [&](double g) {
    try {
      return hertz_collision(kn, g, d, meff, v_ref).restitution;
    } catch (const convergence_error&) {
      return 0.0;  // so strongly damped that the spheres never separate
    }
  };
  double lo = 0, hi = std::sqrt(kn / meff);
  while (restitution(hi) > e) hi *= 2;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (restitution(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// The time step dt = t_c / N (the thesis uses N = 50, Campbell 2002).
inline double time_step(double tc, double fraction) {
  detail::require_positive("contact time", tc);
  detail::require_closed("dt fraction N", fraction, 1.0, 1e9);
  return tc / fraction;
}

/// Default tangential stiffness k_t = 2/7 k_n (Silbert et al. 2001).
inline double default_kt(double kn) noexcept { return 2.0 / 7.0 * kn; }

}  // namespace rheodem::contact
