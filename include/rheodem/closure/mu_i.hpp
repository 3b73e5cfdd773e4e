// rheodem/closure/mu_i.hpp — μ(I) rheology of Jop, Forterre & Pouliquen (2006)
// (thesis 4.37–4.39 with 4.38 corrected; docs/physics.md, corrections (f), (i)):
//
//   I = |γ̇| d / √(P/ρ_s)                       (the thesis prints √(P ρ_s): not a velocity)
//   μ(I) = μ_s + (μ_2 − μ_s)/(I0/I + 1)          (4.39)
//   σ = P I − μ(I) P γ̇_ij/|γ̇|,  γ̇_ij = 2 S_ij,  |γ̇| = √(2 S:S)   (compression-positive; τ = μ P)
//
// Glass-bead constants: μ_s = tan 20.9°, μ_2 = tan 32.76°, I0 = 0.279. The model is
// incompressible; for a compressible ∇u the direction is taken from the deviator S, so that
// tr σ/3 = P always. At |γ̇| → 0 the direction is regularised with √(2 S:S + ε²).
// P is supplied (Jop–DEM) or taken from the KTGF at the PTE steady temperature (Jop–KT).
// Eigen-using functions are templates (template <int Lazy = 0>), instantiated only where called: flow_state.hpp.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <numbers>

#include "rheodem/closure/flow_state.hpp"
#include "rheodem/closure/ktgf.hpp"
#include "rheodem/closure/pte.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::mu_i {

struct params {
  double mu_s = 0.3818628674187188;  ///< tan 20.9°
  double mu_2 = 0.6434683848584607;  ///< tan 32.76°
  double I0 = 0.279;
  double strain_rate_floor = 1e-12;  ///< ε of the direction regularisation [1/s]
};

inline void check(const params& p) {
  rheodem::detail::require_non_negative("mu_s", p.mu_s);
  rheodem::detail::require_finite("mu_2", p.mu_2);
  if (!(p.mu_2 >= p.mu_s)) throw domain_error("mu_2", p.mu_2, ">= mu_s");
  rheodem::detail::require_positive("I0", p.I0);
  rheodem::detail::require_positive("strain_rate_floor", p.strain_rate_floor);
}

/// I = |γ̇| d / √(P/ρ_s) (4.38 corrected).
inline double inertial_number(double gdot_abs, double P, double d, double rho_s) {
  rheodem::detail::require_non_negative("|gdot|", gdot_abs);
  rheodem::detail::require_positive("pressure", P);
  rheodem::detail::require_positive("d", d);
  rheodem::detail::require_positive("rho_s", rho_s);
  return gdot_abs * d / std::sqrt(P / rho_s);
}

/// μ(I) (4.39), written as μ_s + Δμ I/(I0 + I) so that I = 0 and I = ∞ are exact.
inline double friction(double I, const params& p = {}) {
  check(p);
  if (std::isnan(I) || I < 0.0) throw domain_error("I", I, ">= 0 (+inf allowed: mu = mu_2)");
  if (std::isinf(I)) return p.mu_2;
  return p.mu_s + (p.mu_2 - p.mu_s) * I / (p.I0 + I);
}

struct response {
  Eigen::Matrix3d stress;
  double inertial_number, friction, pressure, shear_stress;
};

/// Stress at pressure P for the state's ∇u, d, ρ_s (Jop–DEM when P comes from DEM).
template <int Lazy = 0>
inline response evaluate(const lazy::type<flow_state, Lazy>& s, double P, const params& p = {}) {
  check(p);
  closure::detail::require_finite("grad_u", s.grad_u);
  const lazy::mat3<Lazy> S = deviator(rate_of_strain(s.grad_u));
  const double g2 = 2.0 * double_dot(S, S);
  const double gabs = std::sqrt(g2);
  const double I = inertial_number(gabs, P, s.d, s.rho_s);
  const double mu = friction(I, p);
  const double eps = p.strain_rate_floor;
  response r;
  r.stress = P * lazy::mat3<Lazy>::Identity() - (mu * P * 2.0 / std::sqrt(g2 + eps * eps)) * S;
  r.inertial_number = I;
  r.friction = mu;
  r.pressure = P;
  r.shear_stress = mu * P * gabs / std::sqrt(g2 + eps * eps);
  return r;
}

/// Jop–KT: P = Lun pressure at the PTE steady temperature of the state (state.T is ignored).
template <int Lazy = 0>
inline response evaluate_kt(const lazy::type<flow_state, Lazy>& s, const pte::options& o = {}, const params& p = {}) {
  const flow_state st = pte::with_steady_temperature(s, o);
  return evaluate(st, ktgf::pressure(st, o.kt), p);
}

}  // namespace rheodem::closure::mu_i
