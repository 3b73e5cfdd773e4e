// rheodem/closure/mu_i_fit.hpp — calibration of the μ(I) rheology (mu_i.hpp) and of its
// dilatancy law from measured (I, μ, φ) with their standard errors, as in the μ(I) literature
// (GDR MiDi 2004; da Cruz et al. 2005; Jop, Forterre & Pouliquen 2006):
//
//   μ(I) = μ_s + (μ_2 − μ_s) I/(I0 + I)       (weighted least squares in μ_s, μ_2, ln I0)
//   φ(I) = φ_c − a I                           (da Cruz et al. 2005's linear dilatancy, weighted)
//
// Weights are 1/σ² from the given standard errors (all 1 when none are given). The standard errors
// of the constants are the linearised ones, √diag(C) with C = s² (JᵀWJ)⁻¹ and s² = χ²/(n − p) the
// reduced chi-square (the convention of scipy's curve_fit with absolute_sigma = False): the scatter
// of the data about the law enters even when the error bars underestimate it. ln I0 is fitted so
// that I0 stays positive; its error is carried to I0 by the delta method.
// The functions are templates (template <int Lazy = 0>), instantiated only where called: flow_state.hpp.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "rheodem/closure/levenberg_marquardt.hpp"
#include "rheodem/closure/mu_i.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::mu_i {

struct estimate {
  double value = 0, std_error = 0;
};

struct friction_fit {
  params fitted;                 ///< μ_s, μ_2, I0 (other fields: the defaults)
  estimate mu_s, mu_2, I0;
  double chi2_reduced = 0;       ///< χ²/(n − 3)
  double max_relative_error = 0; ///< max |μ_fit − μ|/μ over the samples
  int iterations = 0;
};

struct dilatancy_fit {
  estimate phi_c, a;  ///< φ(I) = φ_c − a I
  double chi2_reduced = 0;
};

namespace fit_detail {

/// The weights 1/σ (all 1 without errors); a non-positive or non-finite σ is refused.
template <int Lazy = 0>
inline std::vector<double> inverse_sigmas(std::span<const double> err, std::size_t n, const char* name) {
  std::vector<double> w(n, 1.0);
  if (err.empty()) return w;
  if (err.size() != n)
    throw domain_error(std::string("size of ") + name, static_cast<double>(err.size()),
                       "= the number of samples (" + std::to_string(n) + ")");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(err[i] > 0) || !std::isfinite(err[i])) throw domain_error(name, err[i], "> 0 and finite (a standard error)");
    w[i] = 1.0 / err[i];
  }
  return w;
}

template <int Lazy = 0>
inline void require_samples(std::span<const double> I, std::span<const double> y, std::size_t min_n, const char* y_name) {
  if (I.size() != y.size())
    throw domain_error(std::string("size of ") + y_name, static_cast<double>(y.size()),
                       "= the number of I samples (" + std::to_string(I.size()) + ")");
  if (I.size() < min_n)
    throw domain_error("number of samples", static_cast<double>(I.size()),
                       ">= " + std::to_string(min_n) + " (more samples than fitted constants)");
  for (std::size_t i = 0; i < I.size(); ++i) {
    if (!(I[i] > 0) || !std::isfinite(I[i])) throw domain_error("I", I[i], "> 0 and finite");
    if (!std::isfinite(y[i])) throw domain_error(y_name, y[i], "finite");
  }
}

}  // namespace fit_detail

/// Weighted least-squares μ_s, μ_2, I0 from samples (I_k, μ_k ± σ_k); `start` is the first guess
/// (default: the glass-bead constants of mu_i.hpp). Needs at least 4 samples spread in I.
template <int Lazy = 0>
friction_fit fit_friction(std::span<const double> I, std::span<const double> mu, std::span<const double> mu_err = {},
                          const params& start = {}) {
  fit_detail::require_samples(I, mu, 4, "mu");
  check(start);
  const std::size_t n = I.size();
  const std::vector<double> w = fit_detail::inverse_sigmas(mu_err, n, "mu_err");
  lazy::vecx<Lazy> x(3);
  x << start.mu_s, start.mu_2, std::log(start.I0);
  auto model = [&](const lazy::vecx<Lazy>& p, lazy::vecx<Lazy>& r, lazy::matx<Lazy>& J) {
    const double ms = p(0), m2 = p(1), i0 = std::exp(p(2));
    if (!(ms >= 0 && m2 >= ms) || !std::isfinite(i0)) return false;
    for (std::size_t k = 0; k < n; ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      const double s = I[k] / (i0 + I[k]);  // ∂μ/∂μ_2; ∂μ/∂μ_s = 1 − s
      r(i) = w[k] * (ms + (m2 - ms) * s - mu[k]);
      J(i, 0) = w[k] * (1 - s);
      J(i, 1) = w[k] * s;
      J(i, 2) = w[k] * (-(m2 - ms) * s * i0 / (i0 + I[k]));  // ∂μ/∂ln I0
    }
    return true;
  };
  fit::lm_options opt;
  opt.who = "mu_i::fit_friction";
  const fit::lm_result o = fit::levenberg_marquardt(model, x, static_cast<Eigen::Index>(n), opt);
  const Eigen::Index m = 3;
  const lazy::matx<Lazy> JtJ = o.J.transpose() * o.J;
  const Eigen::FullPivLU<lazy::matx<Lazy>> lu(JtJ);
  if (lu.rank() < m)
    throw domain_error("rank of the fit's normal matrix", static_cast<double>(lu.rank()),
                       "= 3: the samples do not determine mu_s, mu_2 and I0 (spread them over I)");
  const double s2 = o.r.squaredNorm() / static_cast<double>(static_cast<Eigen::Index>(n) - m);
  const lazy::matx<Lazy> cov = s2 * lu.inverse();
  friction_fit f;
  f.fitted = start;
  f.fitted.mu_s = o.x(0);
  f.fitted.mu_2 = o.x(1);
  f.fitted.I0 = std::exp(o.x(2));
  f.mu_s = {f.fitted.mu_s, std::sqrt(std::max(cov(0, 0), 0.0))};
  f.mu_2 = {f.fitted.mu_2, std::sqrt(std::max(cov(1, 1), 0.0))};
  f.I0 = {f.fitted.I0, f.fitted.I0 * std::sqrt(std::max(cov(2, 2), 0.0))};  // delta method for ln I0
  f.chi2_reduced = s2;
  for (std::size_t k = 0; k < n; ++k)
    f.max_relative_error = std::max(f.max_relative_error, std::abs(friction(I[k], f.fitted) - mu[k]) / std::abs(mu[k]));
  f.iterations = o.iterations;
  return f;
}

/// Weighted linear least squares φ = φ_c − a I from samples (I_k, φ_k ± σ_k); at least 3 samples.
template <int Lazy = 0>
dilatancy_fit fit_dilatancy(std::span<const double> I, std::span<const double> phi, std::span<const double> phi_err = {}) {
  fit_detail::require_samples(I, phi, 3, "phi");
  const std::size_t n = I.size();
  const std::vector<double> w = fit_detail::inverse_sigmas(phi_err, n, "phi_err");
  // normal equations of the weighted straight line y = c0 + c1 I
  double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double wk = w[k] * w[k];
    S += wk, Sx += wk * I[k], Sy += wk * phi[k], Sxx += wk * I[k] * I[k], Sxy += wk * I[k] * phi[k];
  }
  const double D = S * Sxx - Sx * Sx;
  if (!(D > 0)) throw domain_error("spread of I", D, "> 0 (the samples need different I)");
  const double c0 = (Sxx * Sy - Sx * Sxy) / D, c1 = (S * Sxy - Sx * Sy) / D;
  double chi2 = 0;
  for (std::size_t k = 0; k < n; ++k) chi2 += std::pow(w[k] * (c0 + c1 * I[k] - phi[k]), 2);
  const double s2 = chi2 / static_cast<double>(n - 2);
  dilatancy_fit f;
  f.phi_c = {c0, std::sqrt(s2 * Sxx / D)};
  f.a = {-c1, std::sqrt(s2 * S / D)};
  f.chi2_reduced = s2;
  return f;
}

}  // namespace rheodem::closure::mu_i
