// rheodem/closure/chialvo_fit.hpp — calibration of the Chialvo, Sun & Sundaresan 2012 closure
// (chialvo_sundaresan.hpp) against homogeneous-shear DEM samples. Like closure/fit.hpp this is
// calibration, not evaluation: it allocates (Eigen dynamic matrices).
//
// Two independent least-squares problems, because the model's pressure does not depend on the
// friction law and the friction law is evaluated at the measured inertial number:
//  - pressure: minimise Σ [ln p̂_model(ν, μ_p, γ̂) − ln p̂_DEM]². Logarithms because p̂ spans
//    orders of magnitude across the regimes and the DEM error is relative (≈ multiplicative).
//    Free: a_qs, a_int, a_inertial (fitted as logarithms, so they stay positive); optionally the
//    three exponents; optionally φ_c: one value (samples of one μ_p), the end points of
//    φ_c(μ_p) = φ_c∞ + (φ_c0 − φ_c∞) exp(−μ_p/μ_ref), or all three of them; optionally the
//    friction law of a_qs (a_qs_0 and a_qs_mu_ref; a_qs is then its μ_p → ∞ value); optionally
//    the restitution terms β, c, s with the rest (the joint calibration of the defaults: samples
//    at every e, weighted by the DEM's errors and a model scatter; needed because with the
//    effective restitution's friction shift the restitution factor is not 1 at e_ref).
//  - stress ratio: minimise Σ [μ_model(μ_p, I) − μ_DEM]², I = γ̂/√p̂_DEM (= |γ̇| d/√(p/ρ_s)).
//    Free: dmu, I0 (as ln I0), the μ_c(μ_p) law chosen the same way as φ_c, optionally the
//    exponent of (I0/I).
// Both are solved by Levenberg–Marquardt (levenberg_marquardt.hpp, shared with fit_op_logistic)
// with analytic Jacobians; standard errors are the linearised ones, s √diag((JᵀJ)⁻¹) with
// s² = Σr²/(N − m).
// Caveat: with φ_c free, a state within ~1e-3 of φ_c makes Σr² non-smooth in φ_c (∂ln p̂_qs/∂φ_c
// ∝ Δφ^{−1/3}); if the minimum sits on such a kink the iteration crawls and convergence_error is
// thrown. Keep φ_c fixed, or leave such states out.
// The functions here are templates (template <int Lazy = 0>) only so that a translation unit that
// includes this header but calls none of them does not instantiate Eigen's solvers: header-only
// code pays its compile time in every user's TU (docs/performance.md, compile time).
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>  // inverse() for the parameter covariance
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "rheodem/closure/chialvo_sundaresan.hpp"
#include "rheodem/closure/levenberg_marquardt.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::chialvo {

/// One steady homogeneous-shear state in the model's variables.
struct sample {
  double nu = 0;         ///< solid volume fraction
  double mu_p = 0;       ///< particle friction coefficient
  double gamma_hat = 0;  ///< γ̇ √(ρ_s d³/k_n) = 1/√k*
  double p_hat = 0;      ///< p d/k_n
  double friction = 0;   ///< τ/p
  double e = 0;          ///< restitution; 0: the calibration's e_ref (restitution factor 1)
  double p_rel_err = 0;  ///< standard error of p over p (≈ of ln p̂), for weighted fits; 0: unknown
};

/// The restitution of a sample: e_ref for a sample given at the calibration's e (e = 0).
inline double sample_restitution(const sample& s, const params& p) { return s.e == 0.0 ? p.e_ref : s.e; }

/// The restitution factor of a sample (params::restitution), at the sample's distance to jamming
/// Δφ = ν − φ_c(μ_p, e) (restitution_distance_weight): 1 at e_ref unless the friction shift of the
/// effective restitution is on (restitution_friction_shift).
inline double sample_restitution_factor(const sample& s, const params& p, double delta_phi) {
  return restitution_factor(sample_restitution(s, p), s.mu_p, p, delta_phi);
}

/// ∂ln F/∂β, ∂ln F/∂ln μ_e and ∂ln F/∂c of a sample below jamming (D = −Δφ > 0): with
/// ln F = −β g w L, g = (D/D_0)^c, w = restitution_fade, L = ln((1 − e_eff)/(1 − e_ref)).
struct restitution_gradient {
  double beta = 0, ln_mu_e = 0, c = 0;
};
inline restitution_gradient restitution_factor_gradient(const sample& s, const params& p, double delta_phi, double F) {
  const double g = restitution_distance_weight(delta_phi, p), wf = restitution_fade(s.mu_p, p),
               L = std::log((1.0 - effective_restitution(sample_restitution(s, p), s.mu_p, p)) / (1.0 - p.e_ref));
  restitution_gradient d;
  d.beta = -g * wf * L;
  if (p.restitution_mu_ref > 0.0) d.ln_mu_e = -p.restitution_exponent * g * L * wf * s.mu_p / p.restitution_mu_ref;
  d.c = std::log(F) * std::log(-delta_phi / p.restitution_distance_ref);  // ln F ln(D/D_0)
  return d;
}

/// The jamming point of a sample, φ_c(μ_p, e); φ_c(μ_p) for a sample at e_ref (e = 0).
inline double sample_jamming_fraction(const sample& s, const params& p) {
  return s.e == 0.0 ? jamming_fraction(s.mu_p, p) : jamming_fraction(s.mu_p, s.e, p);
}

/// A DEM state given with k* = k_n/(ρ_s d³ γ̇²) and its pressure and shear stress in any
/// consistent units (e.g. the homogeneous-shear scene: d = 1, ρ_s = 6/π, γ̇ = 1), optionally the
/// standard error of its pressure (same units; 0: unknown).
template <int Lazy = 0>
inline sample dem_sample(double nu, double mu_p, double kstar, double pressure, double shear_stress,
                         double rho_s, double d, double gdot, double e = 0.0, double pressure_err = 0.0) {
  rheodem::detail::require_positive("kstar", kstar);
  rheodem::detail::require_positive("rho_s", rho_s);
  rheodem::detail::require_positive("d", d);
  rheodem::detail::require_positive("gdot", gdot);
  rheodem::detail::require_positive("pressure", pressure);
  rheodem::detail::require_finite("shear_stress", shear_stress);
  const double kn = kstar * rho_s * d * d * d * gdot * gdot;
  if (e != 0.0) rheodem::detail::require_open("e", e, 0.0, 1.0);
  rheodem::detail::require_non_negative("pressure_err", pressure_err);
  return {nu, mu_p, 1.0 / std::sqrt(kstar), pressure * d / kn, shear_stress / pressure, e, pressure_err / pressure};
}

/// How a friction-dependent quantity (φ_c or μ_c) enters the fit.
enum class friction_law_fit {
  fixed,       ///< keep the start parameters' law
  single,      ///< one value for a data set of one μ_p (φ_c: phi_c_override; μ_c: μ_c0 = μ_c∞)
  end_points,  ///< x_0 and x_∞ of x_∞ + (x_0 − x_∞) exp(−μ_p/μ_ref), μ_ref kept (≥ 2 distinct μ_p)
  law,         ///< x_0, x_∞ and μ_ref (≥ 3 distinct μ_p)
};

struct pressure_fit_options {
  bool prefactors = true;  ///< a_qs, a_int, a_inertial
  bool exponents = false;  ///< exp_qs, exp_int, exp_inertial
  friction_law_fit phi_c = friction_law_fit::fixed;
  /// a_qs(μ_p): fixed (the start's law, or none) or law (a_qs_0 and a_qs_mu_ref; from
  /// a_qs_0 = a_qs/2, a_qs_mu_ref = 0.3 when the start has none)
  friction_law_fit a_qs = friction_law_fit::fixed;
  // The joint calibration (samples at every e, each with its e; e = 0: e_ref): the restitution
  // terms fitted with the rest, as they must be when the friction shift of the effective
  // restitution makes F ≠ 1 at e_ref (params::restitution_friction_shift).
  bool restitution = false;           ///< β (restitution_exponent), from 1 if the start's is 0
  bool restitution_distance = false;  ///< c (restitution_distance_exponent) of β (D/D_0)^c; needs restitution
  bool jamming_slope = false;         ///< s (phi_c_restitution_slope) of φ_c(μ_p, e)
  /// Weights 1/(σ_i² + σ_m²) on ln p̂ as in restitution_fit_options::weighted (all p_rel_err > 0).
  bool weighted = false;
  int max_iterations = 200;
  double tolerance = 1e-13;  ///< relative step size at which the iteration stops
};

struct friction_fit_options {
  bool dmu_I0 = true;             ///< dmu and I0
  bool exponent = false;          ///< mu_exponent
  friction_law_fit mu_c = friction_law_fit::single;
  int max_iterations = 200;
  double tolerance = 1e-13;
};

using rheodem::closure::fit::fitted_value;

struct fit_report {
  params fitted;                       ///< the start parameters with the fitted ones replaced
  std::vector<fitted_value> values;    ///< the fitted parameters, with standard errors
  int iterations = 0;
  double rms_residual = 0;        ///< √(Σr²/N): of ln p̂ (pressure) or of μ (stress ratio), unweighted
  double rms_relative_error = 0;  ///< √(mean (model/DEM − 1)²) of p̂ or of μ
  double max_relative_error = 0;  ///< max |model/DEM − 1|
  // Weighted fits only (restitution_fit_options::weighted):
  bool weighted = false;
  double model_scatter = 0;       ///< σ_m of ln p̂ added to the DEM's errors so that χ²/dof = 1
  double chi2_reduced_dem = 0;    ///< χ²/dof at the fit with the DEM's errors alone (σ_m = 0)
};

namespace fit_detail {

enum class slot {
  a_qs, a_int, a_inertial, exp_qs, exp_int, exp_inertial,
  phi_c_single, phi_c_0, phi_c_inf, phi_c_ref, a_qs_0, a_qs_ref,
  mu_c_single, mu_c_0, mu_c_inf, mu_c_ref, dmu, I0, mu_exponent,
  restitution_exponent, restitution_mu_ref, phi_c_restitution_slope, restitution_distance_exponent
};

inline const char* slot_name(slot s) noexcept {
  switch (s) {
    case slot::a_qs: return "a_qs";
    case slot::a_int: return "a_int";
    case slot::a_inertial: return "a_inertial";
    case slot::exp_qs: return "exp_qs";
    case slot::exp_int: return "exp_int";
    case slot::exp_inertial: return "exp_inertial";
    case slot::phi_c_single: return "phi_c";
    case slot::phi_c_0: return "phi_c_0";
    case slot::phi_c_inf: return "phi_c_inf";
    case slot::phi_c_ref: return "phi_c_mu_ref";
    case slot::a_qs_0: return "a_qs_0";
    case slot::a_qs_ref: return "a_qs_mu_ref";
    case slot::mu_c_single: return "mu_c";
    case slot::mu_c_0: return "mu_c_0";
    case slot::mu_c_inf: return "mu_c_inf";
    case slot::mu_c_ref: return "mu_c_ref";
    case slot::dmu: return "dmu";
    case slot::I0: return "I0";
    case slot::mu_exponent: return "mu_exponent";
    case slot::restitution_exponent: return "restitution_exponent";
    case slot::restitution_mu_ref: return "restitution_mu_ref";
    case slot::phi_c_restitution_slope: return "phi_c_restitution_slope";
    case slot::restitution_distance_exponent: return "restitution_distance_exponent";
  }
  return "";
}

/// Positive scale parameters are fitted as logarithms.
inline bool is_log(slot s) noexcept {
  return s == slot::a_qs || s == slot::a_int || s == slot::a_inertial || s == slot::phi_c_ref || s == slot::a_qs_ref ||
         s == slot::mu_c_ref || s == slot::I0 || s == slot::restitution_mu_ref;
}

inline double& field(params& p, slot s) noexcept {
  switch (s) {
    case slot::a_qs: return p.a_qs;
    case slot::a_int: return p.a_int;
    case slot::a_inertial: return p.a_inertial;
    case slot::exp_qs: return p.exp_qs;
    case slot::exp_int: return p.exp_int;
    case slot::exp_inertial: return p.exp_inertial;
    case slot::phi_c_single: return p.phi_c_override;
    case slot::phi_c_0: return p.phi_c_0;
    case slot::phi_c_inf: return p.phi_c_inf;
    case slot::phi_c_ref: return p.phi_c_mu_ref;
    case slot::a_qs_0: return p.a_qs_0;
    case slot::a_qs_ref: return p.a_qs_mu_ref;
    case slot::mu_c_single: return p.mu_c_0;  // written to both ends by set()
    case slot::mu_c_0: return p.mu_c_0;
    case slot::mu_c_inf: return p.mu_c_inf;
    case slot::mu_c_ref: return p.mu_c_ref;
    case slot::dmu: return p.dmu;
    case slot::I0: return p.I0;
    case slot::mu_exponent: return p.mu_exponent;
    case slot::restitution_exponent: return p.restitution_exponent;
    case slot::restitution_mu_ref: return p.restitution_mu_ref;
    case slot::phi_c_restitution_slope: return p.phi_c_restitution_slope;
    case slot::restitution_distance_exponent: return p.restitution_distance_exponent;
  }
  return p.a_qs;
}

template <int Lazy = 0>
inline void set(params& p, const std::vector<slot>& slots, const lazy::vecx<Lazy>& x) {
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const double v = is_log(slots[k]) ? std::exp(x(static_cast<Eigen::Index>(k))) : x(static_cast<Eigen::Index>(k));
    field(p, slots[k]) = v;
    if (slots[k] == slot::mu_c_single) p.mu_c_inf = v;
  }
}

template <int Lazy = 0>
inline lazy::vecx<Lazy> get(const params& p, const std::vector<slot>& slots) {
  lazy::vecx<Lazy> x(static_cast<Eigen::Index>(slots.size()));
  params q = p;
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const double v = field(q, slots[k]);
    x(static_cast<Eigen::Index>(k)) = is_log(slots[k]) ? std::log(v) : v;
  }
  return x;
}

// push_back, not insert(initializer_list): g++ 12 warns falsely (-Wstringop-overflow) on the latter.
template <int Lazy = 0>
inline void append(std::vector<slot>& v, std::initializer_list<slot> l) {
  for (slot s : l) v.push_back(s);
}

template <int Lazy = 0>
inline std::size_t distinct_frictions(std::span<const sample> s) {
  std::set<double> m;
  for (const auto& x : s) m.insert(x.mu_p);
  return m.size();
}

/// Adds the slots of a friction-dependent law; checks that the data can determine them.
template <int Lazy = 0>
inline void add_law(std::vector<slot>& slots, friction_law_fit mode, std::span<const sample> s, slot single, slot x0,
                    slot xinf, slot ref, const char* what) {
  const double distinct = static_cast<double>(distinct_frictions(s));
  switch (mode) {
    case friction_law_fit::fixed: return;
    case friction_law_fit::single:
      if (distinct != 1)
        throw domain_error(std::string("distinct mu_p in the samples (") + what + " fitted as one value)", distinct, "= 1");
      slots.push_back(single);
      return;
    case friction_law_fit::end_points:
      if (distinct < 2)
        throw domain_error(std::string("distinct mu_p in the samples (") + what + " end points)", distinct, ">= 2");
      append(slots, {x0, xinf});
      return;
    case friction_law_fit::law:
      if (distinct < 3)
        throw domain_error(std::string("distinct mu_p in the samples (") + what + " law)", distinct, ">= 3");
      append(slots, {x0, xinf, ref});
      return;
  }
}

template <int Lazy = 0>
inline void require_samples(std::span<const sample> s, std::size_t n_params, bool friction) {
  if (n_params == 0) throw domain_error("fitted parameters", 0.0, ">= 1 (every option is off)");
  if (s.size() < n_params)
    throw domain_error("samples", static_cast<double>(s.size()),
                       ">= the number of fitted parameters (" + std::to_string(n_params) + ")");
  for (const auto& x : s) {
    rheodem::detail::require_open("nu", x.nu, 0.0, 1.0);
    rheodem::detail::require_non_negative("mu_p", x.mu_p);
    rheodem::detail::require_positive("gamma_hat", x.gamma_hat);
    rheodem::detail::require_positive("p_hat", x.p_hat);
    rheodem::detail::require_finite("p_hat", x.p_hat);
    if (friction) {
      rheodem::detail::require_positive("friction (tau/p)", x.friction);
      rheodem::detail::require_finite("friction (tau/p)", x.friction);
    }
  }
}

/// The jamming point for the fit: like jamming_fraction, with ∂φ_c/∂(slot) for the φ_c slots.
template <int Lazy = 0>
inline double phi_c_and_gradient(const params& p, double mu_p, double& d0, double& dinf, double& dref) {
  if (p.phi_c_override > 0.0) {
    d0 = dinf = dref = 0.0;
    return p.phi_c_override;
  }
  const double e = std::exp(-mu_p / p.phi_c_mu_ref);
  d0 = e;
  dinf = 1.0 - e;
  dref = (p.phi_c_0 - p.phi_c_inf) * e * mu_p / p.phi_c_mu_ref;  // per ln μ_ref
  return p.phi_c_inf + (p.phi_c_0 - p.phi_c_inf) * e;
}

/// The shared solver (levenberg_marquardt.hpp), after checking that every fitted parameter moves
/// some sample: a parameter of a regime no sample is in would make JᵀJ singular.
template <class Residuals>
fit::lm_result solve(Residuals&& residuals, const lazy::type_for<Eigen::VectorXd, Residuals>& x0, Eigen::Index n, int max_iterations,
                     double tolerance, const std::vector<slot>& slots, const char* who) {
  lazy::type_for<Eigen::VectorXd, Residuals> r(n);
  lazy::type_for<Eigen::MatrixXd, Residuals> J(n, x0.size());
  if (residuals(x0, r, J) && J.allFinite())
    for (Eigen::Index k = 0; k < x0.size(); ++k)
      if (J.col(k).norm() == 0.0)
        throw domain_error(std::string("sensitivity of the samples to ") + slot_name(slots[static_cast<std::size_t>(k)]),
                           0.0, "> 0 (no sample in the regime that parameter describes)");
  return fit::levenberg_marquardt(residuals, x0, n, {max_iterations, tolerance, who});
}

/// rms and largest |relative error| of the samples at the fit, from each residual.
template <class RelativeError>
std::pair<double, double> relative_errors(Eigen::Index n, RelativeError&& relative_error) {
  double s2 = 0, mx = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double rel = relative_error(i);
    s2 += rel * rel;
    mx = std::max(mx, std::abs(rel));
  }
  return {std::sqrt(s2 / static_cast<double>(n)), mx};
}

template <int Lazy = 0>
inline fit_report finish(const lazy::type<fit::lm_result, Lazy>& o, params fitted, const std::vector<slot>& slots, double rms_rel,
                         double max_rel) {
  const Eigen::Index n = o.r.size(), m = o.x.size();
  const Eigen::ColPivHouseholderQR<lazy::matx<Lazy>> qr(o.J);
  if (qr.rank() < m)
    throw domain_error("rank of the Jacobian at the fit", static_cast<double>(qr.rank()),
                       "= the number of fitted parameters (" + std::to_string(m) +
                           "): the samples do not determine every parameter");
  const double s2 = n > m ? o.r.squaredNorm() / static_cast<double>(n - m) : 0.0;
  const lazy::matx<Lazy> cov = s2 * (o.J.transpose() * o.J).inverse();
  fit_report rep;
  set(fitted, slots, o.x);
  rep.fitted = fitted;
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    const double sd = std::sqrt(std::max(cov(i, i), 0.0));
    const double v = is_log(slots[k]) ? std::exp(o.x(i)) : o.x(i);
    rep.values.push_back({slot_name(slots[k]), v, is_log(slots[k]) ? v * sd : sd});  // delta method for ln x
  }
  rep.iterations = o.iterations;
  rep.rms_residual = std::sqrt(o.r.squaredNorm() / static_cast<double>(n));
  rep.rms_relative_error = rms_rel;
  rep.max_relative_error = max_rel;
  return rep;
}

/// The model's p̂ at a sample and the derivatives of ln p̂ by the model's quantities, which each
/// fit chains to its own slots (fit_pressure to all, fit_restitution to the restitution terms).
struct pressure_point {
  double model = 0;                   ///< p̂
  double d0 = 0, dinf = 0, dref = 0;  ///< ∂φ_c/∂(φ_c0, φ_c∞, ln μ_ref) of the law
  // a_qs(μ_p) = a_qs (1 − E) + a_qs_0 E, E = exp(−μ_p/μ_ref) (E = 0 without the law):
  // ∂ln p̂/∂(ln a_qs, a_qs_0, ln μ_ref) = Δφ^{α_qs}/p̂ · (a_qs (1 − E), E, (a_qs_0 − a_qs) E μ_p/μ_ref),
  // finite even where a_qs(μ_p) = 0 (a_qs_0 = 0 at μ_p = 0)
  double E = 0, q_over = 0;  ///< E and Δφ^{α_qs}/p̂
  double w_int = 1, w_in = 0;  ///< ∂ln p̂/∂ln p̂_int, ∂ln p̂/∂ln p̂_I
  double d_eqs = 0, d_eint = 0, d_ein = 0, d_phic = 0;  ///< by the three exponents and by φ_c
  restitution_gradient dF;  ///< of ln F, below jamming (with_restitution_gradient)
};

/// false where the parameters leave the model's domain (φ_c outside (0, 1), p̂ not > 0).
inline bool pressure_point_of(const sample& s, const params& p, bool with_restitution_gradient, pressure_point& o) {
  o = pressure_point{};
  double phi_c = phi_c_and_gradient(p, s.mu_p, o.d0, o.dinf, o.dref);
  if (s.e != 0.0 && p.phi_c_restitution_slope != 0.0) phi_c = sample_jamming_fraction(s, p);  // + the e-shift
  if (!(phi_c > 0.0 && phi_c < 1.0)) return false;
  const double dphi = s.nu - phi_c, lg = std::log(s.gamma_hat);
  o.E = p.a_qs_mu_ref > 0.0 ? std::exp(-s.mu_p / p.a_qs_mu_ref) : 0.0;
  const double qf = quasi_static_factor(s.mu_p, p);
  const double F = dphi < 0.0 ? sample_restitution_factor(s, p, dphi) : 1.0;
  const pressure_asymptotes a = pressure_asymptotes_of(dphi, s.gamma_hat, p, F, qf);
  const double pint = a.p_int;
  o.model = pint;
  o.d_eint = lg;
  if (dphi > 0.0) {
    const double pqs = a.p_qs;
    o.model = pqs + pint;
    o.q_over = std::pow(dphi, p.exp_qs) / o.model;
    const double w_qs = pqs / o.model;
    o.w_int = pint / o.model;
    o.d_eqs = w_qs * std::log(dphi);
    o.d_eint = o.w_int * lg;
    o.d_phic = -w_qs * p.exp_qs / dphi;
  } else if (dphi < 0.0) {
    const double D = -dphi;
    const double pin = a.p_in;
    o.model = 1.0 / (1.0 / pin + 1.0 / pint);
    o.w_in = o.model / pin;
    o.w_int = o.model / pint;
    o.d_eint = o.w_int * lg;
    o.d_ein = -o.w_in * std::log(D);
    // ∂ln p̂_I/∂D = −exp_I/D, D = φ_c − ν; ln F ∝ (D/D_0)^c: ∂ln F/∂D = c ln F/D (0 at F = 1)
    o.d_phic = -o.w_in * p.exp_inertial / D + o.w_in * p.restitution_distance_exponent * std::log(F) / D;
    if (with_restitution_gradient) o.dF = restitution_factor_gradient(s, p, dphi, F);
  }
  return o.model > 0.0;
}

/// The end of a fit on ln p̂ whose residuals are multiplied by w (all 1 unweighted): weighted, the
/// model scatter and the weights from the samples' p_rel_err (fit::fit_model_scatter); then the
/// report, with the unweighted residuals' errors.
template <class Residuals, class Vector>
fit_report finish_weighted(Residuals&& residuals, fit::lm_result& o, Vector& w, std::span<const sample> samples,
                           const params& p0, const std::vector<slot>& slots, bool weighted, int max_iterations,
                           double tolerance, const char* who) {
  const Eigen::Index n = o.r.size();
  fit::model_scatter_result sc;
  if (weighted) {
    Vector sig2(n);
    for (Eigen::Index i = 0; i < n; ++i) sig2(i) = std::pow(samples[static_cast<std::size_t>(i)].p_rel_err, 2);
    sc = fit::fit_model_scatter(residuals, o, w, sig2, {max_iterations, tolerance, who});
  }
  const Vector raw = o.r.cwiseQuotient(w);  // unweighted ln p̂ residuals for the report
  const auto [rms, mx] = relative_errors(n, [&](Eigen::Index i) { return std::expm1(raw(i)); });
  fit_report rep = finish(o, p0, slots, rms, mx);
  rep.rms_residual = std::sqrt(raw.squaredNorm() / static_cast<double>(n));
  rep.weighted = weighted;
  rep.model_scatter = std::sqrt(sc.scatter2);
  rep.chi2_reduced_dem = sc.chi2_reduced;
  return rep;
}

}  // namespace fit_detail

/// Least-squares calibration of the pressure p̂(ν, μ_p, γ̂) on ln p̂, from `start`.
template <int Lazy = 0>
inline fit_report fit_pressure(std::span<const sample> samples, const params& start = {},
                               const pressure_fit_options& opt = {}) {
  using fit_detail::slot;
  std::vector<slot> slots;
  if (opt.prefactors) fit_detail::append(slots, {slot::a_qs, slot::a_int, slot::a_inertial});
  if (opt.exponents) fit_detail::append(slots, {slot::exp_qs, slot::exp_int, slot::exp_inertial});
  fit_detail::add_law(slots, opt.phi_c, samples, slot::phi_c_single, slot::phi_c_0, slot::phi_c_inf, slot::phi_c_ref,
                      "phi_c");
  if (opt.a_qs != friction_law_fit::fixed && opt.a_qs != friction_law_fit::law)
    throw configuration_error("pressure_fit_options::a_qs: must be fixed or law");
  if (opt.a_qs == friction_law_fit::law) {  // a_qs_0 and a_qs_mu_ref; a_qs is then the μ_p → ∞ value
    const double distinct = static_cast<double>(fit_detail::distinct_frictions(samples));
    if (distinct < 3.0) throw domain_error("distinct mu_p in the samples (a_qs law)", distinct, ">= 3");
    fit_detail::append(slots, {slot::a_qs_0, slot::a_qs_ref});
  }
  if (opt.restitution_distance && !opt.restitution)
    throw configuration_error("pressure_fit_options::restitution_distance needs restitution (c scales beta)");
  if (opt.restitution) slots.push_back(slot::restitution_exponent);
  if (opt.restitution_distance) slots.push_back(slot::restitution_distance_exponent);
  if (opt.jamming_slope) slots.push_back(slot::phi_c_restitution_slope);
  fit_detail::require_samples(samples, slots.size(), false);
  rheodem::detail::require_positive("max_iterations", opt.max_iterations);
  if (opt.weighted)
    for (const sample& s : samples) rheodem::detail::require_positive("p_rel_err (weighted fit)", s.p_rel_err);
  params p0 = start;
  if (opt.restitution && p0.restitution_exponent == 0.0) p0.restitution_exponent = 1.0;  // smooth-sphere kinetic theory
  if (opt.phi_c == friction_law_fit::single) p0.phi_c_override = jamming_fraction(samples[0].mu_p, start);
  if (opt.phi_c == friction_law_fit::end_points || opt.phi_c == friction_law_fit::law) p0.phi_c_override = 0.0;
  if (opt.a_qs == friction_law_fit::law && p0.a_qs_mu_ref == 0.0) {
    p0.a_qs_0 = 0.5 * p0.a_qs;
    p0.a_qs_mu_ref = 0.3;
  }
  for (slot s : slots)
    if (fit_detail::is_log(s)) rheodem::detail::require_positive(fit_detail::slot_name(s), fit_detail::field(p0, s));

  const Eigen::Index n = static_cast<Eigen::Index>(samples.size());
  lazy::vecx<Lazy> w = lazy::vecx<Lazy>::Ones(n);  // 1/√(σ_i² + σ_m²) when weighted
  auto residuals = [&](const lazy::vecx<Lazy>& x, lazy::vecx<Lazy>& r, lazy::matx<Lazy>& J) {
    params p = p0;
    fit_detail::set(p, slots, x);
    if (!(p.phi_c_mu_ref > 0.0) || !(p.exp_qs > 0.0) || !(p.exp_int > 0.0) || !(p.exp_inertial > 0.0)) return false;
    if (opt.phi_c == friction_law_fit::single && !(p.phi_c_override > 0.0)) return false;  // else the law would apply
    if (!(p.a_qs_0 >= 0.0)) return false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const sample& s = samples[static_cast<std::size_t>(i)];
      fit_detail::pressure_point q;
      if (!fit_detail::pressure_point_of(s, p, opt.restitution, q)) return false;
      r(i) = std::log(q.model) - std::log(s.p_hat);
      for (std::size_t k = 0; k < slots.size(); ++k) {
        double v = 0;
        switch (slots[k]) {
          case slot::a_qs: v = q.q_over * p.a_qs * (1.0 - q.E); break;
          case slot::a_qs_0: v = q.q_over * q.E; break;
          case slot::a_qs_ref: v = q.q_over * (p.a_qs_0 - p.a_qs) * q.E * (s.mu_p / p.a_qs_mu_ref); break;
          case slot::a_int: v = q.w_int; break;
          case slot::a_inertial: v = q.w_in; break;
          case slot::exp_qs: v = q.d_eqs; break;
          case slot::exp_int: v = q.d_eint; break;
          case slot::exp_inertial: v = q.d_ein; break;
          case slot::phi_c_single: v = q.d_phic; break;
          case slot::phi_c_0: v = q.d_phic * q.d0; break;
          case slot::phi_c_inf: v = q.d_phic * q.dinf; break;
          case slot::phi_c_ref: v = q.d_phic * q.dref; break;
          case slot::restitution_exponent: v = q.w_in * q.dF.beta; break;
          case slot::restitution_distance_exponent: v = q.w_in * q.dF.c; break;
          case slot::phi_c_restitution_slope: v = s.e != 0.0 ? q.d_phic * (s.e - p.e_ref) : 0.0; break;
          default: break;
        }
        J(i, static_cast<Eigen::Index>(k)) = v;
      }
      if (opt.weighted) {
        r(i) *= w(i);
        J.row(i) *= w(i);
      }
    }
    return true;
  };
  const char* who = "chialvo::fit_pressure";
  fit::lm_result o = fit_detail::solve(residuals, fit_detail::get(p0, slots), n, opt.max_iterations, opt.tolerance,
                                       slots, who);
  if (!opt.weighted) {  // the plain fit's report, as before the weighted option existed
    const auto [rms, mx] = fit_detail::relative_errors(n, [&](Eigen::Index i) { return std::expm1(o.r(i)); });
    return fit_detail::finish(o, p0, slots, rms, mx);
  }
  return fit_detail::finish_weighted(residuals, o, w, samples, p0, slots, true, opt.max_iterations, opt.tolerance, who);
}

/// Least-squares calibration of the stress ratio μ(μ_p, I) at the measured I = γ̂/√p̂, from `start`.
template <int Lazy = 0>
inline fit_report fit_friction(std::span<const sample> samples, const params& start = {},
                               const friction_fit_options& opt = {}) {
  using fit_detail::slot;
  std::vector<slot> slots;
  if (opt.dmu_I0) fit_detail::append(slots, {slot::dmu, slot::I0});
  if (opt.exponent) slots.push_back(slot::mu_exponent);
  fit_detail::add_law(slots, opt.mu_c, samples, slot::mu_c_single, slot::mu_c_0, slot::mu_c_inf, slot::mu_c_ref, "mu_c");
  fit_detail::require_samples(samples, slots.size(), true);
  rheodem::detail::require_positive("max_iterations", opt.max_iterations);
  params p0 = start;
  if (opt.mu_c == friction_law_fit::single) p0.mu_c_0 = p0.mu_c_inf = critical_friction(samples[0].mu_p, start);
  for (slot s : slots)
    if (fit_detail::is_log(s)) rheodem::detail::require_positive(fit_detail::slot_name(s), fit_detail::field(p0, s));

  const Eigen::Index n = static_cast<Eigen::Index>(samples.size());
  auto residuals = [&](const lazy::vecx<Lazy>& x, lazy::vecx<Lazy>& r, lazy::matx<Lazy>& J) {
    params p = p0;
    fit_detail::set(p, slots, x);
    if (!(p.mu_exponent > 0.0)) return false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const sample& s = samples[static_cast<std::size_t>(i)];
      const double I = s.gamma_hat / std::sqrt(s.p_hat);
      const double e = std::exp(-s.mu_p / p.mu_c_ref);
      const double q = std::pow(p.I0 / I, p.mu_exponent), g = 1.0 / (1.0 + q);
      r(i) = p.mu_c_inf + (p.mu_c_0 - p.mu_c_inf) * e + p.dmu * g - s.friction;
      for (std::size_t k = 0; k < slots.size(); ++k) {
        double v = 0;
        switch (slots[k]) {
          case slot::mu_c_single: v = 1.0; break;
          case slot::mu_c_0: v = e; break;
          case slot::mu_c_inf: v = 1.0 - e; break;
          case slot::mu_c_ref: v = (p.mu_c_0 - p.mu_c_inf) * e * s.mu_p / p.mu_c_ref; break;  // per ln μ_ref
          case slot::dmu: v = g; break;
          case slot::I0: v = -p.dmu * g * g * p.mu_exponent * q; break;  // per ln I0
          case slot::mu_exponent: v = -p.dmu * g * g * q * std::log(p.I0 / I); break;
          default: break;
        }
        J(i, static_cast<Eigen::Index>(k)) = v;
      }
    }
    return true;
  };
  const auto o = fit_detail::solve(residuals, fit_detail::get(p0, slots), n, opt.max_iterations, opt.tolerance, slots,
                                   "chialvo::fit_friction");
  const auto [rms, mx] = fit_detail::relative_errors(
      n, [&](Eigen::Index i) { return o.r(i) / samples[static_cast<std::size_t>(i)].friction; });
  return fit_detail::finish(o, p0, slots, rms, mx);
}

struct calibration {
  params fitted;  ///< pressure and stress-ratio constants together
  fit_report pressure, friction;
};

/// Both fits; the stress-ratio fit starts from the pressure fit's parameters (they share none).
template <int Lazy = 0>
inline calibration calibrate(std::span<const sample> samples, const params& start = {},
                             const pressure_fit_options& popt = {}, const friction_fit_options& fopt = {}) {
  calibration c;
  c.pressure = fit_pressure(samples, start, popt);
  c.friction = fit_friction(samples, c.pressure.fitted, fopt);
  c.fitted = c.friction.fitted;
  return c;
}

/// What fit_restitution fits, besides every constant of `start` it keeps (calibrated at e_ref).
struct restitution_fit_options {
  bool factor = true;          ///< β (restitution_exponent) and μ_e (restitution_mu_ref) of F(e, μ_p)
  bool jamming_slope = false;  ///< s (phi_c_restitution_slope) of φ_c(μ_p, e) = φ_c(μ_p) + s (e − e_ref)
  bool distance = false;       ///< c (restitution_distance_exponent): β grows as (D/D_0)^c, D = φ_c − ν
  /// Weights 1/(σ_i² + σ_m²) on ln p̂, σ_i the samples' p_rel_err (all > 0), σ_m the model's own
  /// scatter, solved with the fit so that χ²/dof = 1: the DEM's error bars set the relative weights
  /// and, with σ_m, the standard errors. Unweighted: s² = Σr²/(N − m) from the residuals alone.
  bool weighted = false;
  int max_iterations = 200;
  double tolerance = 1e-13;
};

/// Least-squares restitution dependence on ln p̂, every other constant kept at `start`: β and μ_e
/// of the restitution factor and/or the slope s of the e-dependent jamming point. The samples at
/// e ≠ e_ref carry the information: F acts below jamming only, the φ_c shift on both sides. This
/// is the sequential calibration's second step: `start` calibrated at e_ref with F = 1 there,
/// i.e. restitution_friction_shift = 0 (with a shift, fit every constant at once: fit_pressure
/// with pressure_fit_options::restitution).
/// The iteration starts from β = 1 (smooth-sphere kinetic theory, p ∝ 1/(1 − e)), μ_e = 0.3,
/// s = 0 and c = 0 whatever `start` holds for the fitted ones, so that the result depends on the
/// data alone.
template <int Lazy = 0>
inline fit_report fit_restitution(std::span<const sample> samples, const params& start,
                                  const restitution_fit_options& opt) {
  using fit_detail::slot;
  std::vector<slot> slots;
  if (opt.factor) fit_detail::append(slots, {slot::restitution_exponent, slot::restitution_mu_ref});
  if (opt.jamming_slope) slots.push_back(slot::phi_c_restitution_slope);
  if (opt.distance) {
    if (!opt.factor) throw configuration_error("restitution_fit_options::distance needs factor (c scales the factor's beta)");
    slots.push_back(slot::restitution_distance_exponent);
  }
  if (slots.empty()) throw domain_error("fitted parameters", 0.0, ">= 1 (factor and jamming_slope are off)");
  rheodem::detail::require_positive("max_iterations", opt.max_iterations);
  params p0 = start;
  if (opt.factor) p0.restitution_exponent = 1.0, p0.restitution_mu_ref = 0.3;
  if (opt.jamming_slope) p0.phi_c_restitution_slope = 0.0;
  if (opt.distance) p0.restitution_distance_exponent = 0.0;
  // samples at e != e_ref that move a fitted constant (the factor: below jamming)
  std::size_t informative = 0;
  for (const sample& s : samples)
    informative += s.e != 0.0 && s.e != start.e_ref && (opt.jamming_slope || s.nu < sample_jamming_fraction(s, p0));
  if (informative < 3)
    throw domain_error(opt.jamming_slope ? "samples at e != e_ref" : "samples at e != e_ref below jamming",
                       static_cast<double>(informative),
                       opt.jamming_slope ? ">= 3" : ">= 3 (the restitution factor acts on the inertial asymptote only)");
  if (opt.weighted)
    for (const sample& s : samples) rheodem::detail::require_positive("p_rel_err (weighted fit)", s.p_rel_err);
  const Eigen::Index n = static_cast<Eigen::Index>(samples.size()), m = static_cast<Eigen::Index>(slots.size());
  lazy::vecx<Lazy> w = lazy::vecx<Lazy>::Ones(n);  // 1/√(σ_i² + σ_m²) when weighted
  auto residuals = [&](const lazy::vecx<Lazy>& x, lazy::vecx<Lazy>& r, lazy::matx<Lazy>& J) {
    params p = p0;
    fit_detail::set(p, slots, x);
    for (Eigen::Index i = 0; i < n; ++i) {
      const sample& s = samples[static_cast<std::size_t>(i)];
      // the same model and derivatives as fit_pressure's; ln F's only below jamming (F acts on the
      // inertial asymptote), where at e_ref (e = 0) they vanish unless the friction shift is on
      fit_detail::pressure_point q;
      if (!fit_detail::pressure_point_of(s, p, true, q)) return false;
      r(i) = std::log(q.model) - std::log(s.p_hat);
      for (Eigen::Index k = 0; k < m; ++k) {
        double v = 0;
        switch (slots[static_cast<std::size_t>(k)]) {
          case slot::restitution_exponent: v = q.w_in * q.dF.beta; break;
          case slot::restitution_mu_ref: v = q.w_in * q.dF.ln_mu_e; break;
          case slot::restitution_distance_exponent: v = q.w_in * q.dF.c; break;
          case slot::phi_c_restitution_slope: v = s.e != 0.0 ? q.d_phic * (s.e - p.e_ref) : 0.0; break;
          default: break;
        }
        J(i, k) = v;
      }
      r(i) *= w(i);
      J.row(i) *= w(i);
    }
    return true;
  };
  const char* who = "chialvo::fit_restitution";
  fit::lm_result o = fit_detail::solve(residuals, fit_detail::get(p0, slots), n, opt.max_iterations, opt.tolerance,
                                       slots, who);
  return fit_detail::finish_weighted(residuals, o, w, samples, p0, slots, opt.weighted, opt.max_iterations,
                                     opt.tolerance, who);
}

/// β and μ_e of the restitution factor alone, unweighted (restitution_fit_options defaults).
template <int Lazy = 0>
inline fit_report fit_restitution(std::span<const sample> samples, const params& start = {},
                                  int max_iterations = 200, double tolerance = 1e-13) {
  restitution_fit_options opt;
  opt.max_iterations = max_iterations;
  opt.tolerance = tolerance;
  return fit_restitution(samples, start, opt);
}

/// The closure against DEM states: p and τ of `evaluate_kstar` in simple shear at gdot for each
/// state (any type with members nu, mu, kstar, p, tau, e: ν, μ_p, k*, the DEM's pressure and shear
/// stress, restitution), and the rms and largest relative errors model/DEM − 1.
struct model_error_summary {
  double p_rms = 0, p_max = 0, tau_rms = 0, tau_max = 0;
  std::vector<std::pair<double, double>> predicted;  ///< (p, τ) of the model per state
};
template <class States>
model_error_summary model_errors(const States& states, const params& prm, double rho_s, double d, double gdot) {
  model_error_summary e;
  for (const auto& x : states) {
    lazy::type_for<flow_state, States> s;  // lazy instantiation (detail/lazy.hpp)
    s.nu = x.nu;
    s.mu_p = x.mu;
    s.e = x.e;
    s.rho_s = rho_s;
    s.d = d;
    s.grad_u = simple_shear(gdot);
    const auto r = evaluate_kstar(s, x.kstar, prm);
    e.predicted.emplace_back(r.pressure, r.shear_stress);
    const double ep = r.pressure / x.p - 1.0, et = r.shear_stress / x.tau - 1.0;
    e.p_rms += ep * ep;
    e.tau_rms += et * et;
    e.p_max = std::max(e.p_max, std::abs(ep));
    e.tau_max = std::max(e.tau_max, std::abs(et));
  }
  const double n = static_cast<double>(e.predicted.size());
  e.p_rms = std::sqrt(e.p_rms / n);
  e.tau_rms = std::sqrt(e.tau_rms / n);
  return e;
}

}  // namespace rheodem::closure::chialvo
