// rheodem/closure/fit.hpp — least-squares calibration of the OP models from DEM samples
// (thesis §4.4, Eq. 4.10–4.11; docs/physics.md, Fitting). Fitting allocates (Eigen dynamic matrices); it is
// calibration, not evaluation, so the allocation-free rule of the closures does not apply.
//
//  - fit_objective: (α, β, γ) of Gao's 4.2, or (α, β) of the linear 4.10, from N samples of the
//    total σ and fluidlike σ^f tensors. Each sample gives the six independent components
//    (xx, yy, zz, xy, xz, yz) of σ^f_ij = σ0 [α δ_ij + β b_ij + γ (b²_ij − ⅓ b²_ll δ_ij)], so
//    K is 6N × 3 (or 6N × 2), y holds the measured σ^f components, and the error is
//    ε̂ = ‖Kx − y‖₂ / ‖y‖₂ (4.11). (The thesis words y as "the total stress from DEM"; the
//    quantity fitted in 4.10 is σ^f, so y is the measured σ^f here.)
//  - fit_polynomial: coefficients c_0..c_n of Σ c_k ρ^k (the cubic form of 4.14–4.15) for
//    α(ρ) or β(ρ) samples.
//  - fit_op_logistic: the order parameter as a function of ν. The thesis gives only plots
//    (Fig. 4.5: flat below ν ≈ 0.57, a sharp rise near packing, saturating), so we use the smooth
//    monotone logistic ρ(ν) = ρ_max / (1 + exp(−(ν − ν_half)/w)), ρ_max ∈ (0, 1], w > 0, fitted by
//    Levenberg–Marquardt in (ρ_max, ν_half, ln w).
// The functions here are templates (template <int Lazy = 0>) only so that a translation unit that
// includes this header but calls none of them does not instantiate Eigen's solvers: header-only
// code pays its compile time in every user's TU (docs/performance.md, compile time).
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>

#include "rheodem/closure/flow_state.hpp"
#include "rheodem/closure/levenberg_marquardt.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::fit {

/// ε̂ = ‖Kx − y‖₂ / ‖y‖₂, Eq. 4.11.
template <int Lazy = 0>
inline double relative_error(const lazy::matx<Lazy>& K, const lazy::vecx<Lazy>& x, const lazy::vecx<Lazy>& y) {
  const double ny = y.norm();
  if (!(ny > 0.0)) throw domain_error("|y|", ny, "> 0 (relative error of an all-zero target)");
  return (K * x - y).norm() / ny;
}

struct linear_system {
  Eigen::MatrixXd K;
  Eigen::VectorXd y;
};

/// The 6N × (2 or 3) system of 4.2 / 4.10. Throws for mismatched sizes, no samples, σ0 ≤ 0.
template <int Lazy = 0>
inline linear_system objective_system(std::span<const lazy::mat3<Lazy>> total,
                                      std::span<const lazy::mat3<Lazy>> fluid, bool with_gamma) {
  if (total.size() != fluid.size())
    throw domain_error("fluid samples", static_cast<double>(fluid.size()), "as many as total samples");
  if (total.empty()) throw domain_error("samples", 0.0, ">= 1");
  const int n = static_cast<int>(total.size());
  const int m = with_gamma ? 3 : 2;
  linear_system sys{lazy::matx<Lazy>(6 * n, m), lazy::vecx<Lazy>(6 * n)};
  constexpr int ii[6] = {0, 1, 2, 0, 0, 1};
  constexpr int jj[6] = {0, 1, 2, 1, 2, 2};
  const lazy::mat3<Lazy> I = lazy::mat3<Lazy>::Identity();
  for (int k = 0; k < n; ++k) {
    closure::detail::require_finite("sigma", total[k]);
    closure::detail::require_finite("sigma_fluid", fluid[k]);
    const double s0 = mean_stress(total[k]);
    if (!(s0 > 0.0)) throw domain_error("sigma0 of a sample", s0, "> 0");
    const lazy::mat3<Lazy> b = total[k] / s0 - I;
    const lazy::mat3<Lazy> b2 = b * b;
    const lazy::mat3<Lazy> nl = b2 - (b2.trace() / 3.0) * I;
    for (int c = 0; c < 6; ++c) {
      const int r = 6 * k + c;
      sys.K(r, 0) = s0 * I(ii[c], jj[c]);
      sys.K(r, 1) = s0 * b(ii[c], jj[c]);
      if (with_gamma) sys.K(r, 2) = s0 * nl(ii[c], jj[c]);
      sys.y(r) = fluid[k](ii[c], jj[c]);
    }
  }
  return sys;
}

struct objective_fit {
  double alpha = 0, beta = 0, gamma = 0;
  double relative_error = 0;  ///< ε̂ of Eq. 4.11
  bool with_gamma = false;
};

/// Least-squares (α, β[, γ]) from samples (column-pivoted QR; throws if the samples do not
/// determine every coefficient, e.g. all isotropic, which leaves β free).
template <int Lazy = 0>
inline objective_fit fit_objective(std::span<const lazy::mat3<Lazy>> total, std::span<const lazy::mat3<Lazy>> fluid,
                                   bool with_gamma = false) {
  const linear_system sys = objective_system(total, fluid, with_gamma);
  const Eigen::ColPivHouseholderQR<lazy::matx<Lazy>> qr(sys.K);
  if (qr.rank() < sys.K.cols())
    throw domain_error("rank of the sample matrix", static_cast<double>(qr.rank()),
                       "= number of coefficients (samples must be anisotropic and, for gamma, varied)");
  const lazy::vecx<Lazy> x = qr.solve(sys.y);
  objective_fit f;
  f.alpha = x(0);
  f.beta = x(1);
  f.gamma = with_gamma ? x(2) : 0.0;
  f.with_gamma = with_gamma;
  f.relative_error = relative_error(sys.K, x, sys.y);
  return f;
}

struct polynomial_fit {
  Eigen::VectorXd coefficients;  ///< c_0, c_1, ..., c_degree
  double relative_error = 0;

  template <int Lazy = 0>
  double operator()(double x) const noexcept {
    double v = 0.0;
    for (Eigen::Index k = coefficients.size() - 1; k >= 0; --k) v = v * x + coefficients(k);
    return v;
  }
};

/// Least-squares polynomial of the given degree through (x_k, y_k) (e.g. α(ρ) with degree 3).
template <int Lazy = 0>
inline polynomial_fit fit_polynomial(std::span<const double> x, std::span<const double> y, int degree = 3) {
  if (x.size() != y.size()) throw domain_error("y samples", static_cast<double>(y.size()), "as many as x samples");
  if (degree < 0) throw domain_error("degree", degree, ">= 0");
  if (x.size() < static_cast<std::size_t>(degree) + 1)
    throw domain_error("samples", static_cast<double>(x.size()), ">= degree + 1");
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  lazy::matx<Lazy> V(n, degree + 1);
  lazy::vecx<Lazy> Y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    rheodem::detail::require_finite("x", x[i]);
    rheodem::detail::require_finite("y", y[i]);
    double p = 1.0;
    for (int k = 0; k <= degree; ++k, p *= x[i]) V(i, k) = p;
    Y(i) = y[i];
  }
  const Eigen::ColPivHouseholderQR<lazy::matx<Lazy>> qr(V);
  if (qr.rank() < V.cols()) throw domain_error("distinct x samples", static_cast<double>(qr.rank()), ">= degree + 1");
  polynomial_fit f;
  f.coefficients = qr.solve(Y);
  f.relative_error = relative_error(V, f.coefficients, Y);
  return f;
}

/// ρ(ν) = ρ_max / (1 + exp(−(ν − ν_half)/w)).
struct logistic {
  double rho_max = 1.0, nu_half = 0.6, width = 0.01;
  double operator()(double nu) const noexcept { return rho_max / (1.0 + std::exp(-(nu - nu_half) / width)); }
};

struct logistic_fit {
  logistic model;
  double rms = 0;  ///< root-mean-square residual of ρ
  int iterations = 0;
};

/// Levenberg–Marquardt fit (levenberg_marquardt.hpp) of the logistic OP curve. `guess.width <= 0` picks a start from the
/// data (ρ_max from the largest sample, ν_half where ρ crosses half of it). Throws
/// convergence_error if no step reduces the residual to a stationary point in max_iterations.
template <int Lazy = 0>
inline logistic_fit fit_op_logistic(std::span<const double> nu, std::span<const double> rho, logistic guess = {0, 0, 0},
                                    int max_iterations = 500) {
  if (nu.size() != rho.size()) throw domain_error("rho samples", static_cast<double>(rho.size()), "as many as nu samples");
  if (nu.size() < 3) throw domain_error("samples", static_cast<double>(nu.size()), ">= 3");
  const Eigen::Index n = static_cast<Eigen::Index>(nu.size());
  double numin = nu[0], numax = nu[0], rmax = 0.0;
  for (std::size_t i = 0; i < nu.size(); ++i) {
    rheodem::detail::require_finite("nu", nu[i]);
    rheodem::detail::require_closed("rho", rho[i], 0.0, 1.0);
    numin = std::min(numin, nu[i]);
    numax = std::max(numax, nu[i]);
    rmax = std::max(rmax, rho[i]);
  }
  if (!(numax > numin)) throw domain_error("range of nu", numax - numin, "> 0");
  if (guess.width <= 0.0) {
    guess.rho_max = std::max(rmax, 1e-3);
    guess.width = (numax - numin) / 10.0;
    guess.nu_half = 0.5 * (numin + numax);
    double best = 2.0;
    for (std::size_t i = 0; i < nu.size(); ++i) {
      const double dist = std::abs(rho[i] - 0.5 * guess.rho_max);
      if (dist < best) { best = dist; guess.nu_half = nu[i]; }
    }
  }
  // Parameters (ρ_max, ν_half, ln w); ρ_max outside (0, 1] is outside the model's domain.
  auto model = [&](const lazy::vecx<Lazy>& q, lazy::vecx<Lazy>& r, lazy::matx<Lazy>& J) {
    if (!(q(0) > 0.0 && q(0) <= 1.0)) return false;
    const double w = std::exp(q(2));
    for (Eigen::Index i = 0; i < n; ++i) {
      const double z = std::exp(-(nu[i] - q(1)) / w);
      const double s = 1.0 / (1.0 + z);
      r(i) = logistic{q(0), q(1), w}(nu[i]) - rho[i];
      J(i, 0) = s;
      J(i, 1) = -q(0) * s * s * z / w;                   // ∂ρ/∂ν_half
      J(i, 2) = -q(0) * s * s * z * (nu[i] - q(1)) / w;  // ∂ρ/∂ln w
    }
    return true;
  };
  const lazy::vec3<Lazy> q0(std::clamp(guess.rho_max, 1e-6, 1.0), guess.nu_half, std::log(guess.width));
  const lm_result o = levenberg_marquardt(model, q0, n, {max_iterations, 1e-12, "fit::fit_op_logistic"});
  return {{o.x(0), o.x(1), std::exp(o.x(2))}, std::sqrt(o.r.squaredNorm() / static_cast<double>(n)), o.iterations};
}

}  // namespace rheodem::closure::fit
