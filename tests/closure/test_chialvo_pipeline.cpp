// The calibration pipeline of fit_closures --model chialvo (closure/chialvo_pipeline.hpp): which
// rows it uses, the start and modes each option implies, and that it is the library's fits and
// nothing else (the same bits as calling them directly).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "rheodem/closure/chialvo_pipeline.hpp"

using namespace rheodem::closure::chialvo;

namespace {

/// Rows of the closure itself (d = 1, ρ_s = 6/π, γ̇ = 1; the defaults unless given) at e = 0.5,
/// 0.7, 0.9 over both sides of φ_c, with p_err = 2 % of p.
std::vector<dem_state> model_rows(const params& p = {}) {
  std::vector<dem_state> rows;
  for (double e : {0.5, 0.7, 0.9})
    for (double mu : {0.1, 0.5, 1.0})
      for (double nu : {0.50, 0.55, 0.60, 0.64})
        for (double ks : {1e4, 1e6}) {
          rheodem::closure::flow_state s;
          s.nu = nu, s.mu_p = mu, s.e = e;
          s.grad_u = rheodem::closure::simple_shear(1.0);
          const auto r = evaluate_kstar(s, ks, p);
          rows.push_back({nu, mu, ks, r.pressure, r.shear_stress, e, 0.02 * r.pressure});
        }
  return rows;
}

}  // namespace

TEST_CASE("chialvo pipeline: the rows it selects") {
  std::vector<dem_state> rows = model_rows();
  rows.push_back(rows[3]);  // a repeat: used once
  pipeline_options o;
  o.nu_min = 0.52;
  const pipeline_selection s = select_states(rows, o);
  CHECK(s.all_e.size() == 3 * 3 * 3 * 2);  // ν = 0.50 left out, the repeat once
  CHECK(s.at_e.size() == 3 * 3 * 2);       // e = 0.7 only
  for (std::size_t k = 0; k < s.at_e.size(); ++k) {
    CHECK(s.at_e[k].e == 0.7);
    CHECK(rows[s.at_e_rows[k]].nu == s.at_e[k].nu);  // the input index of each
  }
  CHECK(law_or_auto(std::nullopt, 3) == friction_law_fit::law);
  CHECK(law_or_auto(std::nullopt, 2) == friction_law_fit::end_points);
  CHECK(law_or_auto(std::nullopt, 1) == friction_law_fit::single);
  CHECK(law_or_auto(friction_law_fit::fixed, 3) == friction_law_fit::fixed);
}

TEST_CASE("chialvo pipeline: joint is calibrate on every row with the joint options, to the bit") {
  const std::vector<dem_state> rows = model_rows();
  pipeline_options o;
  o.joint = true;
  o.have_p_err = true;
  o.a_qs = friction_law_fit::law;
  const pipeline_result r = calibrate_dem(rows, o);
  CHECK(r.joint);
  CHECK(r.states.size() == rows.size());
  CHECK(r.start.restitution_exponent == 1.0);         // from β = 1
  CHECK(r.start.restitution_friction_shift == 1.5);   // e_eff on
  CHECK(r.start.phi_c_restitution_slope == 0.0);
  // the same by hand
  std::vector<sample> s;
  for (const dem_state& x : rows)
    s.push_back(dem_sample(x.nu, x.mu, x.kstar, x.p, x.tau, 6.0 / std::numbers::pi, 1.0, 1.0, x.e, x.p_err));
  pressure_fit_options po;
  po.phi_c = friction_law_fit::law, po.a_qs = friction_law_fit::law;
  po.restitution = po.restitution_distance = po.jamming_slope = po.weighted = true;
  friction_fit_options fo;
  fo.mu_c = friction_law_fit::law;
  const calibration c = calibrate(s, r.start, po, fo);
  REQUIRE(c.pressure.values.size() == r.cal.pressure.values.size());
  for (std::size_t k = 0; k < c.pressure.values.size(); ++k) CHECK(c.pressure.values[k].value == r.cal.pressure.values[k].value);
  CHECK(r.fitted().a_inertial == c.fitted.a_inertial);
  // exact data of the defaults: the defaults come back
  const params d{};
  CHECK(r.fitted().restitution_exponent == doctest::Approx(d.restitution_exponent).epsilon(1e-7));
  CHECK(r.fitted().a_qs_mu_ref == doctest::Approx(d.a_qs_mu_ref).epsilon(1e-7));
}

TEST_CASE("chialvo pipeline: sequential fits at e_ref with e_eff = e, and the option checks") {
  params seq;  // the sequential fits' model: e_eff = e (F = 1 at e_ref), with a friction fade
  seq.restitution_friction_shift = 0.0;
  seq.restitution_mu_ref = 0.5;
  const std::vector<dem_state> rows = model_rows(seq);
  pipeline_options o;
  o.jamming_shift = true;
  o.restitution_distance = true;
  o.have_p_err = true;
  const pipeline_result r = calibrate_dem(rows, o);
  CHECK_FALSE(r.joint);
  CHECK(r.states.size() == rows.size() / 3);  // the main fit: e = 0.7 only
  CHECK(r.start.restitution_exponent == 0.0);
  CHECK(r.start.restitution_friction_shift == 0.0);  // the sequential fits assume F = 1 at e_ref
  REQUIRE(r.restitution);
  CHECK(r.restitution->weighted);
  CHECK(&r.fitted() == &r.restitution->fitted);
  // exact data: the restitution constants come back (the main ones at e = 0.7 were fitted there)
  CHECK(r.fitted().restitution_exponent == doctest::Approx(seq.restitution_exponent).epsilon(1e-6));
  CHECK(r.fitted().restitution_mu_ref == doctest::Approx(0.5).epsilon(1e-6));
  CHECK(r.fitted().phi_c_restitution_slope == doctest::Approx(seq.phi_c_restitution_slope).epsilon(1e-6));
  pipeline_options bad = o;
  bad.joint = true;  // with jamming_shift
  CHECK_THROWS_AS(calibrate_dem(rows, bad), rheodem::configuration_error);
  bad = pipeline_options{};
  bad.joint = true;  // without the weights
  CHECK_THROWS_AS(calibrate_dem(rows, bad), rheodem::configuration_error);
  bad = pipeline_options{};
  bad.restitution_distance = true;  // alone
  CHECK_THROWS_AS(calibrate_dem(rows, bad), rheodem::configuration_error);
  bad = pipeline_options{};
  bad.friction_shift = -1.0;
  CHECK_THROWS_AS(calibrate_dem(rows, bad), rheodem::domain_error);
}
