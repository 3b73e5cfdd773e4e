// rheodem/closure/levenberg_marquardt.hpp — the one nonlinear least-squares solver of the
// calibrations (fit.hpp's logistic OP curve, chialvo_fit.hpp's pressure and stress-ratio fits).
//
// Levenberg–Marquardt with multiplicative damping of diag(JᵀJ) (Marquardt's scaling, so the step
// does not depend on the units of the parameters): a step that lowers Σr² is accepted and the
// damping relaxed ×1/3, a step that does not (or leaves the model's domain, or is not finite) is
// rejected and the damping raised ×4. Stops at a stationary point: the step or the relative decrease
// of Σr² at rounding level, or no descent left in floating point. Calibration allocates (Eigen
// dynamic matrices); it is not an evaluation path.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <string>

#include "rheodem/closure/detail/lazy.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::fit {

/// A fitted constant with its standard error, as the calibrations report them (chialvo_fit.hpp,
/// order_parameter_closure_fit.hpp).
struct fitted_value {
  std::string name;
  double value = 0, std_error = 0;
};

struct lm_options {
  int max_iterations = 500;
  double tolerance = 1e-12;                 ///< stop when |step|_∞ ≤ tolerance (1 + |x|_∞)
  const char* who = "levenberg_marquardt";  ///< names the fit in errors
};

struct lm_result {
  Eigen::VectorXd x;  ///< the parameters at the minimum
  Eigen::MatrixXd J;  ///< the Jacobian there (for standard errors)
  Eigen::VectorXd r;  ///< the residuals there
  int iterations = 0;
};

/// Minimises Σ r_i(x)² over x from `x`, for n residuals. `model(x, r, J)` fills r (n) and
/// J = ∂r/∂x (n × dim x) and returns false where x lies outside the model's domain (such a step is
/// rejected). Throws domain_error if the model is not finite at the start, convergence_error after
/// max_iterations.
template <class Model>
lm_result levenberg_marquardt(Model&& model, lazy::type_for<Eigen::VectorXd, Model> x, Eigen::Index n, const lm_options& opt = {}) {
  using vecx = lazy::type_for<Eigen::VectorXd, Model>;  // lazy instantiation (detail/lazy.hpp)
  using matx = lazy::type_for<Eigen::MatrixXd, Model>;
  rheodem::detail::require_positive("max_iterations", opt.max_iterations);
  const Eigen::Index m = x.size();
  vecx r(n), rt(n);
  matx J(n, m), Jt(n, m);
  if (!model(x, r, J) || !r.allFinite() || !J.allFinite())
    throw domain_error(std::string(opt.who) + ": model at the start parameters", 0.0, "finite for every sample");
  double cost = r.squaredNorm(), damping = 1e-3;
  for (int it = 1; it <= opt.max_iterations; ++it) {
    const matx JtJ = J.transpose() * J;
    const vecx g = J.transpose() * r;
    bool accepted = false;
    for (int tries = 0; tries < 60 && !accepted; ++tries) {
      matx A = JtJ;
      A.diagonal() *= (1.0 + damping);
      const vecx step = A.ldlt().solve(-g);
      if (!step.allFinite()) {
        damping *= 4.0;
        continue;
      }
      const vecx xn = x + step;
      if (model(xn, rt, Jt) && rt.allFinite() && Jt.allFinite() && rt.squaredNorm() <= cost) {
        const bool small = step.template lpNorm<Eigen::Infinity>() <= opt.tolerance * (1.0 + x.template lpNorm<Eigen::Infinity>());
        const double old = cost;
        x = xn;
        r = rt;
        J = Jt;
        cost = r.squaredNorm();
        damping = std::max(damping / 3.0, 1e-15);
        accepted = true;
        // stationary: the step or the relative decrease of Σr² is at rounding level
        if (small || cost == 0.0 || old - cost <= 1e-15 * old) return {x, J, r, it};
      } else {
        damping *= 4.0;
      }
    }
    if (!accepted) return {x, J, r, it};  // no descent left in floating point: at the minimum
  }
  throw convergence_error(std::string(opt.who) + ": no convergence in " + std::to_string(opt.max_iterations) +
                          " iterations");
}

/// σ_m² and χ²/dof of a weighted fit (chialvo_fit.hpp, order_parameter_closure_fit.hpp).
struct model_scatter_result {
  double scatter2 = 0;      ///< σ_m², the model's own scatter added to the data's errors
  double chi2_reduced = 0;  ///< χ²/dof at the fit with the data's errors alone (σ_m = 0)
};

/// The weights of a fit whose residuals `model` multiplies by w (all 1 at the start), set to
/// w_i = 1/√(σ_i² + σ_m²) with σ_i² = sigma2(i) the data's own (relative) variances and σ_m² the
/// root of Σ r_i²/(σ_i² + σ_m²) = N − m, which decreases in σ_m² (0 when the data's errors alone
/// already give χ²/dof ≤ 1): alternates that root and a refit of `o` from its parameters until
/// σ_m² stops moving. The DEM's error bars then fix the relative weights, σ_m their scale, and the
/// standard errors follow from the weights. w and o are updated in place.
template <class Model, class Vector>
model_scatter_result fit_model_scatter(Model&& model, lm_result& o, Vector& w, const Vector& sigma2,
                                       const lm_options& opt) {
  const Eigen::Index n = o.r.size(), m = o.x.size();
  if (n <= m) throw domain_error("samples (weighted fit)", static_cast<double>(n), "> the number of fitted parameters");
  const double dof = static_cast<double>(n - m);
  Vector raw(n);
  double scatter2 = 0;
  bool converged = false;
  for (int outer = 0; outer < 100; ++outer) {
    raw = o.r.cwiseQuotient(w);
    const auto excess = [&](double s2) { return (raw.array().square() / (sigma2.array() + s2)).sum() - dof; };
    double lo = 0, hi = raw.squaredNorm() / dof;  // excess(hi) < 0
    if (excess(0.0) > 0.0) {
      for (int b = 0; b < 200 && hi - lo > 1e-15 * hi; ++b) (excess(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
    } else {
      hi = 0.0;
    }
    const double next = 0.5 * (lo + hi);
    converged = outer > 0 && std::abs(next - scatter2) <= 1e-10 * std::max(next, 1e-12);
    if (converged) break;  // o was fitted with the weights of scatter2
    scatter2 = next;
    for (Eigen::Index i = 0; i < n; ++i) w(i) = 1.0 / std::sqrt(sigma2(i) + scatter2);
    o = levenberg_marquardt(model, o.x, n, opt);
  }
  if (!converged) throw convergence_error(std::string(opt.who) + ": the model scatter did not settle in 100 refits");
  raw = o.r.cwiseQuotient(w);
  return {scatter2, (raw.array().square() / sigma2.array()).sum() / dof};
}

}  // namespace rheodem::closure::fit
