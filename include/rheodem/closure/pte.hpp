// rheodem/closure/pte.hpp — pseudo-thermal energy (PTE) balance of a homogeneous flow
// (thesis 4.23, 4.27; docs/physics.md, PTE): the granular temperature that closes ktgf.hpp.
//
// Homogeneous flow, no fluid phase: (3/2) ρ_s ν dT/dt = −σ^f:∇u − J_coll, and with the KTGF of
// ktgf.hpp (compression-positive)
//     −σ^f:∇u = −p trD + ημ_b (trD)² + 2μ_s S:S  =  a T + c √T,     J_coll = J_T T^{3/2},
// a = −p_T trD, c = ημ_b,T (trD)² + 2μ_s,T S:S. The steady state is the positive root of
// J_T x² − a x − c = 0 in x = √T; simple shear gives T = μ_s,T γ̇² / J_T.
//
// Three solvers: `explicit_euler` (the thesis' method, with a step from the linearised relaxation
// rate and a stability check), `steady_temperature` (safeguarded Newton on √T, converges from any
// positive start), and `algebraic_temperature` (Eq. 4.28–4.32, the MFIX algebraic model; the
// thesis' initial guess).
//
// Strain-rate convention: `consistent` uses S:S (and D:D in 4.28) of D = ½(∇u + ∇uᵀ), as MFIX
// and OpenFOAM do (γ̇²/2 in simple shear). `gdot_squared` replaces S_ijS_ij by |γ̇|² = 2 S:S
// (γ̇² in simple shear): it doubles the production and is what reproduces the thesis' Table 4.1
// "PTE solution" column through Eq. 4.28 (docs/physics.md, Table 4.1 and corrections (e)). Use
// it only for that.
// Eigen-using functions are templates (template <int Lazy = 0>), instantiated only where called: flow_state.hpp.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "rheodem/closure/flow_state.hpp"
#include "rheodem/closure/ktgf.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::pte {

enum class strain_invariant { consistent, gdot_squared };

/// K3 of Eq. 4.31: `mfix_2005` has ½(3e+1) (post-2005 MFIX, as printed in the thesis);
/// `mfix_1993` has 1 there (MFIX theory guide 1993, OpenFOAM, van Wachem).
enum class k3_form { mfix_2005, mfix_1993 };

struct options {
  ktgf::params kt{};
  strain_invariant invariant = strain_invariant::consistent;
  k3_form k3 = k3_form::mfix_2005;
};

struct result {
  double T = 0;          ///< granular temperature
  int iterations = 0;    ///< Newton iterations or Euler steps
  double residual = 0;   ///< |production − dissipation| / production at T
  bool converged = false;
};

/// Energy balance (3/2) ρ_s ν dT/dt = a T + c √T − J T^{3/2} of a homogeneous state.
struct balance {
  double a = 0, c = 0, J = 0, heat_capacity = 0;  // heat_capacity = (3/2) ρ_s ν

  double rhs(double T) const noexcept {
    const double x = std::sqrt(T);
    return a * T + c * x - J * T * x;
  }
  /// Production a T + c √T (≥ 0 in shear).
  double production(double T) const noexcept { return a * T + c * std::sqrt(T); }
  /// Closed-form steady state: positive root of J x² − a x − c = 0, T = x².
  double steady_T() const noexcept {
    const double x = (a + std::sqrt(a * a + 4.0 * J * c)) / (2.0 * J);
    return x * x;
  }
  /// Linearised relaxation rate λ = −(d rhs/dT)/heat_capacity at the steady state T*; with
  /// J x*² = a x* + c it is (a/2 + c/x*)/heat_capacity. Explicit Euler is stable for dt < 2/λ and
  /// monotone for dt < 1/λ.
  double relaxation_rate() const noexcept {
    const double x = std::sqrt(steady_T());
    return (0.5 * a + c / x) / heat_capacity;
  }
};

namespace detail {
template <int Lazy = 0>
inline double shear_invariant(const lazy::mat3<Lazy>& A, strain_invariant inv) noexcept {
  const double aa = double_dot(A, A);
  return inv == strain_invariant::gdot_squared ? 2.0 * aa : aa;
}
inline double relative_residual(const balance& b, double T) noexcept {
  const double prod = std::abs(b.production(T));
  const double r = std::abs(b.rhs(T));
  return prod > 0 ? r / prod : r;
}
}  // namespace detail

/// Builds the balance; throws domain_error for an invalid state, and for e = 1 (J_coll ≡ 0: no
/// steady state exists under shear, T grows without bound).
template <int Lazy = 0>
inline balance make_balance(const lazy::type<flow_state, Lazy>& s, const options& o = {}) {
  closure::detail::require_material(s);
  const ktgf::scaled k = ktgf::scaled_coefficients(s, o.kt);
  if (!(k.J_T > 0.0)) throw domain_error("e", s.e, "< 1 for a steady temperature (J_coll = 0 at e = 1)");
  const lazy::mat3<Lazy> D = rate_of_strain(s.grad_u);
  const double trD = D.trace();
  balance b;
  b.a = -k.p_T * trD;
  b.c = k.eta_mu_b_T * trD * trD + 2.0 * k.mu_s_T * detail::shear_invariant(deviator(D), o.invariant);
  b.J = k.J_T;
  b.heat_capacity = 1.5 * s.rho_s * s.nu;
  return b;
}

/// Algebraic granular temperature (4.28–4.32), MFIX `GT_ALGEBRAIC`; "S_ii" and "S_ijS_ij" there
/// are tr D and D:D of the full D (MFIX GT_ALGEBRAIC; docs/physics.md, corrections (g)).
template <int Lazy = 0>
inline double algebraic_temperature(const lazy::type<flow_state, Lazy>& s, const options& o = {}) {
  closure::detail::require_material(s);
  if (!(s.e < 1.0)) throw domain_error("e", s.e, "< 1 for the algebraic temperature (K4 = 0 at e = 1)");
  const ktgf::scaled k = ktgf::scaled_coefficients(s, o.kt);  // validates ν and supplies g0
  const double e = s.e, nu = s.nu, g0 = k.g0, d = s.d, rs = s.rho_s;
  const double sqpi = std::sqrt(std::numbers::pi);
  const double k3_first = o.k3 == k3_form::mfix_2005 ? 0.5 * (3.0 * e + 1.0) : 1.0;
  const double K1 = 2.0 * (1.0 + e) * rs * g0;                                        // (4.29)
  const double K3 = 0.5 * d * rs *
                    (sqpi / (3.0 * (3.0 - e)) * (k3_first + 0.4 * (1.0 + e) * (3.0 * e - 1.0) * nu * g0) +
                     8.0 * nu * g0 * (1.0 + e) / (5.0 * sqpi));                        // (4.31)
  const double K2 = 4.0 * d * rs * (1.0 + e) * nu * g0 / (3.0 * sqpi) - 2.0 / 3.0 * K3;  // (4.30)
  const double K4 = 12.0 * (1.0 - e * e) * rs * g0 / (d * sqpi);                      // (4.32)
  const lazy::mat3<Lazy> D = rate_of_strain(s.grad_u);
  const double trD = D.trace();
  const double DD = detail::shear_invariant(D, o.invariant);
  const double disc = K1 * K1 * trD * trD * nu * nu + 4.0 * K4 * nu * (K2 * trD * trD + 2.0 * K3 * DD);
  if (!(disc >= 0.0)) throw domain_error("grad_u", trD, "a strain rate with a real algebraic temperature (discriminant >= 0)");
  const double x = (-K1 * nu * trD + std::sqrt(disc)) / (2.0 * nu * K4);              // (4.28)
  return x * x;
}

struct newton_options {
  double T0 = 0;          ///< start; ≤ 0 picks the algebraic temperature
  double rel_tol = 1e-14;
  int max_iterations = 200;
};

/// Steady temperature by Newton on x = √T for r(x) = a x + c − J x² (the balance divided by √T),
/// safeguarded by bisection inside a bracket [lo, hi] with r(lo) ≥ 0 > r(hi): r is concave with
/// r(0) = c ≥ 0, so the positive root is unique and any positive start converges.
template <int Lazy = 0>
inline result steady_temperature(const lazy::type<flow_state, Lazy>& s, const options& o = {}, const newton_options& n = {}) {
  const balance b = make_balance(s, o);
  rheodem::detail::require_finite("T0", n.T0);
  rheodem::detail::require_positive("rel_tol", n.rel_tol);
  if (b.c <= 0.0 && b.a <= 0.0) return {0.0, 0, 0.0, true};  // no production: T = 0
  auto r = [&](double x) { return b.a * x + b.c - b.J * x * x; };
  double x = std::sqrt(n.T0 > 0 ? n.T0 : algebraic_temperature(s, o));
  if (!(x > 0.0) || !std::isfinite(x)) x = 1.0;
  double lo = 0.0, hi = x;
  while (r(hi) >= 0.0) {
    lo = hi;
    hi *= 2.0;
    if (!std::isfinite(hi)) throw convergence_error("pte::steady_temperature: no upper bracket");
  }
  for (int it = 1; it <= n.max_iterations; ++it) {
    const double f = r(x);
    if (f > 0.0) lo = std::max(lo, x); else hi = std::min(hi, x);
    const double df = b.a - 2.0 * b.J * x;
    double xn = (df < 0.0) ? x - f / df : 0.5 * (lo + hi);
    if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    const bool done = std::abs(xn - x) <= n.rel_tol * xn;
    x = xn;
    if (done) {
      const double T = x * x;
      return {T, it, detail::relative_residual(b, T), true};
    }
  }
  throw convergence_error("pte::steady_temperature: no convergence in " + std::to_string(n.max_iterations) +
                          " iterations (last T = " + std::to_string(x * x) + ")");
}

struct euler_options {
  double T0 = 0;            ///< start; ≤ 0 picks the algebraic temperature (as the thesis does)
  double dt = 0;            ///< time step; ≤ 0 picks dt_fraction / λ
  double dt_fraction = 0.5; ///< automatic step as a fraction of 1/λ (< 1: monotone)
  double rel_tol = 1e-13;   ///< stop when |ΔT| < rel_tol · T
  long max_steps = 10'000'000;
};

/// Explicit Euler in time to the steady state, as in the thesis. A given dt is checked against
/// the stability bound 2/λ of the linearised balance first (domain_error if violated); the
/// automatic one is dt_fraction/λ. Throws convergence_error when max_steps is reached or T leaves
/// (0, ∞).
template <int Lazy = 0>
inline result explicit_euler(const lazy::type<flow_state, Lazy>& s, const options& o = {}, const euler_options& eo = {}) {
  const balance b = make_balance(s, o);
  rheodem::detail::require_finite("dt", eo.dt);
  rheodem::detail::require_open("dt_fraction", eo.dt_fraction, 0.0, 2.0);
  rheodem::detail::require_positive("rel_tol", eo.rel_tol);
  if (b.c <= 0.0 && b.a <= 0.0) return {0.0, 0, 0.0, true};
  const double lambda = b.relaxation_rate();
  const double dt = eo.dt > 0 ? eo.dt : eo.dt_fraction / lambda;
  if (!(dt * lambda < 2.0)) {
    throw domain_error("dt", dt, "< 2/lambda = " + std::to_string(2.0 / lambda) +
                                     " (explicit Euler is unstable above it; lambda = linearised relaxation rate)");
  }
  double T = eo.T0 > 0 ? eo.T0 : algebraic_temperature(s, o);
  for (long step = 1; step <= eo.max_steps; ++step) {
    const double dT = dt * b.rhs(T) / b.heat_capacity;
    const double Tn = T + dT;
    if (!(Tn > 0.0) || !std::isfinite(Tn)) {
      throw convergence_error("pte::explicit_euler: T left (0, inf) at step " + std::to_string(step) +
                              "; reduce dt or start closer to the steady state");
    }
    T = Tn;
    if (std::abs(dT) < eo.rel_tol * T) {
      return {T, static_cast<int>(std::min<long>(step, 2'147'483'647L)), detail::relative_residual(b, T), true};
    }
  }
  throw convergence_error("pte::explicit_euler: no steady state after " + std::to_string(eo.max_steps) + " steps");
}

/// The state with T replaced by the steady temperature (Newton solver).
template <int Lazy = 0>
inline flow_state with_steady_temperature(flow_state s, const options& o = {}) {
  s.T = steady_temperature(s, o).T;
  return s;
}

}  // namespace rheodem::closure::pte
