// python/src/fits.cpp — the closure fits of closure/fit.hpp and closure/chialvo_fit.hpp over numpy
// arrays, the functions examples/fit_closures.cpp is made of:
//   rheodem.read_csv(path)                       io::read_csv, the example's reader: dict of 1-D arrays
//   rheodem.fit_stress_coefficients(sigma, sigma_fluid, with_gamma, per_state)   (α, β[, γ]), ε̂
//   rheodem.fit_polynomial(x, y, degree)         coefficients c_0..c_n, relative error
//   rheodem.fit_order_parameter_logistic(nu, rho, guess, max_iterations)
//   rheodem.chialvo_calibrate(nu, mu, kstar, p, tau, e, ...)   ≡ fit_closures --model chialvo
//   rheodem.mu_i_fit(I, mu, phi, mu_err, phi_err)   one group of fit_closures --model mu-i
// Results are dicts with the keys (and, for chialvo_calibrate, the layout) of fit_closures' JSON;
// the whole --model op pipeline is rheodem.fit_closures (python/rheodem/fits.py), built from these.
// chialvo_calibrate makes the library calls of the example's run_chialvo in the same order
// (filter, de-duplicate, dem_sample, calibrate, model errors), so every number is the same double.
// Inputs are checked up front: arrays non-empty, finite, of equal length, else a DomainError that
// names the argument (and the element).
#include <pybind11/stl.h>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "common.hpp"
#include "rheodem/closure/chialvo_pipeline.hpp"
#include "rheodem/closure/fit.hpp"
#include "rheodem/closure/mu_i_fit.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/io/csv.hpp"

namespace rheodem::python {

namespace {

namespace rc = rheodem::closure;
namespace ch = rheodem::closure::chialvo;
using namespace pybind11::literals;
using carray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using column = std::vector<double>;

// ---- input checks ------------------------------------------------------------------------------

/// A DomainError for element i of a 1-D array of n elements (the closures' element suffix).
template <class Check>
void at_element(std::size_t i, std::size_t n, Check&& check) {
  try {
    check();
  } catch (const rheodem::error&) {
    rethrow_at_element(i, {static_cast<py::ssize_t>(n)});
  }
}

/// Any array-like as a float64 array (a ValueError from numpy for what is not numeric).
carray as_array(const py::handle& obj) {
  carray a = carray::ensure(py::module_::import("numpy").attr("asarray")(obj, "dtype"_a = "float64"));
  if (!a) throw py::error_already_set();
  return a;
}

/// One named 1-D input: non-empty, every element finite.
column to_column(const py::handle& obj, const char* name) {
  const carray a = as_array(obj);
  if (a.ndim() != 1) throw py::value_error(std::string(name) + " must be a 1-D array (shape (n,))");
  const auto n = static_cast<std::size_t>(a.shape(0));
  if (n == 0) throw domain_error(std::string("len(") + name + ")", 0.0, ">= 1");
  column v(a.data(), a.data() + n);
  for (std::size_t i = 0; i < n; ++i) at_element(i, n, [&] { rheodem::detail::require_finite(name, v[i]); });
  return v;
}

/// Several named 1-D inputs of one length (the first's): the check every fit makes on its arrays.
template <std::size_t N>
std::array<column, N> to_columns(const std::array<std::pair<py::handle, const char*>, N>& in) {
  std::array<column, N> out;
  for (std::size_t k = 0; k < N; ++k) {
    out[k] = to_column(in[k].first, in[k].second);
    if (out[k].size() != out[0].size())
      throw domain_error(std::string("len(") + in[k].second + ")", static_cast<double>(out[k].size()),
                         "= len(" + std::string(in[0].second) + ") = " + std::to_string(out[0].size()));
  }
  return out;
}

/// A (3, 3) or (n, 3, 3) input as n tensors; `single` is set for a (3, 3) one.
std::vector<Eigen::Matrix3d> to_tensors(const py::handle& obj, const char* name, bool& single) {
  const carray a = as_array(obj);
  single = a.ndim() == 2;
  if ((a.ndim() != 2 && a.ndim() != 3) || a.shape(a.ndim() - 1) != 3 || a.shape(a.ndim() - 2) != 3)
    throw py::value_error(std::string(name) + " must be a 3x3 array or an array of them (shape (n, 3, 3))");
  const auto n = single ? std::size_t{1} : static_cast<std::size_t>(a.shape(0));
  if (n == 0) throw domain_error(std::string("len(") + name + ")", 0.0, ">= 1");
  std::vector<Eigen::Matrix3d> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = a.data() + 9 * i;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out[i](r, c) = p[3 * r + c];
    at_element(i, n, [&] { rc::detail::require_finite(name, out[i]); });
  }
  return out;
}

// ---- results as dicts --------------------------------------------------------------------------

/// The fields of chialvo::params in fit_closures' "params" object (its order).
constexpr std::array<std::pair<const char*, double ch::params::*>, 26> chialvo_fields{{
    {"phi_c_0", &ch::params::phi_c_0}, {"phi_c_inf", &ch::params::phi_c_inf},
    {"phi_c_mu_ref", &ch::params::phi_c_mu_ref}, {"phi_c_override", &ch::params::phi_c_override},
    {"a_qs", &ch::params::a_qs}, {"exp_qs", &ch::params::exp_qs}, {"a_qs_0", &ch::params::a_qs_0},
    {"a_qs_mu_ref", &ch::params::a_qs_mu_ref}, {"a_int", &ch::params::a_int},
    {"exp_int", &ch::params::exp_int}, {"a_inertial", &ch::params::a_inertial},
    {"exp_inertial", &ch::params::exp_inertial}, {"mu_c_0", &ch::params::mu_c_0}, {"mu_c_inf", &ch::params::mu_c_inf},
    {"mu_c_ref", &ch::params::mu_c_ref}, {"dmu", &ch::params::dmu}, {"I0", &ch::params::I0},
    {"mu_exponent", &ch::params::mu_exponent}, {"e_ref", &ch::params::e_ref},
    {"restitution_exponent", &ch::params::restitution_exponent},
    {"restitution_mu_ref", &ch::params::restitution_mu_ref},
    {"phi_c_restitution_slope", &ch::params::phi_c_restitution_slope},
    {"restitution_distance_exponent", &ch::params::restitution_distance_exponent},
    {"restitution_distance_ref", &ch::params::restitution_distance_ref},
    {"restitution_friction_shift", &ch::params::restitution_friction_shift},
    {"restitution_friction_decay", &ch::params::restitution_friction_decay},
}};

py::dict to_dict(const ch::params& p) {
  py::dict d;
  for (const auto& [name, field] : chialvo_fields) d[name] = p.*field;
  return d;
}

py::dict to_dict(const ch::fit_report& r) {
  py::list values;
  for (const auto& v : r.values) values.append(py::dict("name"_a = v.name, "value"_a = v.value, "std_error"_a = v.std_error));
  py::dict d("iterations"_a = r.iterations, "rms_residual"_a = r.rms_residual,
             "rms_relative_error"_a = r.rms_relative_error, "max_relative_error"_a = r.max_relative_error);
  if (r.weighted) {  // the example's order: before values
    d["weighted"] = true;
    d["model_scatter"] = r.model_scatter;
    d["chi2_reduced_dem"] = r.chi2_reduced_dem;
  }
  d["values"] = values;
  return d;
}

// ---- read_csv ----------------------------------------------------------------------------------

/// io::read_csv (fit_closures' reader), columns in header order.
py::dict read_csv(const py::object& path_like) {
  const io::csv_table t = io::read_csv(py::str(py::module_::import("os").attr("fsdecode")(path_like)));
  py::dict d;
  for (std::size_t k = 0; k < t.names.size(); ++k)
    d[py::str(t.names[k])] = py::array_t<double>(static_cast<py::ssize_t>(t.columns[k].size()), t.columns[k].data());
  return d;
}

// ---- fit_stress_coefficients -------------------------------------------------------------------

py::dict stress_coefficients(const py::object& sigma, const py::object& sigma_fluid, bool with_gamma, bool per_state) {
  bool single = false, single_f = false;
  const auto total = to_tensors(sigma, "sigma", single);
  const auto fluid = to_tensors(sigma_fluid, "sigma_fluid", single_f);
  if (total.size() != fluid.size() || single != single_f)
    throw domain_error("len(sigma_fluid)", static_cast<double>(fluid.size()),
                       "= len(sigma) = " + std::to_string(total.size()) + " (the same shape)");
  // the result's keys and, for one fit, its values in that order
  std::vector<const char*> keys = {"alpha", "beta", "eps_hat"};
  if (with_gamma) keys.insert(keys.begin() + 2, "gamma");
  const auto values = [with_gamma](const rc::fit::objective_fit& f) {
    return with_gamma ? std::vector<double>{f.alpha, f.beta, f.gamma, f.relative_error}
                      : std::vector<double>{f.alpha, f.beta, f.relative_error};
  };
  py::dict d;
  if (single || !per_state) {  // one fit over every sample
    const auto v = values(rc::fit::fit_objective(std::span(total), std::span(fluid), with_gamma));
    for (std::size_t k = 0; k < keys.size(); ++k) d[keys[k]] = v[k];
    return d;
  }
  // one fit per sample, as fit_closures does per DEM state
  const std::size_t n = total.size();
  std::vector<py::array_t<double>> out;
  for (std::size_t k = 0; k < keys.size(); ++k) out.emplace_back(static_cast<py::ssize_t>(n));
  for (std::size_t i = 0; i < n; ++i) {
    rc::fit::objective_fit f;
    at_element(i, n, [&] { f = rc::fit::fit_objective(std::span(&total[i], 1), std::span(&fluid[i], 1), with_gamma); });
    const auto v = values(f);
    for (std::size_t k = 0; k < keys.size(); ++k) out[k].mutable_data()[i] = v[k];
  }
  for (std::size_t k = 0; k < keys.size(); ++k) d[keys[k]] = out[k];
  return d;
}

// ---- chialvo_calibrate -------------------------------------------------------------------------

/// --phi-c / --mu-c MODE; auto: nullopt (chialvo::law_or_auto decides from the frictions, as in
/// fit_closures).
std::optional<ch::friction_law_fit> law_mode(const std::string& name, const char* option) {
  if (name == "fixed") return ch::friction_law_fit::fixed;
  if (name == "single") return ch::friction_law_fit::single;
  if (name == "end-points" || name == "end_points") return ch::friction_law_fit::end_points;
  if (name == "law") return ch::friction_law_fit::law;
  if (name != "auto")
    throw py::value_error(std::string(option) + " = '" + name + "': must be one of 'auto', 'fixed', 'single', 'end-points', 'law'");
  return std::nullopt;
}

/// The library's chialvo::model_errors as fit_closures' error object.
py::dict model_errors(const std::vector<ch::dem_state>& st, const ch::params& prm, double rho_s, double d, double gdot,
                      std::vector<std::pair<double, double>>& out) {
  ch::model_error_summary e = ch::model_errors(st, prm, rho_s, d, gdot);
  out = std::move(e.predicted);
  return py::dict("p_rms_relative"_a = e.p_rms, "p_max_relative"_a = e.p_max, "tau_rms_relative"_a = e.tau_rms,
                  "tau_max_relative"_a = e.tau_max);
}

/// fit_closures --model chialvo on numpy columns: the library's pipeline (closure/
/// chialvo_pipeline.hpp), with the flag combinations checked as ValueErrors naming the keywords and
/// every row it uses checked first, so that a bad value is reported with its index.
py::dict chialvo_calibrate(const py::object& nu_, const py::object& mu_, const py::object& kstar_, const py::object& p_,
                           const py::object& tau_, const py::object& e_, double e_filter, double nu_min, double nu_max,
                           const std::string& phi_c, const std::string& mu_c, bool exponents, bool mu_exponent,
                           double rho_s, double d, double gdot, const std::optional<ch::params>& start_,
                           bool restitution, const py::object& p_err_, bool jamming_shift, const std::string& a_qs,
                           bool restitution_distance, bool joint, double friction_shift, double friction_decay) {
  using rheodem::detail::require_closed;
  // the example's flag ranges: --e in (0, 1], --nu-min/--nu-max in [0, 1], --rho-s, --d, --gdot in (0, 1e30]
  rheodem::detail::require_half_open("e_filter", e_filter, 0.0, 1.0);
  require_closed("nu_min", nu_min, 0.0, 1.0);
  require_closed("nu_max", nu_max, 0.0, 1.0);
  rheodem::detail::require_half_open("rho_s", rho_s, 0.0, 1e30);
  rheodem::detail::require_half_open("d", d, 0.0, 1e30);
  rheodem::detail::require_half_open("gdot", gdot, 0.0, 1e30);
  require_closed("restitution_friction_shift", friction_shift, 0.0, 10.0);
  require_closed("restitution_friction_decay", friction_decay, 0.0, 100.0);
  const auto [nu, mu, ks, p, tau] =
      to_columns<5>({{{nu_, "nu"}, {mu_, "mu"}, {kstar_, "kstar"}, {p_, "p"}, {tau_, "tau"}}});
  column e(nu.size(), e_filter);
  if (!e_.is_none()) e = to_columns<2>({{{nu_, "nu"}, {e_, "e"}}})[1];
  // p_err (the example's column, where every file has it) weights jamming_shift and joint
  column p_err(nu.size(), 0.0);
  if (!p_err_.is_none()) p_err = to_columns<2>({{{nu_, "nu"}, {p_err_, "p_err"}}})[1];

  ch::pipeline_options opt;
  opt.e = e_filter, opt.nu_min = nu_min, opt.nu_max = nu_max;
  opt.phi_c = law_mode(phi_c, "phi_c");
  opt.mu_c = law_mode(mu_c, "mu_c");
  if (a_qs != "fixed" && a_qs != "law") throw py::value_error("a_qs = '" + a_qs + "': must be 'fixed' or 'law'");
  opt.a_qs = a_qs == "law" ? ch::friction_law_fit::law : ch::friction_law_fit::fixed;
  opt.exponents = exponents, opt.mu_exponent = mu_exponent;
  opt.restitution = restitution, opt.jamming_shift = jamming_shift, opt.restitution_distance = restitution_distance;
  opt.joint = joint, opt.friction_shift = friction_shift, opt.friction_decay = friction_decay;
  opt.have_p_err = !p_err_.is_none();
  opt.rho_s = rho_s, opt.d = d, opt.gdot = gdot;
  opt.start = start_;
  if (restitution_distance && !restitution && !jamming_shift)
    throw py::value_error("restitution_distance needs restitution or jamming_shift (as --restitution-distance)");
  if (joint && (restitution || jamming_shift || restitution_distance))
    throw py::value_error("joint fits the restitution terms itself: drop restitution, jamming_shift and "
                          "restitution_distance (as --joint)");
  if (joint && !opt.have_p_err) throw py::value_error("joint needs p_err (the weights; as --joint)");

  std::vector<ch::dem_state> rows(nu.size());
  for (std::size_t i = 0; i < nu.size(); ++i) rows[i] = {nu[i], mu[i], ks[i], p[i], tau[i], e[i], p_err[i]};
  const ch::pipeline_selection sel = ch::select_states(rows, opt);
  // each row as the pipeline will make it a sample: the main fit's (at e_filter, or every row
  // joint, with e and p_err), and the restitution fit's (every row, with p_err when weighted)
  const auto check = [&](const std::vector<ch::dem_state>& st, const std::vector<std::size_t>& at, bool with_e,
                         bool with_err) {
    for (std::size_t k = 0; k < st.size(); ++k)
      at_element(at[k], nu.size(), [&] {
        const ch::dem_state& x = st[k];
        (void)ch::dem_sample(x.nu, x.mu, x.kstar, x.p, x.tau, rho_s, d, gdot, with_e ? x.e : 0.0, with_err ? x.p_err : 0.0);
      });
  };
  if (joint) check(sel.all_e, sel.all_e_rows, true, true);
  else check(sel.at_e, sel.at_e_rows, false, false);
  if (!joint && (restitution || jamming_shift)) check(sel.all_e, sel.all_e_rows, true, jamming_shift && opt.have_p_err);
  ch::pipeline_result res;
  {
    py::gil_scoped_release nogil;
    res = ch::calibrate_selection(sel, opt);
  }
  const std::vector<ch::dem_state>& st = res.states;
  const ch::params& fitted = res.fitted();
  std::vector<std::pair<double, double>> m0, m1, mr;
  py::dict r;
  r["model"] = "chialvo";
  r["samples"] = st.size();
  if (joint) r["joint"] = true;
  r["pressure_fit"] = to_dict(res.cal.pressure);
  r["friction_fit"] = to_dict(res.cal.friction);
  if (res.restitution) {
    r["restitution_fit"] = to_dict(*res.restitution);
    r["restitution_samples"] = res.all_e.size();
    r["errors_all_e_without_restitution"] = model_errors(res.all_e, res.cal.fitted, rho_s, d, gdot, mr);
    r["errors_all_e_fitted"] = model_errors(res.all_e, fitted, rho_s, d, gdot, mr);
  }
  r["params"] = to_dict(fitted);
  r["errors_start"] = model_errors(st, res.start, rho_s, d, gdot, m0);
  r["errors_fitted"] = model_errors(st, fitted, rho_s, d, gdot, m1);
  py::list states;
  for (std::size_t i = 0; i < st.size(); ++i)
    states.append(py::dict("nu"_a = st[i].nu, "mu"_a = st[i].mu, "kstar"_a = st[i].kstar, "e"_a = st[i].e, "p"_a = st[i].p,
                           "tau"_a = st[i].tau, "p_start"_a = m0[i].first, "tau_start"_a = m0[i].second,
                           "p_fitted"_a = m1[i].first, "tau_fitted"_a = m1[i].second));
  r["states"] = states;
  return r;
}

}  // namespace

void init_fits(py::module_& m) {
  m.def("read_csv", &read_csv, "path"_a,
        "The CSV of fit_closures (header line, comma-separated numbers): dict column name -> 1-D float64 array, "
        "in header order. Raises FileError for a missing file or a malformed line.");

  m.def("fit_stress_coefficients", &stress_coefficients, "sigma"_a, "sigma_fluid"_a, "with_gamma"_a = false,
        "per_state"_a = true,
        "Least-squares (alpha, beta[, gamma]) of sigma_fluid = sigma0 {alpha I + beta b [+ gamma (b.b - tr(b.b)/3 I)]} "
        "(thesis 4.10; closure::fit::fit_objective), and eps_hat (4.11). sigma, sigma_fluid: (3, 3) or (n, 3, 3). "
        "per_state=True: one fit per state, dict of (n,) arrays alpha, beta[, gamma], eps_hat; per_state=False or a "
        "(3, 3) input: one fit over all samples, dict of floats.");

  m.def("fit_polynomial", [](const py::object& x_, const py::object& y_, int degree) {
    const auto [x, y] = to_columns<2>({{{x_, "x"}, {y_, "y"}}});
    const auto f = rc::fit::fit_polynomial(x, y, degree);
    return py::dict("coefficients"_a = py::array_t<double>(f.coefficients.size(), f.coefficients.data()),
                    "relative_error"_a = f.relative_error);
  }, "x"_a, "y"_a, "degree"_a = 3,
     "Least-squares polynomial sum c_k x^k (closure::fit::fit_polynomial; the cubic alpha(rho), beta(rho) of "
     "fit_closures): dict coefficients (c_0 .. c_degree), relative_error.");

  m.def("fit_order_parameter_logistic", [](const py::object& nu_, const py::object& rho_,
                                           const std::optional<std::tuple<double, double, double>>& guess,
                                           int max_iterations) {
    const auto [nu, rho] = to_columns<2>({{{nu_, "nu"}, {rho_, "rho"}}});
    rc::fit::logistic g{0, 0, 0};
    if (guess) g = {std::get<0>(*guess), std::get<1>(*guess), std::get<2>(*guess)};
    const auto f = rc::fit::fit_op_logistic(nu, rho, g, max_iterations);
    return py::dict("rho_max"_a = f.model.rho_max, "nu_half"_a = f.model.nu_half, "width"_a = f.model.width,
                    "rms"_a = f.rms, "iterations"_a = f.iterations);
  }, "nu"_a, "rho"_a, "guess"_a = py::none(), "max_iterations"_a = 500,
     "Levenberg-Marquardt fit of rho(nu) = rho_max / (1 + exp(-(nu - nu_half)/width)) "
     "(closure::fit::fit_op_logistic): dict rho_max, nu_half, width, rms, iterations. guess: (rho_max, nu_half, "
     "width), default a start from the data.");

  m.def("chialvo_calibrate", &chialvo_calibrate, "nu"_a, "mu"_a, "kstar"_a, "p"_a, "tau"_a, "e"_a = py::none(),
        py::kw_only(), "e_filter"_a = 0.7, "nu_min"_a = 0.0, "nu_max"_a = 1.0, "phi_c"_a = "auto", "mu_c"_a = "auto",
        "exponents"_a = false, "mu_exponent"_a = false, "rho_s"_a = 6.0 / std::numbers::pi, "d"_a = 1.0,
        "gdot"_a = 1.0, "start"_a = py::none(), "restitution"_a = false, "p_err"_a = py::none(),
        "jamming_shift"_a = false, "a_qs"_a = "fixed", "restitution_distance"_a = false, "joint"_a = false,
        "restitution_friction_shift"_a = 1.5, "restitution_friction_decay"_a = 3.0,
        "Calibrate the Chialvo-Sundaresan closure on DEM states (closure::chialvo::calibrate), as fit_closures "
        "--model chialvo: rows with e == e_filter (all rows when e is None) and nu_min <= nu <= nu_max, a repeated "
        "(nu, mu, kstar, e) once. phi_c, mu_c: 'auto' | 'fixed' | 'single' | 'end-points' | 'law'; a_qs: 'fixed' | "
        "'law' (--a-qs: the friction law of the quasi-static prefactor). Returns the "
        "example's JSON as a dict: model, samples, pressure_fit, friction_fit, params, errors_start, "
        "errors_fitted, states; restitution=True (--restitution) then fits the restitution factor on the rows "
        "at every e: restitution_fit, restitution_samples, errors_all_e_without_restitution, errors_all_e_fitted; "
        "jamming_shift=True (--jamming-shift) fits the factor and the slope of phi_c(mu_p, e) there, weighted by "
        "p_err (the DEM's standard errors of p) when given; restitution_distance=True (--restitution-distance) "
        "adds the exponent c of the distance weight (D/D0)^c of beta. joint=True (--joint) instead fits every "
        "constant at once (with beta, c and the slope) on the rows at every e, weighted by p_err (required), with "
        "the effective restitution e_eff = e - a_f mu_p exp(-b_f mu_p) (restitution_friction_shift a_f, "
        "restitution_friction_decay b_f): the library's default calibration.");
  m.def("mu_i_fit", [](const py::object& I_, const py::object& mu_, const py::object& phi_, const py::object& mu_err_,
                       const py::object& phi_err_) {
    const auto [I, mu] = to_columns<2>({{{I_, "I"}, {mu_, "mu"}}});
    column mu_err, phi_err;
    if (!mu_err_.is_none()) mu_err = to_columns<2>({{{I_, "I"}, {mu_err_, "mu_err"}}})[1];
    const auto f = rc::mu_i::fit_friction(I, mu, mu_err);
    py::dict out("mu_s"_a = f.mu_s.value, "mu_s_err"_a = f.mu_s.std_error, "mu_2"_a = f.mu_2.value,
                 "mu_2_err"_a = f.mu_2.std_error, "I0"_a = f.I0.value, "I0_err"_a = f.I0.std_error,
                 "chi2_reduced"_a = f.chi2_reduced, "max_relative_error"_a = f.max_relative_error);
    if (!phi_.is_none()) {
      const column phi = to_columns<2>({{{I_, "I"}, {phi_, "phi"}}})[1];
      if (!phi_err_.is_none()) phi_err = to_columns<2>({{{I_, "I"}, {phi_err_, "phi_err"}}})[1];
      const auto g = rc::mu_i::fit_dilatancy(I, phi, phi_err);
      out["phi_c"] = g.phi_c.value, out["phi_c_err"] = g.phi_c.std_error;
      out["dilatancy"] = g.a.value, out["dilatancy_err"] = g.a.std_error;
      out["dilatancy_chi2_reduced"] = g.chi2_reduced;
    }
    return out;
  }, "I"_a, "mu"_a, "phi"_a = py::none(), "mu_err"_a = py::none(), "phi_err"_a = py::none(),
     "Weighted fit of mu(I) = mu_s + (mu_2 - mu_s) I/(I0 + I) (and, given phi, of phi = phi_c - a I) to one "
     "friction's samples (closure/mu_i_fit.hpp; fit_closures --model mu-i per group): dict mu_s, mu_2, I0 with "
     "_err (linearised, scaled by the reduced chi-square), chi2_reduced, max_relative_error [, phi_c, phi_c_err, "
     "dilatancy, dilatancy_err, dilatancy_chi2_reduced].");
}

}  // namespace rheodem::python
