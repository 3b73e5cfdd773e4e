// Calibration of the Chialvo, Sun & Sundaresan 2012 closure (closure/chialvo_fit.hpp).
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "rheodem/closure/chialvo_fit.hpp"
#include "training_csv.hpp"
#include "rheodem/core/rng.hpp"

namespace {

using namespace rheodem::closure::chialvo;

// A "true" parameter set away from the defaults (the fit starts from the defaults). It keeps the
// defaults' friction law of a_qs (the fits below keep the start's law unless told otherwise) and has
// no e-shift of φ_c (the generators evaluate φ_c(μ_p); restitution_truth() adds one).
params truth() {
  params p;
  p.phi_c_restitution_slope = 0.0;
  p.a_qs = 0.25;
  p.a_int = 0.04;
  p.a_inertial = 0.035;
  p.phi_c_0 = 0.64;
  p.phi_c_inf = 0.58;
  p.phi_c_mu_ref = 0.25;
  p.mu_c_0 = 0.13;
  p.mu_c_inf = 0.36;
  p.mu_c_ref = 0.3;
  p.dmu = 0.45;
  p.I0 = 0.5;
  return p;
}

// States on both sides of φ_c for each friction (φ_c ≈ 0.620, 0.588, 0.581 for μ_p = 0.1, 0.5,
// 1.0 under truth()), over four decades of k*: every parameter is exercised. No state lies within
// 0.007 of φ_c: there ln p̂ has an infinite slope in φ_c (Δφ^{2/3}) and the fit crawls.
// noise_p: σ of ln p̂; noise_mu: σ of μ (additive). μ is evaluated at the measured I = γ̂/√p̂.
std::vector<sample> synthetic(const params& p, double noise_p, double noise_mu, std::uint64_t seed = 7,
                              std::initializer_list<double> frictions = {0.1, 0.5, 1.0}) {
  const rheodem::counter_rng rng(seed);
  std::uint64_t c = 0;
  std::vector<sample> out;
  for (double mu_p : frictions)
    for (double nu : {0.50, 0.55, 0.57, 0.60, 0.63, 0.65})
      for (double ks : {1e4, 1e5, 1e6, 1e7}) {
        sample s;
        s.nu = nu;
        s.mu_p = mu_p;
        s.gamma_hat = 1.0 / std::sqrt(ks);
        // at e_ref (s.e = 0), with the restitution factor the effective restitution gives there
        const double dphi = nu - jamming_fraction(mu_p, p);
        s.p_hat = pressure_hat(dphi, s.gamma_hat, p, sample_restitution_factor(s, p, dphi), quasi_static_factor(mu_p, p)).p_hat *
                  std::exp(noise_p * rng.normal(c++));
        s.friction = stress_ratio(mu_p, s.gamma_hat / std::sqrt(s.p_hat), p) + noise_mu * rng.normal(c++);
        out.push_back(s);
      }
  return out;
}

double truth_value(const params& t, const std::string& name) {
  const std::map<std::string, double> v = {
      {"a_qs", t.a_qs}, {"a_int", t.a_int}, {"a_inertial", t.a_inertial}, {"phi_c_0", t.phi_c_0},
      {"phi_c_inf", t.phi_c_inf}, {"phi_c_mu_ref", t.phi_c_mu_ref}, {"mu_c_0", t.mu_c_0}, {"mu_c_inf", t.mu_c_inf},
      {"mu_c_ref", t.mu_c_ref}, {"dmu", t.dmu}, {"I0", t.I0}, {"a_qs_0", t.a_qs_0}, {"a_qs_mu_ref", t.a_qs_mu_ref},
      {"exp_qs", t.exp_qs}, {"exp_int", t.exp_int}, {"exp_inertial", t.exp_inertial},
      {"restitution_exponent", t.restitution_exponent}, {"restitution_distance_exponent", t.restitution_distance_exponent},
      {"phi_c_restitution_slope", t.phi_c_restitution_slope}};
  return v.at(name);
}

pressure_fit_options law_p() {
  pressure_fit_options o;
  o.phi_c = friction_law_fit::law;
  return o;
}

friction_fit_options law_mu() {
  friction_fit_options o;
  o.mu_c = friction_law_fit::law;
  return o;
}

}  // namespace

TEST_CASE("chialvo fit: exact synthetic data give back the constants (from the default start)") {
  const params t = truth();
  const auto s = synthetic(t, 0.0, 0.0);
  const calibration c = calibrate(s, params{}, law_p(), law_mu());
  REQUIRE(c.pressure.values.size() == 6);
  REQUIRE(c.friction.values.size() == 5);
  // Zero-residual problem: Gauss–Newton converges quadratically, so the constants come back to
  // rounding of ln p̂ amplified by the conditioning of J (≲ 1e3 here); 1e-8 leaves margin.
  for (const auto& v : c.pressure.values) {
    CAPTURE(v.name);
    CHECK(std::abs(v.value / truth_value(t, v.name) - 1.0) < 1e-8);
  }
  for (const auto& v : c.friction.values) {
    CAPTURE(v.name);
    CHECK(std::abs(v.value / truth_value(t, v.name) - 1.0) < 1e-8);
  }
  CHECK(c.pressure.rms_residual < 1e-12);
  CHECK(c.friction.rms_residual < 1e-12);
  CHECK(c.pressure.iterations > 1);
  CHECK(c.pressure.iterations < 100);
  // the fitted parameter set is the model itself: pressure_hat and stress_ratio reproduce the data
  for (const auto& x : s) {
    const double dphi = x.nu - jamming_fraction(x.mu_p, c.fitted);
    const double ph = pressure_hat(dphi, x.gamma_hat, c.fitted, sample_restitution_factor(x, c.fitted, dphi),
                                   quasi_static_factor(x.mu_p, c.fitted)).p_hat;
    CHECK(ph == doctest::Approx(x.p_hat).epsilon(1e-10));
    CHECK(stress_ratio(x.mu_p, x.gamma_hat / std::sqrt(x.p_hat), c.fitted) == doctest::Approx(x.friction).epsilon(1e-10));
  }
}

TEST_CASE("chialvo fit: the friction law of a_qs is recovered from exact synthetic data") {
  // a_qs(μ_p) = a_qs + (a_qs_0 − a_qs) exp(−μ_p/a_qs_mu_ref): rising threefold with friction, as
  // the project's DEM does; five frictions, so the law is over-determined by the quasi-static states.
  // μ_p = 0 is among them: at the start (the defaults, a_qs_0 = 0) its a_qs(μ_p) is 0, where the
  // Jacobian must stay finite.
  params t = truth();
  t.a_qs_0 = 0.08;
  t.a_qs_mu_ref = 0.35;
  const auto s = synthetic(t, 0.0, 0.0, 7, {0.0, 0.1, 0.3, 0.5, 1.0});
  pressure_fit_options o = law_p();
  o.a_qs = friction_law_fit::law;
  const fit_report r = fit_pressure(s, params{}, o);  // from the defaults' law
  REQUIRE(r.values.size() == 8);
  for (const auto& v : r.values) {
    CAPTURE(v.name);
    CHECK(std::abs(v.value / truth_value(t, v.name) - 1.0) < 1e-8);  // zero-residual problem, as above
  }
  CHECK(r.rms_residual < 1e-12);
  CHECK(r.iterations < 100);
  // the law acts in the quasi-static asymptote only, and evaluate() applies it
  CHECK(quasi_static_factor(0.3, t) == doctest::Approx(1.0 + (0.08 / 0.25 - 1.0) * std::exp(-0.3 / 0.35)).epsilon(1e-15));
  params off = truth();
  off.a_qs_mu_ref = 0.0;  // no law: one a_qs
  CHECK(quasi_static_factor(0.3, off) == 1.0);
  const double k_n = 1e5 * (6.0 / std::numbers::pi);  // k* = 1e5 at γ̇ = d = 1, ρ_s = 6/π
  rheodem::closure::flow_state st;
  st.nu = 0.63;
  st.mu_p = 0.3;
  st.grad_u = Eigen::Matrix3d::Zero();
  st.grad_u(0, 1) = 1.0;
  const double phc = jamming_fraction(0.3, t);
  const double expect = pressure_hat(0.63 - phc, 1.0 / std::sqrt(1e5), t, 1.0, quasi_static_factor(0.3, t)).p_hat * k_n;
  CHECK(evaluate(st, k_n, t).pressure == doctest::Approx(expect).epsilon(1e-14));
  CHECK(evaluate(st, k_n, t).pressure < evaluate(st, k_n, off).pressure);  // a_qs(0.3) < a_qs
  // fewer than three frictions cannot determine the law; only fixed and law are modes of a_qs
  CHECK_THROWS_AS(fit_pressure(synthetic(t, 0.0, 0.0, 7, {0.1, 1.0}), params{}, o), rheodem::domain_error);
  for (friction_law_fit m : {friction_law_fit::single, friction_law_fit::end_points}) {
    o.a_qs = m;
    CHECK_THROWS_AS(fit_pressure(s, params{}, o), rheodem::configuration_error);
  }
}

TEST_CASE("chialvo fit: noisy synthetic data are recovered within their standard errors") {
  // 5 % multiplicative noise on p̂ (σ = 0.05 in ln p̂) and σ = 0.01 on μ. The residuals are then
  // exactly the homoscedastic Gaussian errors the least-squares covariance s²(JᵀJ)⁻¹ assumes, so
  // each fitted constant lies within 4 of its reported standard errors of the truth (two-sided
  // 4σ: probability 6e-5 per constant of failing by chance; the seed is fixed).
  const double sp = 0.05, sm = 0.01;
  const params t = truth();
  const auto s = synthetic(t, sp, sm);
  const calibration c = calibrate(s, params{}, law_p(), law_mu());
  for (const auto* rep : {&c.pressure, &c.friction})
    for (const auto& v : rep->values) {
      CAPTURE(v.name);
      CAPTURE(v.value);
      CAPTURE(v.std_error);
      CHECK(v.std_error > 0.0);
      CHECK(std::abs(v.value - truth_value(t, v.name)) < 4.0 * v.std_error);
    }
  // The residual scale estimates the noise: s² (N − m)/σ² ~ χ²(N − m), N − m = 66 or 67, whose
  // relative standard deviation of s is 1/√(2·66) ≈ 0.087; ±0.3 is ≥ 3.4 of those.
  const double n = static_cast<double>(s.size());
  CHECK(c.pressure.rms_residual * std::sqrt(n / (n - 6.0)) / sp == doctest::Approx(1.0).epsilon(0.3));
  CHECK(c.friction.rms_residual * std::sqrt(n / (n - 5.0)) / sm == doctest::Approx(1.0).epsilon(0.3));
  // relative error of p̂ ≈ σ for small σ (expm1 of the log residual)
  CHECK(c.pressure.rms_relative_error == doctest::Approx(c.pressure.rms_residual).epsilon(0.1));
}

TEST_CASE("chialvo fit: single phi_c and mu_c for one friction, and fitted exponents") {
  params t = truth();
  auto all = synthetic(t, 0.0, 0.0);
  std::vector<sample> one;
  for (const auto& x : all)
    if (x.mu_p == 0.5) one.push_back(x);
  pressure_fit_options po;
  po.phi_c = friction_law_fit::single;
  po.exponents = true;
  friction_fit_options fo;
  fo.exponent = true;  // truth has mu_exponent = 1
  params start{};  // from the paper's exponents to truth's (the defaults' fitted ones)
  start.exp_qs = 2.0 / 3.0, start.exp_int = 0.5, start.exp_inertial = 2.0;
  const calibration c = calibrate(one, start, po, fo);
  CHECK(c.fitted.phi_c_override == doctest::Approx(jamming_fraction(0.5, t)).epsilon(1e-9));
  CHECK(c.fitted.exp_qs == doctest::Approx(t.exp_qs).epsilon(1e-8));
  CHECK(c.fitted.exp_int == doctest::Approx(t.exp_int).epsilon(1e-8));
  CHECK(c.fitted.exp_inertial == doctest::Approx(t.exp_inertial).epsilon(1e-8));
  CHECK(c.fitted.mu_exponent == doctest::Approx(1.0).epsilon(1e-8));
  CHECK(c.fitted.mu_c_0 == doctest::Approx(critical_friction(0.5, t)).epsilon(1e-8));
  CHECK(c.fitted.mu_c_inf == c.fitted.mu_c_0);
}

TEST_CASE("chialvo fit: bad input throws domain_error, iteration cap throws convergence_error") {
  const auto s = synthetic(truth(), 0.0, 0.0);
  // fewer samples than fitted parameters (3 prefactors + 3 phi_c constants)
  CHECK_THROWS_AS(fit_pressure(std::span(s).first(5), params{}, law_p()), rheodem::domain_error);
  auto bad = s;
  bad[3].p_hat = 0.0;
  CHECK_THROWS_AS(fit_pressure(bad, params{}, law_p()), rheodem::domain_error);
  bad = s;
  bad[3].p_hat = -1e-3;
  CHECK_THROWS_AS(fit_friction(bad, params{}, law_mu()), rheodem::domain_error);
  bad = s;
  bad[0].gamma_hat = 0.0;
  CHECK_THROWS_AS(fit_pressure(bad), rheodem::domain_error);
  bad = s;
  bad[0].friction = std::nan("");
  CHECK_THROWS_AS(fit_friction(bad, params{}, law_mu()), rheodem::domain_error);
  bad = s;
  bad[0].nu = 1.2;
  CHECK_THROWS_AS(fit_pressure(bad), rheodem::domain_error);
  // one friction coefficient cannot determine a φ_c(μ_p) law (nor μ_c "single" with three)
  std::vector<sample> one;
  for (const auto& x : s)
    if (x.mu_p == 0.1) one.push_back(x);
  CHECK_THROWS_AS(fit_pressure(one, params{}, law_p()), rheodem::domain_error);
  CHECK_THROWS_AS(fit_friction(s), rheodem::domain_error);  // default mu_c = single, 3 frictions
  // no state below jamming: a_inertial is not determined
  std::vector<sample> dense;
  for (const auto& x : s)
    if (x.nu >= 0.63) dense.push_back(x);
  CHECK_THROWS_AS(fit_pressure(dense), rheodem::domain_error);
  // every option off
  pressure_fit_options none;
  none.prefactors = false;
  CHECK_THROWS_AS(fit_pressure(s, params{}, none), rheodem::domain_error);
  // the iteration cap: one iteration cannot reach the minimum from the defaults
  auto capped = law_p();
  capped.max_iterations = 1;
  CHECK_THROWS_AS(fit_pressure(s, params{}, capped), rheodem::convergence_error);
}

TEST_CASE("chialvo fit: dem_sample converts a shear-scene state to the model's variables") {
  // scene units d = 1, ρ_s = 6/π, γ̇ = 1: k_n = k* ρ_s, p̂ = p/k_n, γ̂ = 1/√k*, I = 1/√(p/ρ_s)
  const double rho = 6.0 / std::numbers::pi;
  const sample s = dem_sample(0.62, 0.1, 1e5, 915.0, 263.0, rho, 1.0, 1.0);
  CHECK(s.p_hat == doctest::Approx(915.0 / (1e5 * rho)).epsilon(1e-15));
  CHECK(s.gamma_hat == doctest::Approx(1.0 / std::sqrt(1e5)).epsilon(1e-15));
  CHECK(s.friction == doctest::Approx(263.0 / 915.0).epsilon(1e-15));
  CHECK(s.gamma_hat / std::sqrt(s.p_hat) == doctest::Approx(1.0 / std::sqrt(915.0 / rho)).epsilon(1e-14));
  // the same state in other units (d = 2, ρ_s = 3, γ̇ = 5: p scales as ρ_s d² γ̇²) is the same sample
  const double scale = 3.0 * 4.0 * 25.0 / rho;
  const sample t = dem_sample(0.62, 0.1, 1e5, 915.0 * scale, 263.0 * scale, 3.0, 2.0, 5.0);
  CHECK(t.p_hat == doctest::Approx(s.p_hat).epsilon(1e-14));
  CHECK_THROWS_AS(dem_sample(0.62, 0.1, 0.0, 915.0, 263.0, rho, 1.0, 1.0), rheodem::domain_error);
  CHECK_THROWS_AS(dem_sample(0.62, 0.1, 1e5, 0.0, 263.0, rho, 1.0, 1.0), rheodem::domain_error);
}

namespace {

/// The training states of validation/medium used for the default constants (docs/physics.md):
/// op_nu, op_kstar, models, rop_kt, op_e, op_mu and op_edge in the order of scripts/reproduce.py,
/// each (ν, μ_p, k*, e) once, each sample with its e and the DEM's relative standard error of p
/// (the weights).
std::vector<sample> committed_dem_samples() {
  std::vector<sample> out;
  std::set<std::tuple<double, double, double, double>> seen;
  for (const char* f : {"op_nu.csv", "op_kstar.csv", "models.csv", "rop_kt.csv", "op_e.csv", "op_mu.csv", "op_edge.csv"})
    for (const auto& row : rheodem::testing::training_csv_rows(f)) {
      const double e = row.at("e");
      if (!seen.insert({row.at("nu"), row.at("mu"), row.at("kstar"), e}).second) continue;
      out.push_back(dem_sample(row.at("nu"), row.at("mu"), row.at("kstar"), row.at("p"), row.at("tau"),
                               6.0 / std::numbers::pi, 1.0, 1.0, e, row.at("p_err")));
    }
  return out;
}

/// The default calibration's options (fit_closures --model chialvo --a-qs law --exponents --joint).
pressure_fit_options joint_p() {
  pressure_fit_options o;
  o.phi_c = friction_law_fit::law;
  o.a_qs = friction_law_fit::law;
  o.exponents = true;
  o.restitution = o.restitution_distance = o.jamming_slope = o.weighted = true;
  return o;
}

}  // namespace

TEST_CASE("chialvo fit: the default constants are the joint calibration on the committed training states") {
  // The defaults of chialvo::params were produced by this calibration (fit_closures --model
  // chialvo --a-qs law --exponents --joint on the same files): every constant at once on the 143
  // training states at e = 0.5–0.95, weighted by the DEM's p_err and a model scatter, written with
  // 4 significant digits. The fit does not depend on its start (from the defaults or from the
  // constants before them it stops within 1e-7 of the same point), so the rounding, ≤ 5e-4
  // relative, is what the check allows. A change of the data or of the fit shows up here.
  const auto s = committed_dem_samples();
  CHECK(s.size() == 143);
  const params d{};
  const calibration c = calibrate(s, d, joint_p(), law_mu());
  REQUIRE(c.pressure.values.size() == 14);
  REQUIRE(c.friction.values.size() == 5);
  for (const auto* rep : {&c.pressure, &c.friction})
    for (const auto& v : rep->values) {
      CAPTURE(v.name);
      CAPTURE(v.value);
      CHECK(std::abs(v.value / truth_value(d, v.name) - 1.0) < 5e-4);
    }
  // the fit quality quoted in docs/physics.md (rms relative error of p̂ and of μ; the model scatter)
  CHECK(c.pressure.rms_relative_error == doctest::Approx(0.1105).epsilon(0.01));
  CHECK(c.pressure.model_scatter == doctest::Approx(0.1100).epsilon(0.01));
  CHECK(c.friction.rms_relative_error == doctest::Approx(0.0431).epsilon(0.01));
  // what the two new ingredients buy on the same states (docs/physics.md): without the friction
  // shift of the effective restitution (e_eff = e), and with the paper's exponents kept
  params no_shift = d;
  no_shift.restitution_friction_shift = 0.0;
  const double rms_no_shift = fit_pressure(s, no_shift, joint_p()).rms_relative_error;
  params paper = d;
  paper.exp_qs = 2.0 / 3.0, paper.exp_int = 0.5, paper.exp_inertial = 2.0;
  pressure_fit_options keep = joint_p();
  keep.exponents = false;
  const double rms_paper = fit_pressure(s, paper, keep).rms_relative_error;
  MESSAGE("rms relative error of p: " << c.pressure.rms_relative_error << ", e_eff = e: " << rms_no_shift
                                      << ", the paper's exponents: " << rms_paper);
  CHECK(rms_no_shift == doctest::Approx(0.1218).epsilon(0.01));
  CHECK(rms_paper == doctest::Approx(0.1432).epsilon(0.01));
}

TEST_CASE("chialvo restitution factor: 1 at the calibration's e, the kinetic-theory growth with beta = 1") {
  params p;
  p.restitution_exponent = 1.0;
  p.restitution_mu_ref = 0.3;
  p.restitution_friction_shift = 0.0;  // e_eff = e
  CHECK(restitution_factor(p.e_ref, 0.5, p) == 1.0);  // exactly: every e = e_ref result is unchanged
  CHECK(restitution_factor(0.9, 0.0, p) == doctest::Approx(3.0).epsilon(1e-14));  // (0.1/0.3)^-1
  CHECK(restitution_factor(0.4, 0.0, p) == doctest::Approx(0.5).epsilon(1e-14));  // (0.6/0.3)^-1
  // friction fades it: at mu_p = mu_e the exponent is beta/e
  CHECK(restitution_factor(0.9, 0.3, p) == doctest::Approx(std::pow(1.0 / 3.0, -std::exp(-1.0))).epsilon(1e-14));
  p.restitution_exponent = 0.0;
  CHECK(restitution_factor(0.95, 0.1, p) == 1.0);
  // the inertial asymptote alone is scaled: above jamming nothing changes
  params q;
  q.restitution_exponent = 0.8;
  q.restitution_friction_shift = 0.0;
  const double dense = pressure_hat(0.02, 1e-3, q, restitution_factor(0.9, 0.1, q)).p_hat;
  CHECK(dense == pressure_hat(0.02, 1e-3, q).p_hat);
  CHECK(pressure_hat(-0.1, 1e-3, q, restitution_factor(0.9, 0.1, q)).p_hat > pressure_hat(-0.1, 1e-3, q).p_hat);
  CHECK_THROWS_AS(restitution_factor(1.0, 0.1, q), rheodem::domain_error);
}

TEST_CASE("chialvo effective restitution: friction's extra dissipation, largest at mu_p = 1/b_f") {
  const params p;  // a_f = 3/2, b_f = 3 (Chialvo & Sundaresan 2013)
  CHECK(effective_restitution(0.7, 0.0, p) == 0.7);  // smooth grains: e itself
  CHECK(effective_restitution(0.7, 1.0 / 3.0, p) == doctest::Approx(0.7 - 0.5 * std::exp(-1.0)).epsilon(1e-15));
  for (double mu_p : {0.2, 0.3, 0.37, 0.5, 1.0})  // the shift a_f μ exp(−b_f μ) peaks at μ = 1/b_f
    CHECK(effective_restitution(0.7, mu_p, p) > effective_restitution(0.7, 1.0 / 3.0, p));
  params off = p;
  off.restitution_friction_shift = 0.0;
  CHECK(effective_restitution(0.9, 0.3, off) == 0.9);
  // at e_ref the factor is below 1 for rough grains: ((1 − e_eff)/(1 − e_ref))^(−β), without a
  // distance (NaN: weight 1) and with no fade (μ_e = 0)
  const double shift = 1.5 * 0.5 * std::exp(-1.5);
  CHECK(restitution_factor(0.7, 0.5, p) == doctest::Approx(std::pow((0.3 + shift) / 0.3, -p.restitution_exponent)).epsilon(1e-14));
  CHECK(restitution_factor(0.7, 0.5, p) < 1.0);
  CHECK(restitution_factor(0.7, 0.0, p) == 1.0);
  CHECK(restitution_factor(0.7, 0.5, off) == 1.0);
  // frictional grains dissipate even at e → 1: the factor stays finite
  CHECK(std::isfinite(restitution_factor(1.0 - 1e-12, 0.5, p)));
  // evaluate applies it at e_ref too: a dilute rough state has a lower pressure than with e_eff = e
  rheodem::closure::flow_state st;
  st.nu = 0.50, st.mu_p = 0.3, st.e = 0.7;
  st.grad_u = rheodem::closure::simple_shear(1.0);
  const double k_n = 1e5 * (6.0 / std::numbers::pi);
  CHECK(evaluate(st, k_n, p).pressure < evaluate(st, k_n, off).pressure);
  params bad = p;
  bad.restitution_friction_shift = -1.0;
  CHECK_THROWS_AS(effective_restitution(0.7, 0.3, bad), rheodem::domain_error);
  bad = p;
  bad.restitution_mu_ref = -0.1;
  CHECK_THROWS_AS(restitution_factor(0.9, 0.3, bad), rheodem::domain_error);
}

TEST_CASE("chialvo joint calibration: exact synthetic data at every e give every constant back, friction shift on") {
  // The model itself at e = 0.5, 0.7, 0.9 (each sample with its e; the factor is not 1 at e_ref),
  // with known restitution constants off the defaults; the fit starts from the defaults (β from 1).
  params t = truth();
  t.restitution_exponent = 0.9;
  t.restitution_distance_exponent = 0.8;
  t.phi_c_restitution_slope = 0.004;
  std::vector<sample> s;
  for (double e : {0.5, 0.7, 0.9})
    for (sample x : synthetic(t, 0.0, 0.0)) {
      x.e = e;
      x.p_rel_err = 0.02;
      const double dphi = x.nu - sample_jamming_fraction(x, t);
      x.p_hat = pressure_hat(dphi, x.gamma_hat, t, sample_restitution_factor(x, t, dphi), quasi_static_factor(x.mu_p, t)).p_hat;
      x.friction = stress_ratio(x.mu_p, x.gamma_hat / std::sqrt(x.p_hat), t);
      s.push_back(x);
    }
  pressure_fit_options o = law_p();
  o.restitution = o.restitution_distance = o.jamming_slope = true;
  params start{};
  start.restitution_exponent = 0.0;  // from β = 1
  for (bool weighted : {false, true}) {
    CAPTURE(weighted);
    o.weighted = weighted;
    const calibration c = calibrate(s, start, o, law_mu());
    REQUIRE(c.pressure.values.size() == 9);
    for (const auto* rep : {&c.pressure, &c.friction})
      for (const auto& v : rep->values) {
        CAPTURE(v.name);
        CHECK(std::abs(v.value / truth_value(t, v.name) - 1.0) < 1e-8);  // zero-residual problem
      }
    CHECK(c.pressure.rms_residual < 1e-12);
    CHECK(c.pressure.model_scatter == 0.0);  // the data need no scatter on top of their errors
  }
  // c scales β: it cannot be fitted alone
  pressure_fit_options lone = law_p();
  lone.restitution_distance = true;
  CHECK_THROWS_AS(fit_pressure(s, start, lone), rheodem::configuration_error);
  // the weights must be given
  auto unweighted = s;
  unweighted[0].p_rel_err = 0.0;
  o.weighted = true;
  CHECK_THROWS_AS(fit_pressure(unweighted, start, o), rheodem::domain_error);
}

TEST_CASE("chialvo fit_restitution: exact synthetic data give beta and mu_e back") {
  params t = truth();
  t.restitution_exponent = 0.8;
  t.restitution_mu_ref = 0.45;
  std::vector<sample> s;
  for (double e : {0.5, 0.6, 0.7, 0.8, 0.9})
    for (double mu_p : {0.1, 0.5, 1.0})
      for (double nu : {0.45, 0.50, 0.55})
        for (double ks : {1e4, 1e5, 1e6}) {
          sample x;
          x.nu = nu, x.mu_p = mu_p, x.e = e, x.gamma_hat = 1.0 / std::sqrt(ks);
          const double dphi = nu - jamming_fraction(mu_p, t);
          x.p_hat = pressure_hat(dphi, x.gamma_hat, t, restitution_factor(e, mu_p, t, dphi), quasi_static_factor(mu_p, t)).p_hat;
          x.friction = stress_ratio(mu_p, x.gamma_hat / std::sqrt(x.p_hat), t);
          s.push_back(x);
        }
  params start = t;
  start.restitution_exponent = 0.0;  // the fit starts from beta = 1, mu_e = 0.3 whatever is given
  const fit_report r = fit_restitution(s, start);
  REQUIRE(r.values.size() == 2);
  CHECK(r.values[0].value == doctest::Approx(0.8).epsilon(1e-8));
  CHECK(r.values[1].value == doctest::Approx(0.45).epsilon(1e-8));
  CHECK(r.max_relative_error < 1e-10);
  // states at e_ref or above jamming only: nothing to fit on
  std::vector<sample> none;
  for (const sample& x : s)
    if (x.e == 0.7) none.push_back(x);
  CHECK_THROWS_AS(fit_restitution(none, start), rheodem::domain_error);
}

namespace {

// The domain_error of f names `parameter` (and its message says so).
template <class F>
void check_names(F&& f, const std::string& parameter) {
  try {
    f();
    FAIL("no exception for " << parameter);
  } catch (const rheodem::domain_error& e) {
    CHECK(e.parameter() == parameter);
    CHECK(std::string(e.what()).find(parameter) != std::string::npos);
  }
}

rheodem::closure::flow_state shear_state(double nu, double mu_p, double e) {
  rheodem::closure::flow_state s;
  s.nu = nu, s.mu_p = mu_p, s.e = e;
  s.grad_u = rheodem::closure::simple_shear(1.0);
  return s;
}

// States at e = 0.5 … 0.9 on both sides of jamming and over three decades of k*, with the model's
// p̂ of `t` times exp(σ_tot N(0,1)); p_rel_err = σ_dem (1 + i mod 3)/2 varies by state, σ_tot² =
// p_rel_err² + σ_model². None within 0.007 of φ_c(μ_p, e) (the kink of Δφ^{2/3}).
std::vector<sample> restitution_samples(const params& t, double sigma_dem, double sigma_model, std::uint64_t seed) {
  const rheodem::counter_rng rng(seed);
  std::uint64_t c = 0;
  std::vector<sample> out;
  for (double e : {0.5, 0.6, 0.7, 0.8, 0.9})
    for (double mu_p : {0.1, 0.5, 1.0})
      for (double nu : {0.45, 0.52, 0.56, 0.64})
        for (double ks : {1e4, 1e5, 1e6}) {
          sample x;
          x.nu = nu, x.mu_p = mu_p, x.e = e, x.gamma_hat = 1.0 / std::sqrt(ks);
          x.p_rel_err = sigma_dem * (1.0 + static_cast<double>(out.size() % 3)) / 2.0;
          const double sd = std::sqrt(x.p_rel_err * x.p_rel_err + sigma_model * sigma_model);
          const double dphi = nu - jamming_fraction(mu_p, e, t);
          x.p_hat = pressure_hat(dphi, x.gamma_hat, t, restitution_factor(e, mu_p, t, dphi), quasi_static_factor(mu_p, t)).p_hat *
                    std::exp(sd * rng.normal(c++));
          x.friction = stress_ratio(mu_p, x.gamma_hat / std::sqrt(x.p_hat), t);
          out.push_back(x);
        }
  return out;
}

params restitution_truth() {
  params t = truth();
  t.restitution_exponent = 0.6;
  t.restitution_mu_ref = 0.8;
  t.phi_c_restitution_slope = 0.02;
  return t;
}

restitution_fit_options joint(bool weighted) {
  restitution_fit_options o;
  o.jamming_slope = true;
  o.weighted = weighted;
  return o;
}

}  // namespace

TEST_CASE("chialvo e-dependent jamming point: the old model where the shift vanishes") {
  params p;  // the defaults without their shift
  p.phi_c_restitution_slope = 0.0;
  for (double e : {0.3, 0.7, 0.95}) CHECK(jamming_fraction(0.4, e, p) == jamming_fraction(0.4, p));
  params q = p;
  q.phi_c_restitution_slope = 0.02;
  // at e = e_ref the shift is 0 · s: every e = 0.7 result is the old one to the bit
  CHECK(jamming_fraction(0.4, q.e_ref, q) == jamming_fraction(0.4, p));
  CHECK(jamming_fraction(0.4, 0.9, q) == doctest::Approx(jamming_fraction(0.4, p) + 0.004).epsilon(1e-14));
  q.phi_c_override = 0.6;  // the shift applies on the override too
  CHECK(jamming_fraction(0.4, 0.5, q) == doctest::Approx(0.596).epsilon(1e-14));
  q.phi_c_override = 0.0;
  for (double nu : {0.5, 0.58, 0.62})
    for (double ks : {1e4, 1e6}) {
      const auto a = evaluate_kstar(shear_state(nu, 0.4, 0.7), ks, p), b = evaluate_kstar(shear_state(nu, 0.4, 0.7), ks, q);
      CHECK(a.stress == b.stress);
      CHECK(a.phi_c == b.phi_c);
      // off e_ref the model is the old one at the shifted φ_c
      const auto c = evaluate_kstar(shear_state(nu, 0.4, 0.9), ks, q);
      params r = p;
      r.phi_c_override = jamming_fraction(0.4, 0.9, q);
      const auto d = evaluate_kstar(shear_state(nu, 0.4, 0.9), ks, r);
      CHECK(c.pressure == doctest::Approx(d.pressure).epsilon(1e-12));
      CHECK(c.phi_c == doctest::Approx(d.phi_c).epsilon(1e-15));
    }
  // bad input names the parameter
  check_names([&] { return jamming_fraction(0.4, 0.0, q); }, "e (with an e-dependent phi_c)");
  check_names([&] { return jamming_fraction(0.4, 1.2, q); }, "e (with an e-dependent phi_c)");
  params bad = q;
  bad.phi_c_restitution_slope = std::nan("");
  check_names([&] { return jamming_fraction(0.4, 0.9, bad); }, "phi_c_restitution_slope");
  bad.phi_c_restitution_slope = 5.0;
  check_names([&] { return jamming_fraction(0.4, 0.9, bad); }, "phi_c(mu_p, e)");
  bad = q;
  bad.e_ref = 1.0;
  check_names([&] { return jamming_fraction(0.4, 0.9, bad); }, "e_ref");
}

TEST_CASE("chialvo fit_restitution with the distance weight: exact synthetic data give beta, mu_e, s and c back") {
  // β (D/D_0)^c, D = φ_c − ν: the truth has c = 0.9 (the fit starts from c = 0, β = 1, μ_e = 0.3, s = 0)
  params t = restitution_truth();
  t.restitution_distance_exponent = 0.9;
  const auto s = restitution_samples(t, 0.0, 0.0, 3);
  restitution_fit_options o = joint(false);
  o.distance = true;
  const fit_report r = fit_restitution(s, t, o);
  REQUIRE(r.values.size() == 4);
  CHECK(r.values[3].name == "restitution_distance_exponent");
  CHECK(r.values[0].value == doctest::Approx(0.6).epsilon(1e-8));
  CHECK(r.values[1].value == doctest::Approx(0.8).epsilon(1e-8));
  CHECK(r.values[2].value == doctest::Approx(0.02).epsilon(1e-8));
  CHECK(r.values[3].value == doctest::Approx(0.9).epsilon(1e-8));
  CHECK(r.max_relative_error < 1e-10);
  // the weight itself: 1 at D_0 and without Δφ, (D/D_0)^c below jamming, 0 at and above it (c > 0)
  CHECK(restitution_distance_weight(-t.restitution_distance_ref, t) == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(restitution_distance_weight(std::nan(""), t) == 1.0);
  CHECK(restitution_distance_weight(-0.03, t) == doctest::Approx(std::pow(0.2, 0.9)).epsilon(1e-14));
  CHECK(restitution_distance_weight(0.01, t) == 0.0);
  CHECK(restitution_factor(0.9, 0.3, t, 0.01) == 1.0);  // no restitution effect at jamming
  params off = t;
  off.restitution_distance_exponent = 0.0;
  CHECK(restitution_factor(0.9, 0.3, off, -0.03) == restitution_factor(0.9, 0.3, off));
  // evaluate() applies the weight at the state's own distance to jamming
  for (double nu : {0.45, 0.58}) {
    rheodem::closure::flow_state st;
    st.nu = nu, st.mu_p = 0.3, st.e = 0.9;
    st.grad_u = rheodem::closure::simple_shear(1.0);
    const double k_n = 1e5 * st.rho_s, dphi = nu - jamming_fraction(0.3, 0.9, t);
    const double want = pressure_hat(dphi, 1.0 / std::sqrt(1e5), t, restitution_factor(0.9, 0.3, t, dphi),
                                     quasi_static_factor(0.3, t)).p_hat * k_n;
    CHECK(evaluate(st, k_n, t).pressure == doctest::Approx(want).epsilon(1e-13));
    CHECK(evaluate(st, k_n, t).pressure != doctest::Approx(evaluate(st, k_n, off).pressure).epsilon(1e-6));
  }
  // the factor without its exponent cannot take c
  restitution_fit_options bad = o;
  bad.factor = false;
  CHECK_THROWS_AS(fit_restitution(s, t, bad), rheodem::configuration_error);
}

TEST_CASE("chialvo fit_restitution with the jamming slope: exact synthetic data give beta, mu_e and s back") {
  const params t = restitution_truth();
  const auto s = restitution_samples(t, 0.0, 0.0, 3);
  params start = t;
  start.restitution_exponent = 0.0;
  start.phi_c_restitution_slope = 0.0;
  const fit_report r = fit_restitution(s, start, joint(false));
  REQUIRE(r.values.size() == 3);
  CHECK(r.values[0].name == "restitution_exponent");
  CHECK(r.values[2].name == "phi_c_restitution_slope");
  // zero-residual problem: Gauss–Newton to rounding, as for the main calibration
  CHECK(r.values[0].value == doctest::Approx(0.6).epsilon(1e-8));
  CHECK(r.values[1].value == doctest::Approx(0.8).epsilon(1e-8));
  CHECK(r.values[2].value == doctest::Approx(0.02).epsilon(1e-8));
  CHECK(r.fitted.phi_c_restitution_slope == r.values[2].value);
  CHECK(r.max_relative_error < 1e-10);
  CHECK_FALSE(r.weighted);
  // the slope alone, the factor kept at the truth
  restitution_fit_options only;
  only.factor = false;
  only.jamming_slope = true;
  params st = t;
  st.phi_c_restitution_slope = -0.01;
  const fit_report o = fit_restitution(s, st, only);
  REQUIRE(o.values.size() == 1);
  CHECK(o.values[0].value == doctest::Approx(0.02).epsilon(1e-8));
}

TEST_CASE("chialvo fit_restitution weighted by the DEM errors: constants within their standard errors") {
  // ln p̂ noise of σ_i (the stated DEM errors, 1–3 %) plus a model scatter of 5 % that the stated
  // errors do not contain, as in the DEM data. The weighted fit must find that scatter (σ_m) and
  // give standard errors that cover the truth: each constant within 4 of them (two-sided 4σ,
  // probability 6e-5 per constant by chance; fixed seeds).
  const params t = restitution_truth();
  params start = t;
  start.restitution_exponent = 0.0;
  start.phi_c_restitution_slope = 0.0;
  const double truth_v[] = {0.6, 0.8, 0.02};
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    CAPTURE(seed);
    const auto s = restitution_samples(t, 0.02, 0.05, seed);
    const fit_report r = fit_restitution(s, start, joint(true));
    CHECK(r.weighted);
    for (std::size_t k = 0; k < 3; ++k) {
      CAPTURE(r.values[k].name);
      CHECK(r.values[k].std_error > 0.0);
      CHECK(std::abs(r.values[k].value - truth_v[k]) < 4.0 * r.values[k].std_error);
    }
    // σ_m estimates the added 5 %: over 300 seeds its relative spread is 0.06 (and the standard
    // errors' z-scores have rms 0.98–1.03), so ±0.3 leaves 5 of those
    CHECK(r.model_scatter == doctest::Approx(0.05).epsilon(0.3));
    CHECK(r.chi2_reduced_dem > 2.0);  // the DEM errors alone do not explain the scatter
  }
  // noise of the stated errors only: σ_m ≈ 0 and χ²/dof ≈ 1 with them (±0.35: 3.3 σ of χ²/177)
  const auto s = restitution_samples(t, 0.02, 0.0, 21);
  const fit_report r = fit_restitution(s, start, joint(true));
  CHECK(r.chi2_reduced_dem == doctest::Approx(1.0).epsilon(0.35));
  CHECK(r.model_scatter < 0.01);
  for (std::size_t k = 0; k < 3; ++k) CHECK(std::abs(r.values[k].value - truth_v[k]) < 4.0 * r.values[k].std_error);
}

TEST_CASE("chialvo fit_restitution: bad input throws domain_error naming the parameter") {
  const params t = restitution_truth();
  auto s = restitution_samples(t, 0.0, 0.0, 3);
  check_names([&] { return fit_restitution(s, t, joint(true)); }, "p_rel_err (weighted fit)");  // no errors given
  restitution_fit_options none;
  none.factor = false;
  check_names([&] { return fit_restitution(s, t, none); }, "fitted parameters");
  std::vector<sample> at_ref;
  for (const sample& x : s)
    if (x.e == 0.7) at_ref.push_back(x);
  check_names([&] { return fit_restitution(at_ref, t, joint(false)); }, "samples at e != e_ref");
  check_names([&] { return dem_sample(0.5, 0.1, 1e5, 10.0, 3.0, 1.9, 1.0, 1.0, 0.7, -0.1); }, "pressure_err");
  auto capped = joint(false);
  capped.max_iterations = 0;
  check_names([&] { return fit_restitution(s, t, capped); }, "max_iterations");
}
