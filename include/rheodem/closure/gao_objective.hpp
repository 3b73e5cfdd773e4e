// rheodem/closure/gao_objective.hpp — Gao et al. (2005) objective order-parameter model
// (thesis 4.2–4.8; docs/physics.md):
//
//   σ^f = σ0 { α I + β b + γ [ b·b − ⅓ tr(b·b) I ] },   σ^s = σ − σ^f,   b = σ/σ0 − I
//   α = (1−ρ)^{1.8},  β = (1−ρ)^{2.5}      (Gao's 2D Couette fit, 4.4–4.5); γ is not given: default 0.
//
// The γ term is traceless, so tr σ^f = 3ασ0 for every γ. With γ = 0 the model is linear and is
// inverted by rop::total_from_fluid / total_from_solid with these α, β.
// Eigen-using functions are templates (template <int Lazy = 0>), instantiated only where called: flow_state.hpp.
#pragma once

#include <Eigen/Core>

#include <cmath>

#include "rheodem/closure/flow_state.hpp"
#include "rheodem/closure/rop.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::gao {

struct coefficients {
  double alpha = 1.0, beta = 1.0, gamma = 0.0;
};

/// Gao's coefficients at order parameter ρ, with a chosen γ (default 0).
inline coefficients gao_coefficients(double rho, double gamma = 0.0) {
  rop::check_op(rho);
  rheodem::detail::require_finite("gamma", gamma);
  return {std::pow(1.0 - rho, 1.8), std::pow(1.0 - rho, 2.5), gamma};
}

/// Fluidlike stress (4.2). Needs σ0 = tr σ/3 > 0 (b is normalised by it; granular stress is
/// compressive).
template <int Lazy = 0>
inline lazy::mat3<Lazy> fluid_stress(const lazy::mat3<Lazy>& sigma, const coefficients& c) {
  closure::detail::require_finite("sigma", sigma);
  rheodem::detail::require_finite("alpha", c.alpha);
  rheodem::detail::require_finite("beta", c.beta);
  rheodem::detail::require_finite("gamma", c.gamma);
  const double s0 = mean_stress(sigma);
  if (!(s0 > 0.0)) throw domain_error("sigma0 (tr sigma / 3)", s0, "> 0 (compression-positive stress)");
  const lazy::mat3<Lazy> I = lazy::mat3<Lazy>::Identity();
  const lazy::mat3<Lazy> b = sigma / s0 - I;                               // (4.6)
  const lazy::mat3<Lazy> b2 = b * b;                                       // (4.7)
  return s0 * (c.alpha * I + c.beta * b + c.gamma * (b2 - (b2.trace() / 3.0) * I));  // (4.2), (4.8)
}

template <int Lazy = 0>
inline rop::parts split(const lazy::mat3<Lazy>& sigma, const coefficients& c) {
  rop::parts out;
  out.fluid = fluid_stress(sigma, c);
  out.solid = sigma - out.fluid;  // (4.3)
  return out;
}

}  // namespace rheodem::closure::gao
