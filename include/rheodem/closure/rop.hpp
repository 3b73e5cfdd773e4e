// rheodem/closure/rop.hpp — refined order parameter (ROP) model, thesis 4.12–4.15 with the sign
// of A corrected (docs/physics.md, corrections (a)): the linear objective split of the total stress into
// fluidlike and solidlike parts, and its closed-form inverses.
//
//   σ0 = tr σ / 3,  b = σ/σ0 − I,   σ^f = σ0 (α I + β b) = β σ + (α − β) σ0 I,   σ^s = σ − σ^f
//   α(ρ) = 0.97 − 1.23ρ − 0.31ρ² + 0.57ρ³       (4.14)
//   β(ρ) = 0.96 − 1.69ρ + 0.75ρ² − 0.07ρ³       (4.15, A = +0.96; the thesis prints −0.96)
//
// The polynomials give α(0) = 0.97, β(0) = 0.96 (the text's "α = β = 1 at ρ = 0" is the fit's
// intent, not its value), α(1) = 0 exactly and β(1) = −0.05. β vanishes at ρ = 0.891205, so the
// fluid → total inverse is singular there and undefined beyond; it throws for β ≤ 0 or α ≤ 0.
// The solid → total inverse divides by 1−α and 1−β: for the ROP polynomials these are ≥ 0.03,
// but for coefficients that tend to 1 (Gao's (1−ρ)^n at ρ → 0) it is singular, and it throws when
// min(1−α, 1−β) < solid_inverse_min: below 10⁻³ a 0.1 % error in σ^s (well under DEM sampling
// noise) becomes a 100 % error in σ.
//
// The split is linear in σ, so it needs no σ0 ≠ 0 and commutes with rotations (objective).
// Eigen-using functions are templates (template <int Lazy = 0>), instantiated only where called: flow_state.hpp.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <string>

#include "rheodem/closure/flow_state.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::rop {

/// Root of β(ρ) = 0 in (0, 1), to 6 digits; the fluid inverse is defined for ρ below it.
inline constexpr double beta_root = 0.891205;
/// Smallest 1−α, 1−β the solid-side inverse accepts (see the header comment).
inline constexpr double solid_inverse_min = 1e-3;

inline void check_op(double rho) { rheodem::detail::require_closed("rho (order parameter)", rho, 0.0, 1.0); }

/// α(ρ), Eq. 4.14.
inline double alpha(double rho) {
  check_op(rho);
  return 0.97 + rho * (-1.23 + rho * (-0.31 + rho * 0.57));
}
/// β(ρ), Eq. 4.15 with A = +0.96.
inline double beta(double rho) {
  check_op(rho);
  return 0.96 + rho * (-1.69 + rho * (0.75 + rho * -0.07));
}

struct parts {
  Eigen::Matrix3d fluid;  ///< σ^f
  Eigen::Matrix3d solid;  ///< σ^s = σ − σ^f
};

/// Linear objective split with given coefficients (4.12–4.13; also Gao's 4.2–4.3 with γ = 0).
template <int Lazy = 0>
inline parts split(const lazy::mat3<Lazy>& sigma, double a, double b) {
  closure::detail::require_finite("sigma", sigma);
  rheodem::detail::require_finite("alpha", a);
  rheodem::detail::require_finite("beta", b);
  const double s0 = mean_stress(sigma);
  parts out;
  out.fluid = b * sigma + ((a - b) * s0) * lazy::mat3<Lazy>::Identity();
  out.solid = sigma - out.fluid;
  return out;
}
/// ROP split at order parameter ρ.
template <int Lazy = 0>
inline parts split(const lazy::mat3<Lazy>& sigma, double rho) { return split(sigma, alpha(rho), beta(rho)); }

/// Total stress from the fluidlike part: σ0 = tr σ^f/(3α), σ = (σ^f − (α−β) σ0 I)/β.
template <int Lazy = 0>
inline lazy::mat3<Lazy> total_from_fluid(const lazy::mat3<Lazy>& fluid, double a, double b) {
  closure::detail::require_finite("sigma_fluid", fluid);
  rheodem::detail::require_finite("alpha", a);
  rheodem::detail::require_finite("beta", b);
  if (!(a > 0.0)) throw domain_error("alpha", a, "> 0 for the fluid-side inverse");
  if (!(b > 0.0)) throw domain_error("beta", b, "> 0 for the fluid-side inverse");
  const double s0 = fluid.trace() / (3.0 * a);
  return (fluid - ((a - b) * s0) * lazy::mat3<Lazy>::Identity()) / b;
}
template <int Lazy = 0>
inline lazy::mat3<Lazy> total_from_fluid(const lazy::mat3<Lazy>& fluid, double rho) {
  check_op(rho);
  if (!(rho < beta_root)) {
    throw domain_error("rho (order parameter)", rho,
                       "in [0, 0.891205) for the fluid-side inverse (beta(rho) <= 0 beyond)");
  }
  return total_from_fluid(fluid, alpha(rho), beta(rho));
}

/// Total stress from the solidlike part: σ0 = tr σ^s/(3(1−α)), σ = (σ^s − (β−α) σ0 I)/(1−β).
template <int Lazy = 0>
inline lazy::mat3<Lazy> total_from_solid(const lazy::mat3<Lazy>& solid, double a, double b) {
  closure::detail::require_finite("sigma_solid", solid);
  rheodem::detail::require_finite("alpha", a);
  rheodem::detail::require_finite("beta", b);
  if (!(1.0 - a >= solid_inverse_min))
    throw domain_error("1 - alpha", 1.0 - a, ">= 1e-3 for the solid-side inverse (amplification <= 1000)");
  if (!(1.0 - b >= solid_inverse_min))
    throw domain_error("1 - beta", 1.0 - b, ">= 1e-3 for the solid-side inverse (amplification <= 1000)");
  const double s0 = solid.trace() / (3.0 * (1.0 - a));
  return (solid - ((b - a) * s0) * lazy::mat3<Lazy>::Identity()) / (1.0 - b);
}
template <int Lazy = 0>
inline lazy::mat3<Lazy> total_from_solid(const lazy::mat3<Lazy>& solid, double rho) {
  return total_from_solid(solid, alpha(rho), beta(rho));
}

}  // namespace rheodem::closure::rop
