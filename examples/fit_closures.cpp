// fit_closures — fit the closures' coefficients to DEM data (thesis §4.2, Eqs. 4.10–4.11,
// Figs. 4.3–4.5), with the library's closure::fit:
//   * per DEM state: least-squares (α, β) and (α, β, γ) of σ^f = σ0 {α I + β b [+ γ (b·b − ⅓tr(b·b) I)]}
//     from its total and fluidlike stress tensors, with ε̂ (4.11);
//   * over all states: cubic polynomials α(ρ), β(ρ) (the form of 4.14–4.15);
//   * per friction coefficient (and k*): a logistic ρ(ν) = ρ_max / (1 + exp(−(ν − ν_half)/w)).
//
//   * --model chialvo: the Chialvo, Sun & Sundaresan 2012 closure's constants (pressure prefactors,
//     optionally exponents and φ_c(μ_p); μ_c(μ_p), dmu, I0 of the stress ratio), by
//     closure::chialvo::calibrate, with the relative error of p and τ before and after; then
//     optionally its restitution dependence on the rows at every e (closure::chialvo::fit_restitution):
//     --restitution the factor's β, μ_e; --jamming-shift those and the slope of φ_c(μ_p, e),
//     weighted by the DEM's p_err where every file has that column. --joint instead fits every
//     constant at once on the rows at every e (the default calibration, docs/physics.md).
//
//   * --model op-closure: the eight constants of the global order-parameter closure
//     ρ(ν, μ_p, k*, e) (closure/order_parameter_closure.hpp) on the rows at every e, by
//     closure::op_closure::fit, weighted by op_err (and a model scatter) unless --unweighted.
//
//   fit_closures --csv FILE [--json]
//   * --model mu-i: μ_s, μ_2, I0 of μ(I) and φ_c, a of φ(I) = φ_c − a I per particle friction
//     (closure/mu_i_fit.hpp), weighted by the DEM's standard errors, from pressure-controlled shear.
//
//   fit_closures --model mu-i --csv FILE
//   fit_closures --model chialvo --csv FILE[,FILE...] [--e E] [--nu-min V] [--nu-max V]
//                [--phi-c auto|fixed|single|end-points|law] [--mu-c auto|fixed|single|end-points|law]
//                [--a-qs fixed|law]
//                [--exponents] [--mu-exponent] [--restitution] [--jamming-shift] [--restitution-distance]
//                [--joint [--restitution-friction-shift A] [--restitution-friction-decay B]]
//                [--rho-s R] [--d D] [--gdot G]
//   fit_closures --model op-closure --csv FILE[,FILE...] [--unweighted]
// FILE: a CSV with a header holding at least nu, mu, kstar, op and the tensor components
// s_xx s_yy s_zz s_xy s_xz s_yz (total) and sf_xx … sf_yz (fluidlike) — the op_nu.csv of
// scripts/reproduce.py. For chialvo: columns nu, mu, kstar, p, tau (and e, if present, is
// filtered to --e; p_err, if present in every file, weights --jamming-shift); repeated
// (nu, mu, kstar, e) states across files are used once.
// Output: one JSON object.
#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <tuple>
#include <string>
#include <vector>

#include "cli.hpp"
#include "mpi_support.hpp"
#include "rheodem/closure/chialvo_pipeline.hpp"
#include "rheodem/closure/fit.hpp"
#include "rheodem/closure/mu_i_fit.hpp"
#include "rheodem/closure/order_parameter_closure_fit.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/io/csv.hpp"
#include "rheodem/io/json.hpp"

namespace {

using table = rheodem::io::csv_table;
using rheodem::io::read_csv;

const std::vector<double>& column(const table& t, const std::string& name) { return t.column(name); }

Eigen::Matrix3d tensor(const table& t, const std::string& prefix, std::size_t i) {
  const double xx = column(t, prefix + "xx")[i], yy = column(t, prefix + "yy")[i], zz = column(t, prefix + "zz")[i];
  const double xy = column(t, prefix + "xy")[i], xz = column(t, prefix + "xz")[i], yz = column(t, prefix + "yz")[i];
  Eigen::Matrix3d m;
  m << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return m;
}


namespace chialvo = rheodem::closure::chialvo;

/// --phi-c / --mu-c MODE; auto: nullopt (chialvo::law_or_auto decides from the frictions).
std::optional<chialvo::friction_law_fit> law_mode(const std::string& name) {
  if (name == "fixed") return chialvo::friction_law_fit::fixed;
  if (name == "single") return chialvo::friction_law_fit::single;
  if (name == "end-points") return chialvo::friction_law_fit::end_points;
  if (name == "law") return chialvo::friction_law_fit::law;
  return std::nullopt;
}

using chialvo::dem_state;

void write_report(rheodem::io::json_writer& j, const char* key, const chialvo::fit_report& r) {
  j.begin_object(key).value("iterations", r.iterations).value("rms_residual", r.rms_residual);
  j.value("rms_relative_error", r.rms_relative_error).value("max_relative_error", r.max_relative_error);
  if (r.weighted)
    j.value("weighted", true).value("model_scatter", r.model_scatter).value("chi2_reduced_dem", r.chi2_reduced_dem);
  j.begin_array("values");
  for (const auto& v : r.values) j.begin_object().value("name", v.name).value("value", v.value).value("std_error", v.std_error).end_object();
  j.end_array().end_object();
}

void write_errors(rheodem::io::json_writer& j, const char* key, const chialvo::model_error_summary& e) {
  j.begin_object(key).value("p_rms_relative", e.p_rms).value("p_max_relative", e.p_max);
  j.value("tau_rms_relative", e.tau_rms).value("tau_max_relative", e.tau_max).end_object();
}

/// The files of --csv A,B,...: the list split at commas, empty entries skipped.
std::vector<std::string> csv_paths(const rheodem::cli::parser& args) {
  const std::string list = args.get_string("--csv", "");
  std::vector<std::string> out;
  for (std::size_t a = 0; a <= list.size();) {
    const std::size_t b = std::min(list.find(',', a), list.size());
    if (b > a) out.push_back(list.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

/// --model chialvo: the library's pipeline (closure/chialvo_pipeline.hpp) on the rows of every
/// file, then its report.
int run_chialvo(const rheodem::cli::parser& args) {
  chialvo::pipeline_options opt;
  opt.e = args.get_double("--e", 0.7, 0.0, 1.0, true, false);
  opt.nu_min = args.get_double("--nu-min", 0.0, 0.0, 1.0), opt.nu_max = args.get_double("--nu-max", 1.0, 0.0, 1.0);
  opt.rho_s = args.get_double("--rho-s", 6.0 / std::numbers::pi, 0.0, 1e30, true);
  opt.d = args.get_double("--d", 1.0, 0.0, 1e30, true), opt.gdot = args.get_double("--gdot", 1.0, 0.0, 1e30, true);
  const std::vector<std::string> modes = {"auto", "fixed", "single", "end-points", "law"};
  opt.phi_c = law_mode(args.get_string("--phi-c", "auto", modes));
  opt.mu_c = law_mode(args.get_string("--mu-c", "auto", modes));
  // law: a_qs(μ_p), ≥ 3 frictions
  opt.a_qs = args.get_string("--a-qs", "fixed", {"fixed", "law"}) == "law" ? chialvo::friction_law_fit::law
                                                                          : chialvo::friction_law_fit::fixed;
  opt.exponents = args.has("--exponents"), opt.mu_exponent = args.has("--mu-exponent");
  opt.restitution = args.has("--restitution"), opt.jamming_shift = args.has("--jamming-shift");
  opt.restitution_distance = args.has("--restitution-distance"), opt.joint = args.has("--joint");
  opt.friction_shift = args.get_double("--restitution-friction-shift", 1.5, 0.0, 10.0);
  opt.friction_decay = args.get_double("--restitution-friction-decay", 3.0, 0.0, 100.0);
  std::vector<dem_state> rows;
  opt.have_p_err = true;  // every file has p_err: --jamming-shift and --joint are weighted by it
  for (const std::string& path : csv_paths(args)) {
    const table t = read_csv(path);
    const auto &nu = column(t, "nu"), &mu = column(t, "mu"), &ks = column(t, "kstar");
    const auto &p = column(t, "p"), &tau = column(t, "tau");
    const bool has_e = t.has("e"), has_err = t.has("p_err");
    opt.have_p_err = opt.have_p_err && has_err;
    for (std::size_t i = 0; i < nu.size(); ++i)
      rows.push_back({nu[i], mu[i], ks[i], p[i], tau[i], has_e ? t.column("e")[i] : opt.e,
                      has_err ? t.column("p_err")[i] : 0.0});
  }
  const chialvo::pipeline_result res = chialvo::calibrate_dem(rows, opt);
  const std::vector<dem_state>& st = res.states;
  const chialvo::params& fitted = res.fitted();
  const auto e0 = chialvo::model_errors(st, res.start, opt.rho_s, opt.d, opt.gdot);
  const auto e1 = chialvo::model_errors(st, fitted, opt.rho_s, opt.d, opt.gdot);
  const auto &m0 = e0.predicted, &m1 = e1.predicted;
  rheodem::io::json_writer j(std::cout);
  j.begin_object().value("model", "chialvo").value("samples", st.size());
  if (res.joint) j.value("joint", true);
  write_report(j, "pressure_fit", res.cal.pressure);
  write_report(j, "friction_fit", res.cal.friction);
  if (res.restitution) {
    write_report(j, "restitution_fit", *res.restitution);
    j.value("restitution_samples", res.all_e.size());
    write_errors(j, "errors_all_e_without_restitution",
                 chialvo::model_errors(res.all_e, res.cal.fitted, opt.rho_s, opt.d, opt.gdot));
    write_errors(j, "errors_all_e_fitted", chialvo::model_errors(res.all_e, fitted, opt.rho_s, opt.d, opt.gdot));
  }
  const auto& q = fitted;
  j.begin_object("params")
      .value("phi_c_0", q.phi_c_0).value("phi_c_inf", q.phi_c_inf).value("phi_c_mu_ref", q.phi_c_mu_ref)
      .value("phi_c_override", q.phi_c_override).value("a_qs", q.a_qs).value("exp_qs", q.exp_qs)
      .value("a_qs_0", q.a_qs_0).value("a_qs_mu_ref", q.a_qs_mu_ref)
      .value("a_int", q.a_int).value("exp_int", q.exp_int).value("a_inertial", q.a_inertial)
      .value("exp_inertial", q.exp_inertial).value("mu_c_0", q.mu_c_0).value("mu_c_inf", q.mu_c_inf)
      .value("mu_c_ref", q.mu_c_ref).value("dmu", q.dmu).value("I0", q.I0).value("mu_exponent", q.mu_exponent)
      .value("e_ref", q.e_ref).value("restitution_exponent", q.restitution_exponent)
      .value("restitution_mu_ref", q.restitution_mu_ref).value("phi_c_restitution_slope", q.phi_c_restitution_slope)
      .value("restitution_distance_exponent", q.restitution_distance_exponent)
      .value("restitution_distance_ref", q.restitution_distance_ref)
      .value("restitution_friction_shift", q.restitution_friction_shift)
      .value("restitution_friction_decay", q.restitution_friction_decay)
      .end_object();
  write_errors(j, "errors_start", e0);
  write_errors(j, "errors_fitted", e1);
  j.begin_array("states");
  for (std::size_t i = 0; i < st.size(); ++i)
    j.begin_object().value("nu", st[i].nu).value("mu", st[i].mu).value("kstar", st[i].kstar)
        .value("e", st[i].e).value("p", st[i].p).value("tau", st[i].tau).value("p_start", m0[i].first).value("tau_start", m0[i].second)
        .value("p_fitted", m1[i].first).value("tau_fitted", m1[i].second).end_object();
  j.end_array().end_object();
  return 0;
}

/// --model op-closure: the global ρ(ν, μ_p, k*, e) closure's constants from columns nu, mu, kstar,
/// e (0.7 where absent), op, op_err; repeated (nu, mu, kstar, e) states across the files used once.
int run_op_closure(const rheodem::cli::parser& args) {
  namespace oc = rheodem::closure::op_closure;
  std::vector<oc::sample> st;
  std::set<std::tuple<double, double, double, double>> seen;
  for (const std::string& path : csv_paths(args)) {
    const table t = read_csv(path);
    const auto &nu = column(t, "nu"), &mu = column(t, "mu"), &ks = column(t, "kstar"), &op = column(t, "op");
    const bool has_e = t.has("e"), has_err = t.has("op_err");
    for (std::size_t i = 0; i < nu.size(); ++i) {
      const double e = has_e ? t.column("e")[i] : 0.7;
      // frictionless states: no contact sticks, so ρ = 0 there, as the closure's plateau gives
      // exactly (ρ_max(0) = 0); they hold nothing to fit on ln ρ
      if (mu[i] == 0.0) continue;
      if (!seen.insert({nu[i], mu[i], ks[i], e}).second) continue;
      st.push_back({nu[i], mu[i], ks[i], e, op[i], has_err ? t.column("op_err")[i] : 0.0});
    }
  }
  oc::fit_options opt;
  opt.weighted = !args.has("--unweighted");
  const oc::fit_report r = oc::fit(st, oc::params{}, opt);
  rheodem::io::json_writer j(std::cout);
  j.begin_object().value("model", "op-closure").value("samples", st.size());
  j.begin_object("fit").value("iterations", r.iterations).value("weighted", r.weighted);
  if (r.weighted) j.value("model_scatter", r.model_scatter).value("chi2_reduced_dem", r.chi2_reduced_dem);
  j.value("rms_log_residual", r.rms_log_residual).value("rms_relative_error", r.rms_relative_error);
  j.value("median_relative_error", r.median_relative_error).value("max_relative_error", r.max_relative_error);
  j.begin_array("values");
  for (const auto& v : r.values) j.begin_object().value("name", v.name).value("value", v.value).value("std_error", v.std_error).end_object();
  j.end_array().end_object();
  const auto& q = r.fitted;
  j.begin_object("params")
      .value("plateau_mu_ref", q.plateau_mu_ref).value("plateau_friction_exponent", q.plateau_friction_exponent)
      .value("plateau_kstar_exponent", q.plateau_kstar_exponent).value("width", q.width)
      .value("width_kstar_exponent", q.width_kstar_exponent).value("width_restitution", q.width_restitution)
      .value("width_friction_exponent", q.width_friction_exponent).value("rise_exponent", q.rise_exponent)
      .value("kstar_ref", q.kstar_ref).value("e_ref", q.e_ref).value("mu_ref", q.mu_ref).end_object();
  j.begin_array("states");
  for (const auto& s : st)
    j.begin_object().value("nu", s.nu).value("mu", s.mu_p).value("kstar", s.kstar).value("e", s.e).value("op", s.op)
        .value("op_err", s.op_err).value("op_default", oc::order_parameter(s.nu, s.mu_p, s.kstar, s.e))
        .value("op_fitted", oc::order_parameter(s.nu, s.mu_p, s.kstar, s.e, q)).end_object();
  j.end_array().end_object();
  return 0;
}

/// --model mu-i: μ(I) and φ(I) per particle friction, from pressure-controlled shear (columns mu,
/// I, mu_eff, phi and, where present, mu_eff_err and phi_err as weights).
int run_mu_i(const rheodem::cli::parser& args) {
  namespace mi = rheodem::closure::mu_i;
  const table t = read_csv(args.get_string("--csv", ""));
  const auto &mup = column(t, "mu"), &I = column(t, "I"), &mu_eff = column(t, "mu_eff"), &phi = column(t, "phi");
  const bool weighted = t.has("mu_eff_err") && t.has("phi_err");
  std::map<double, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < mup.size(); ++i) groups[mup[i]].push_back(i);
  struct group_fit {
    std::optional<mi::friction_fit> friction;
    std::optional<mi::dilatancy_fit> dilatancy;
    std::string friction_error, dilatancy_error;
  };
  std::map<double, group_fit> fits;
  for (const auto& [m, rows] : groups) {
    std::vector<double> gi, gm, gme, gp, gpe;
    for (std::size_t i : rows) {
      gi.push_back(I[i]), gm.push_back(mu_eff[i]), gp.push_back(phi[i]);
      if (weighted) gme.push_back(t.column("mu_eff_err")[i]), gpe.push_back(t.column("phi_err")[i]);
    }
    group_fit& g = fits[m];
    try {
      g.friction = mi::fit_friction(gi, gm, gme);
    } catch (const rheodem::error& e) {
      g.friction_error = e.what();
    }
    try {
      g.dilatancy = mi::fit_dilatancy(gi, gp, gpe);
    } catch (const rheodem::error& e) {
      g.dilatancy_error = e.what();
    }
  }
  rheodem::io::json_writer j(std::cout);
  j.begin_object().value("model", "mu-i").value("samples", mup.size()).value("weighted", weighted).begin_array("groups");
  for (const auto& [m, g] : fits) {
    j.begin_object().value("mu", m).value("samples", groups[m].size());
    if (const auto& f = g.friction)
      j.value("mu_s", f->mu_s.value).value("mu_s_err", f->mu_s.std_error).value("mu_2", f->mu_2.value)
          .value("mu_2_err", f->mu_2.std_error).value("I0", f->I0.value).value("I0_err", f->I0.std_error)
          .value("chi2_reduced", f->chi2_reduced).value("max_relative_error", f->max_relative_error);
    else
      j.value("error", g.friction_error);
    if (const auto& f = g.dilatancy)
      j.value("phi_c", f->phi_c.value).value("phi_c_err", f->phi_c.std_error).value("dilatancy", f->a.value)
          .value("dilatancy_err", f->a.std_error).value("dilatancy_chi2_reduced", f->chi2_reduced);
    else
      j.value("dilatancy_error", g.dilatancy_error);
    j.end_object();
  }
  j.end_array().begin_array("states");
  for (std::size_t i = 0; i < mup.size(); ++i) {
    const group_fit& g = fits[mup[i]];
    j.begin_object().value("mu", mup[i]).value("I", I[i]).value("mu_eff", mu_eff[i]).value("phi", phi[i]);
    if (g.friction) j.value("mu_eff_fitted", mi::friction(I[i], g.friction->fitted));
    if (g.dilatancy) j.value("phi_fitted", g.dilatancy->phi_c.value - g.dilatancy->a.value * I[i]);
    j.end_object();
  }
  j.end_array().end_object();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (!examples_mpi::run_on_rank_zero_only(argc, argv)) return 0;  // under mpirun: one run, one report
  using namespace rheodem;
  cli::parser args(argc, argv,
                   "usage: fit_closures [--model op|op-closure|chialvo|mu-i] --csv FILE[,FILE...] [--json] [chialvo options]\n"
                   "--model op (default): fits (alpha, beta[, gamma]) per DEM state (Eq. 4.10-4.11), cubic\n"
                   "  alpha(rho), beta(rho), and a logistic OP(nu) per friction coefficient, from op_nu.csv.\n"
                   "--model chialvo: calibrates the Chialvo-Sun-Sundaresan 2012 closure on columns nu, mu, kstar,\n"
                   "  p, tau (homogeneous shear; repeated states across the files are used once). Options:\n"
                   "  --e E              use rows with restitution E where the CSV has an e column (default 0.7)\n"
                   "  --nu-min V, --nu-max V   use rows with V_min <= nu <= V_max (default 0, 1)\n"
                   "  --phi-c MODE       jamming point: auto|fixed|single|end-points|law (default auto: as much\n"
                   "                     of phi_c(mu_p) as the distinct mu_p determine)\n"
                   "  --mu-c MODE        critical stress ratio mu_c(mu_p), same modes (default auto)\n"
                   "  --a-qs MODE        quasi-static prefactor: fixed (one a_qs, default) or law (a_qs(mu_p) =\n"
                   "                     a_qs + (a_qs_0 - a_qs) exp(-mu_p/a_qs_mu_ref); >= 3 distinct mu_p)\n"
                   "  --exponents        fit the three pressure exponents too\n"
                   "  --mu-exponent      fit the exponent of (I0/I) in the stress ratio too\n"
                   "  --restitution      then fit the restitution factor (beta, mu_e) on the rows at every e\n"
                   "  --jamming-shift    then fit beta, mu_e and the slope s of phi_c(mu_p, e) = phi_c(mu_p) + s (e - e_ref)\n"
                   "                     on the rows at every e, weighted by p_err (and a model scatter) where every\n"
                   "                     file has that column\n"
                   "  --restitution-distance   with either: also the exponent c of beta (D/D0)^c, D = phi_c - nu\n"
                   "                     (restitution_distance_exponent; D0 = restitution_distance_ref = 0.15)\n"
                   "  --joint            instead: every constant at once (with beta, c and s) on the rows at every e,\n"
                   "                     weighted by p_err, with the effective restitution e_eff = e - a_f mu_p\n"
                   "                     exp(-b_f mu_p) in the restitution factor (the library's default calibration)\n"
                   "  --restitution-friction-shift A, --restitution-friction-decay B   a_f, b_f of --joint\n"
                   "                     (default 1.5, 3; A = 0: e_eff = e)\n"
                   "  --rho-s R, --d D, --gdot G   units of the CSV (default 6/pi, 1, 1: the shear scene)\n"
                   "--model op-closure: the eight constants of the global order-parameter closure rho(nu, mu_p,\n"
                   "  k*, e) (closure/order_parameter_closure.hpp) on columns nu, mu, kstar, op, op_err [, e] of\n"
                   "  every file (repeated states used once), on ln rho weighted by op_err and a model scatter;\n"
                   "  --unweighted: equal weights.\n"
                   "--model mu-i: mu(I) = mu_s + (mu_2 - mu_s) I/(I0 + I) and phi(I) = phi_c - a I per particle\n"
                   "  friction, weighted by the standard errors, on columns mu, I, mu_eff, phi [, mu_eff_err, phi_err]\n"
                   "  (pressure-controlled homogeneous shear: scripts/reproduce.py mu_i).");
  args.flag("--csv").flag("--model").flag("--e").flag("--nu-min").flag("--nu-max").flag("--phi-c").flag("--mu-c").flag("--a-qs");
  args.flag("--restitution-friction-shift").flag("--restitution-friction-decay").option("--joint");
  args.flag("--rho-s").flag("--d").flag("--gdot").option("--json").option("--exponents").option("--mu-exponent")
      .option("--restitution").option("--jamming-shift").option("--restitution-distance").option("--unweighted");
  args.parse();
  if (!args.has("--csv")) args.fail("--csv FILE is required");
  const std::string model = args.get_string("--model", "op", {"op", "op-closure", "chialvo", "mu-i"});
  try {
    if (model == "chialvo") return run_chialvo(args);
    if (model == "mu-i") return run_mu_i(args);
    if (model == "op-closure") return run_op_closure(args);
    const table t = read_csv(args.get_string("--csv", ""));
    const auto& nu = column(t, "nu");
    const auto& mu = column(t, "mu");
    const auto& ks = column(t, "kstar");
    const auto& op = column(t, "op");
    io::json_writer j(std::cout);
    j.begin_object().begin_array("states");
    std::vector<double> rho_s, alpha_s, beta_s;
    for (std::size_t i = 0; i < nu.size(); ++i) {
      const Eigen::Matrix3d total = tensor(t, "s_", i), fluid = tensor(t, "sf_", i);
      const auto ab = closure::fit::fit_objective(std::span(&total, 1), std::span(&fluid, 1), false);
      const auto abg = closure::fit::fit_objective(std::span(&total, 1), std::span(&fluid, 1), true);
      j.begin_object()
          .value("nu", nu[i]).value("mu", mu[i]).value("kstar", ks[i]).value("op", op[i])
          .value("alpha", ab.alpha).value("beta", ab.beta).value("eps_hat", ab.relative_error)
          .value("alpha3", abg.alpha).value("beta3", abg.beta).value("gamma3", abg.gamma)
          .value("eps_hat3", abg.relative_error)
          .end_object();
      rho_s.push_back(op[i]);
      alpha_s.push_back(ab.alpha);
      beta_s.push_back(ab.beta);
    }
    j.end_array();
    if (rho_s.size() >= 4) {
      const auto pa = closure::fit::fit_polynomial(rho_s, alpha_s, 3), pb = closure::fit::fit_polynomial(rho_s, beta_s, 3);
      j.begin_object("alpha_polynomial");
      j.array("coefficients", {pa.coefficients.data(), pa.coefficients.data() + pa.coefficients.size()});
      j.value("relative_error", pa.relative_error).end_object();
      j.begin_object("beta_polynomial");
      j.array("coefficients", {pb.coefficients.data(), pb.coefficients.data() + pb.coefficients.size()});
      j.value("relative_error", pb.relative_error).end_object();
    }
    // logistic OP(ν) per (μ_p, k*)
    std::map<std::pair<double, double>, std::pair<std::vector<double>, std::vector<double>>> groups;
    for (std::size_t i = 0; i < nu.size(); ++i) {
      groups[{mu[i], ks[i]}].first.push_back(nu[i]);
      groups[{mu[i], ks[i]}].second.push_back(op[i]);
    }
    j.begin_array("op_logistic");
    for (const auto& [key, data] : groups) {
      if (data.first.size() < 3) continue;
      j.begin_object().value("mu", key.first).value("kstar", key.second);
      try {
        const auto lf = closure::fit::fit_op_logistic(data.first, data.second);
        j.value("rho_max", lf.model.rho_max).value("nu_half", lf.model.nu_half).value("width", lf.model.width)
            .value("rms", lf.rms);
      } catch (const rheodem::error& e) {
        j.value("error", e.what());
      }
      j.end_object();
    }
    j.end_array().end_object();
  } catch (const rheodem::error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
