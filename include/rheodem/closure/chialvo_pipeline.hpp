// rheodem/closure/chialvo_pipeline.hpp — the calibration of the Chialvo, Sun & Sundaresan closure
// from rows of DEM states, as `fit_closures --model chialvo` and `rheodem.chialvo_calibrate` run it:
// the selection of the rows, the start parameters and the friction-law modes each option implies,
// the main calibration (chialvo_fit.hpp: calibrate), and then the restitution terms
// (fit_restitution) or, joint, everything at once. One pipeline, so that the example and the
// Python binding cannot drift apart; they only read their inputs and write their reports.
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <set>
#include <span>
#include <tuple>
#include <vector>

#include "rheodem/closure/chialvo_fit.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::chialvo {

/// A homogeneous-shear DEM state as the pipeline reads it (a row of fit_closures' CSVs): ν, μ_p,
/// k*, the DEM's p and τ in the units of pipeline_options (rho_s, d, gdot), its restitution and the
/// standard error of p (0: unknown).
struct dem_state {
  double nu = 0, mu = 0, kstar = 0, p = 0, tau = 0, e = 0.7, p_err = 0;
};

/// The options of fit_closures --model chialvo (its flags in brackets).
struct pipeline_options {
  double e = 0.7;                                 ///< [--e] the main calibration's rows, and e_ref
  double nu_min = 0.0, nu_max = 1.0;              ///< [--nu-min, --nu-max] rows kept
  std::optional<friction_law_fit> phi_c, mu_c;    ///< [--phi-c, --mu-c]; nullopt: auto (below)
  bool exponents = false, mu_exponent = false;    ///< [--exponents, --mu-exponent]
  friction_law_fit a_qs = friction_law_fit::fixed;  ///< [--a-qs]
  bool restitution = false;                       ///< [--restitution] then β, μ_e at every e
  bool jamming_shift = false;                     ///< [--jamming-shift] then β, μ_e and s, weighted
  bool restitution_distance = false;              ///< [--restitution-distance] with either: c too
  bool joint = false;                             ///< [--joint] instead: every constant at once
  double friction_shift = 1.5, friction_decay = 3.0;  ///< [--restitution-friction-shift, -decay] of joint
  bool have_p_err = false;  ///< the rows carry the DEM's p_err (every file had it): the weights
  double rho_s = 6.0 / std::numbers::pi, d = 1.0, gdot = 1.0;  ///< [--rho-s, --d, --gdot] units of p, τ
  std::optional<params> start;  ///< nullopt: the defaults, prepared as the options need (below)
};

/// auto: as much of a friction law as the distinct friction coefficients determine.
inline friction_law_fit law_or_auto(const std::optional<friction_law_fit>& mode, std::size_t distinct_mu) {
  if (mode) return *mode;
  return distinct_mu >= 3 ? friction_law_fit::law
                          : (distinct_mu == 2 ? friction_law_fit::end_points : friction_law_fit::single);
}

/// The rows a pipeline uses: every one within [nu_min, nu_max], a repeated (ν, μ_p, k*, e) once
/// (all_e), and of those the ones at e = pipeline_options::e (at_e); with the input index of each.
struct pipeline_selection {
  std::vector<dem_state> all_e, at_e;
  std::vector<std::size_t> all_e_rows, at_e_rows;
};

inline pipeline_selection select_states(std::span<const dem_state> rows, const pipeline_options& opt) {
  pipeline_selection s;
  std::set<std::tuple<double, double, double, double>> seen;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const dem_state& x = rows[i];
    if (x.nu < opt.nu_min || x.nu > opt.nu_max) continue;
    if (!seen.insert({x.nu, x.mu, x.kstar, x.e}).second) continue;
    s.all_e.push_back(x);
    s.all_e_rows.push_back(i);
    if (std::abs(x.e - opt.e) > 1e-12) continue;
    s.at_e.push_back(x);
    s.at_e_rows.push_back(i);
  }
  return s;
}

struct pipeline_result {
  std::vector<dem_state> states;  ///< the rows reported: at e (joint: every e)
  std::vector<dem_state> all_e;   ///< every selected row, at any e
  params start;                   ///< the start of the main calibration
  calibration cal;
  std::optional<fit_report> restitution;  ///< restitution or jamming_shift
  bool joint = false;
  const params& fitted() const { return restitution ? restitution->fitted : cal.fitted; }
};

/// The pipeline on rows already selected (select_states): the checks of the option combinations
/// (configuration_error), then the fits. The start, unless given: the defaults without a
/// restitution dependence at e_ref = e (β = 0, s = 0, μ_e = 0, e_eff = e), for the joint fit with
/// β = 1 and the friction shift of e_eff on (F ≠ 1 at e_ref, so nothing is fitted at e_ref alone).
template <int Lazy = 0>
pipeline_result calibrate_selection(const pipeline_selection& sel, const pipeline_options& opt) {
  if (opt.joint && (opt.restitution || opt.jamming_shift || opt.restitution_distance))
    throw configuration_error("pipeline_options::joint fits the restitution terms itself: drop restitution, "
                              "jamming_shift and restitution_distance");
  if (opt.joint && !opt.have_p_err)
    throw configuration_error("pipeline_options::joint needs the DEM's p_err (have_p_err: the weights)");
  if (opt.restitution_distance && !opt.restitution && !opt.jamming_shift)
    throw configuration_error("pipeline_options::restitution_distance needs restitution or jamming_shift");
  rheodem::detail::require_closed("restitution_friction_shift", opt.friction_shift, 0.0, 10.0);
  rheodem::detail::require_closed("restitution_friction_decay", opt.friction_decay, 0.0, 100.0);
  pipeline_result res;
  res.joint = opt.joint;
  res.all_e = sel.all_e;
  res.states = opt.joint ? sel.all_e : sel.at_e;
  std::set<double> mus;  // the frictions of the rows the main fit uses
  for (const dem_state& x : res.states) mus.insert(x.mu);
  pressure_fit_options popt;
  popt.exponents = opt.exponents;
  popt.phi_c = law_or_auto(opt.phi_c, mus.size());
  popt.a_qs = opt.a_qs;
  friction_fit_options fopt;
  fopt.exponent = opt.mu_exponent;
  fopt.mu_c = law_or_auto(opt.mu_c, mus.size());
  res.start = opt.start ? *opt.start : params{};
  if (!opt.start) {
    res.start.restitution_exponent = opt.joint ? 1.0 : 0.0;
    res.start.phi_c_restitution_slope = 0.0;
    res.start.e_ref = opt.e;
    res.start.restitution_friction_shift = opt.joint ? opt.friction_shift : 0.0;
    res.start.restitution_friction_decay = opt.friction_decay;
    res.start.restitution_mu_ref = 0.0;  // no fade unless fit_restitution fits one
  }
  const bool weighted_rest = opt.jamming_shift && opt.have_p_err;
  const auto samples_of = [&](const std::vector<dem_state>& st, bool with_e, bool with_err) {
    std::vector<sample> out;
    out.reserve(st.size());
    for (const dem_state& x : st)
      out.push_back(dem_sample(x.nu, x.mu, x.kstar, x.p, x.tau, opt.rho_s, opt.d, opt.gdot, with_e ? x.e : 0.0,
                               with_err ? x.p_err : 0.0));
    return out;
  };
  if (opt.joint) {
    popt.restitution = popt.restitution_distance = popt.jamming_slope = popt.weighted = true;
    res.cal = calibrate(samples_of(res.all_e, true, true), res.start, popt, fopt);
    return res;
  }
  res.cal = calibrate(samples_of(res.states, false, false), res.start, popt, fopt);
  if (opt.restitution || opt.jamming_shift) {
    restitution_fit_options ropt;
    ropt.jamming_slope = opt.jamming_shift;
    ropt.distance = opt.restitution_distance;
    ropt.weighted = weighted_rest;
    res.restitution = fit_restitution(samples_of(res.all_e, true, weighted_rest), res.cal.fitted, ropt);
  }
  return res;
}

/// select_states, then calibrate_selection.
template <int Lazy = 0>
pipeline_result calibrate_dem(std::span<const dem_state> rows, const pipeline_options& opt) {
  return calibrate_selection(select_states(rows, opt), opt);
}

}  // namespace rheodem::closure::chialvo
