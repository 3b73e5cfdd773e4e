// rheodem/closure/order_parameter_closure_fit.hpp — calibration of the global order-parameter
// closure (order_parameter_closure.hpp) against homogeneous-shear DEM states. Calibration, not
// evaluation: it allocates (Eigen dynamic matrices).
//
// Minimises Σ w_i² [ln ρ_model(ν, μ_p, k*, e) − ln ρ_DEM]² over the eight constants μ_ρ, q, b,
// s_0, a_k, c_e, c_μ, n (μ_ρ, s_0 and n as logarithms, so that they stay positive), the jamming
// point and the reference scales kept. Logarithms because ρ spans three decades (4e-4 to 0.92) and
// the DEM's error is relative. Weighted (default): w_i = 1/√(σ_i² + σ_m²), σ_i = op_err/op, σ_m the
// model's own scatter in ln ρ, solved with the fit so that χ²/dof = 1 (as chialvo_fit.hpp's
// fit_restitution): the DEM's error bars set the relative weights, and σ_m with them the standard
// errors. Unweighted: w_i = 1, s² = Σr²/(N − m). Levenberg–Marquardt (levenberg_marquardt.hpp) with
// an analytic Jacobian; linearised standard errors s √diag((JᵀJ)⁻¹), by the delta method for the
// constants fitted as logarithms.
// Templates (template <int Lazy = 0>) so that a TU that includes this header but calls nothing does not
// instantiate Eigen's solvers (flow_state.hpp).
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "rheodem/closure/levenberg_marquardt.hpp"
#include "rheodem/closure/order_parameter_closure.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::op_closure {

/// One steady homogeneous-shear state.
struct sample {
  double nu = 0, mu_p = 0, kstar = 0, e = 0.7;
  double op = 0;      ///< the DEM's ρ, > 0
  double op_err = 0;  ///< its standard error (> 0 for a weighted fit)
};

struct fit_options {
  bool weighted = true;
  int max_iterations = 500;
  double tolerance = 1e-13;
};

using rheodem::closure::fit::fitted_value;

struct fit_report {
  params fitted;                     ///< the start parameters with the eight constants replaced
  std::vector<fitted_value> values;  ///< the fitted constants, with standard errors
  int iterations = 0;
  double rms_log_residual = 0;    ///< √(mean (ln ρ_model − ln ρ_DEM)²), unweighted
  double rms_relative_error = 0;  ///< √(mean (ρ_model/ρ_DEM − 1)²)
  double median_relative_error = 0, max_relative_error = 0;
  bool weighted = false;
  double model_scatter = 0;     ///< σ_m of ln ρ (weighted fits)
  double chi2_reduced_dem = 0;  ///< χ²/dof with the DEM's errors alone (weighted fits)
};

namespace fit_detail {

inline constexpr int n_params = 8;
inline constexpr std::array<const char*, n_params> names = {
    "plateau_mu_ref", "plateau_friction_exponent", "plateau_kstar_exponent", "width",
    "width_kstar_exponent", "width_restitution", "width_friction_exponent", "rise_exponent"};
inline constexpr std::array<bool, n_params> is_log = {true, false, false, true, false, false, false, true};

inline std::array<double*, n_params> fields(params& p) {
  return {&p.plateau_mu_ref, &p.plateau_friction_exponent, &p.plateau_kstar_exponent, &p.width,
          &p.width_kstar_exponent, &p.width_restitution, &p.width_friction_exponent, &p.rise_exponent};
}

template <int Lazy = 0>
inline lazy::vecx<Lazy> get(params p) {
  const auto f = fields(p);
  lazy::vecx<Lazy> x(n_params);
  for (int k = 0; k < n_params; ++k) x(k) = is_log[k] ? std::log(*f[k]) : *f[k];
  return x;
}

template <int Lazy = 0>
inline void set(params& p, const lazy::vecx<Lazy>& x) {
  const auto f = fields(p);
  for (int k = 0; k < n_params; ++k) *f[k] = is_log[k] ? std::exp(x(k)) : x(k);
}

}  // namespace fit_detail

/// The eight constants of the closure from DEM states, from `start` (its jamming point and
/// reference scales are kept). Needs ≥ 9 states (≥ 10 weighted), with ≥ 2 distinct μ_p, k* and e
/// among those below the jamming point; every op > 0 (op_err > 0 when weighted).
template <int Lazy = 0>
inline fit_report fit(std::span<const sample> samples, const params& start = {}, const fit_options& opt = {}) {
  namespace fd = fit_detail;
  check(start);
  rheodem::detail::require_positive("max_iterations", opt.max_iterations);
  const Eigen::Index n = static_cast<Eigen::Index>(samples.size()), m = fd::n_params;
  if (n <= m + (opt.weighted ? 1 : 0))
    throw domain_error("samples", static_cast<double>(n), opt.weighted ? "> 9 (eight constants and the model scatter)"
                                                                      : "> 8 (eight constants)");
  std::vector<double> mus, ks, es, phi_c(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const sample& s = samples[i];
    check_state(s.nu, s.mu_p, s.kstar, s.e);
    rheodem::detail::require_positive("mu_p (fitted sample)", s.mu_p);
    rheodem::detail::require_positive("nu (fitted sample)", s.nu);
    rheodem::detail::require_open("op (fitted sample)", s.op, 0.0, 1.0);
    if (opt.weighted) rheodem::detail::require_positive("op_err (weighted fit)", s.op_err);
    phi_c[i] = jamming_fraction(s.mu_p, s.e, start);
    if (s.nu < phi_c[i]) mus.push_back(s.mu_p), ks.push_back(s.kstar), es.push_back(s.e);
  }
  const auto distinct = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return static_cast<double>(std::unique(v.begin(), v.end()) - v.begin());
  };
  if (distinct(mus) < 2) throw domain_error("distinct mu_p below jamming", distinct(mus), ">= 2");
  if (distinct(ks) < 2) throw domain_error("distinct kstar below jamming", distinct(ks), ">= 2");
  if (distinct(es) < 2) throw domain_error("distinct e below jamming", distinct(es), ">= 2");

  lazy::vecx<Lazy> w = lazy::vecx<Lazy>::Ones(n);
  auto residuals = [&](const lazy::vecx<Lazy>& x, lazy::vecx<Lazy>& r, lazy::matx<Lazy>& J) {
    params p = start;
    fd::set(p, x);
    if (!(p.rise_exponent > 1.0)) return false;  // outside the law's domain: the step is rejected
    for (Eigen::Index i = 0; i < n; ++i) {
      const sample& s = samples[static_cast<std::size_t>(i)];
      const double lk = std::log(s.kstar / p.kstar_ref), lmu_r = std::log(s.mu_p / p.plateau_mu_ref);
      const double A = std::exp(p.plateau_friction_exponent * lmu_r + p.plateau_kstar_exponent * lk);
      const double dA = 1.0 / std::expm1(A);  // ∂ln ρ_max/∂A
      double lnrho = std::log(-std::expm1(-A));
      J.row(i).setZero();
      J(i, 0) = dA * (-p.plateau_friction_exponent * A);  // per ln μ_ρ
      J(i, 1) = dA * A * lmu_r;
      J(i, 2) = dA * A * lk;
      const double pc = phi_c[static_cast<std::size_t>(i)];
      if (s.nu < pc) {
        const double de = p.e_ref - s.e, lmu_s = std::log(s.mu_p / p.mu_ref);
        const double ls = std::log(p.width) - p.width_kstar_exponent * lk + p.width_restitution * de +
                          p.width_friction_exponent * lmu_s;
        const double lu = std::log(pc * (pc - s.nu) / s.nu) - ls;
        const double un = std::exp(p.rise_exponent * lu), g = un / (1.0 + un);
        lnrho -= std::log1p(un);
        const double ng = p.rise_exponent * g;  // ∂ln ρ/∂ln s
        J(i, 3) = ng;                            // per ln s_0
        J(i, 4) = -ng * lk;
        J(i, 5) = ng * de;
        J(i, 6) = ng * lmu_s;
        J(i, 7) = -g * lu * p.rise_exponent;  // per ln n
      }
      r(i) = w(i) * (lnrho - std::log(s.op));
      J.row(i) *= w(i);
    }
    return true;
  };
  const char* who = "op_closure::fit";
  fit::lm_result o = fit::levenberg_marquardt(residuals, fd::get(start), n, {opt.max_iterations, opt.tolerance, who});
  double scatter2 = 0, chi2_dem = 0;
  if (opt.weighted) {  // σ_m² and the weights (fit::fit_model_scatter)
    lazy::vecx<Lazy> sig2(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const sample& s = samples[static_cast<std::size_t>(i)];
      sig2(i) = std::pow(s.op_err / s.op, 2);
    }
    const fit::model_scatter_result sc = fit::fit_model_scatter(residuals, o, w, sig2, {opt.max_iterations, opt.tolerance, who});
    scatter2 = sc.scatter2;
    chi2_dem = sc.chi2_reduced;
  }
  const Eigen::ColPivHouseholderQR<lazy::matx<Lazy>> qr(o.J);
  if (qr.rank() < m)
    throw domain_error("rank of the Jacobian at the fit", static_cast<double>(qr.rank()),
                       "= 8: the samples do not determine every constant");
  const double s2 = o.r.squaredNorm() / static_cast<double>(n - m);
  const lazy::matx<Lazy> cov = s2 * (o.J.transpose() * o.J).inverse();
  fit_report rep;
  rep.fitted = start;
  fd::set(rep.fitted, o.x);
  for (int k = 0; k < m; ++k) {
    const double sd = std::sqrt(std::max(cov(k, k), 0.0));
    const double v = fd::is_log[k] ? std::exp(o.x(k)) : o.x(k);
    rep.values.push_back({fd::names[k], v, fd::is_log[k] ? v * sd : sd});
  }
  const lazy::vecx<Lazy> raw = o.r.cwiseQuotient(w);
  std::vector<double> rel(samples.size());
  double sum2 = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    rel[static_cast<std::size_t>(i)] = std::abs(std::expm1(raw(i)));
    sum2 += rel[static_cast<std::size_t>(i)] * rel[static_cast<std::size_t>(i)];
  }
  std::sort(rel.begin(), rel.end());
  const std::size_t h = rel.size() / 2;
  rep.median_relative_error = rel.size() % 2 ? rel[h] : 0.5 * (rel[h - 1] + rel[h]);
  rep.max_relative_error = rel.back();
  rep.rms_relative_error = std::sqrt(sum2 / static_cast<double>(n));
  rep.rms_log_residual = std::sqrt(raw.squaredNorm() / static_cast<double>(n));
  rep.iterations = o.iterations;
  rep.weighted = opt.weighted;
  rep.model_scatter = std::sqrt(scatter2);
  rep.chi2_reduced_dem = chi2_dem;
  return rep;
}

}  // namespace rheodem::closure::op_closure
