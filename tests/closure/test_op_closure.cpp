// The global order-parameter closure ρ(ν, μ_p, k*, e) (closure/order_parameter_closure.hpp) and
// its calibration (closure/order_parameter_closure_fit.hpp).
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "printed.hpp"
#include "rheodem/closure/order_parameter_closure_fit.hpp"
#include "training_csv.hpp"
#include "rheodem/core/rng.hpp"

namespace {

using namespace rheodem::closure::op_closure;

// A "true" parameter set away from the defaults (the fit starts from the defaults).
params truth() {
  params p;
  p.plateau_mu_ref = 0.45;
  p.plateau_friction_exponent = 0.8;
  p.plateau_kstar_exponent = 0.12;
  p.width = 0.035;
  p.width_kstar_exponent = 0.2;
  p.width_restitution = 1.4;
  p.width_friction_exponent = 0.5;
  p.rise_exponent = 2.6;
  return p;
}

// States like the training design (ν = 0.45–0.62 at μ_p = 0.1–1, k* = 1e4–1e6, e = 0.5–0.9), with
// ρ from the law times exp(σ N(0, 1)) and op_err = σ ρ: a relative noise σ, as the DEM's error.
std::vector<sample> synthetic(const params& p, double sigma, std::uint64_t seed) {
  const rheodem::counter_rng rng(seed);
  std::uint64_t c = 0;
  std::vector<sample> out;
  for (double mu : {0.1, 0.3, 0.5, 1.0})
    for (double ks : {1e4, 1e5, 1e6})
      for (double e : {0.5, 0.7, 0.9})
        for (double nu : {0.45, 0.5, 0.54, 0.57, 0.59, 0.61, 0.63}) {
          const double rho = order_parameter(nu, mu, ks, e, p) * std::exp(sigma * rng.normal(c++));
          out.push_back({nu, mu, ks, e, rho, sigma * rho});
        }
  return out;
}

std::map<std::string, double> values_of(const fit_report& r, bool errors = false) {
  std::map<std::string, double> m;
  for (const auto& v : r.values) m[v.name] = errors ? v.std_error : v.value;
  return m;
}

std::map<std::string, double> values_of(params p) {
  std::map<std::string, double> m;
  const auto f = fit_detail::fields(p);
  for (int k = 0; k < fit_detail::n_params; ++k) m[fit_detail::names[k]] = *f[k];
  return m;
}

// Every distinct (ν, μ_p, k*, e) state of the committed training CSVs (never heldout.csv).
std::vector<sample> committed_training_states() {
  std::vector<sample> out;
  std::set<std::tuple<double, double, double, double>> seen;
  for (const char* f : {"op_nu.csv", "op_kstar.csv", "models.csv", "rop_kt.csv", "op_e.csv", "op_mu.csv", "op_edge.csv"})
    for (const auto& row : rheodem::testing::training_csv_rows(f)) {
      if (row.at("mu") == 0.0) continue;  // ρ = 0 without friction: nothing to fit (as fit_closures)
      if (!seen.insert({row.at("nu"), row.at("mu"), row.at("kstar"), row.at("e")}).second) continue;
      out.push_back({row.at("nu"), row.at("mu"), row.at("kstar"), row.at("e"), row.at("op"), row.at("op_err")});
    }
  return out;
}

}  // namespace

TEST_CASE("op closure fit: noiseless states give back the constants") {
  const params t = truth();
  const fit_report r = fit(synthetic(t, 0.0, 1), params{}, {.weighted = false});
  const auto want = values_of(t);
  for (const auto& [name, v] : values_of(r)) {
    CAPTURE(name);
    CHECK(v == doctest::Approx(want.at(name)).epsilon(1e-7));
  }
  CHECK(r.max_relative_error < 1e-8);
}

TEST_CASE("op closure fit: recovers the constants from noisy states within their standard errors") {
  // σ = 3 % relative noise on 252 states, weighted by op_err = σ ρ. Each constant must come back
  // within 4 of its reported standard errors (a 4σ band: a false failure once in ~16000 per
  // constant); the standard errors themselves scale with σ, so the band is set by the noise level.
  // The model scatter must come out ≈ 0 (the noise is all in op_err): χ²/dof with the DEM errors
  // alone is 1 within 3 √(2/dof).
  const double sigma = 0.03;
  const params t = truth();
  for (std::uint64_t seed : {7u, 8u, 9u}) {
    CAPTURE(seed);
    const auto s = synthetic(t, sigma, seed);
    const fit_report r = fit(s, params{}, {});
    const auto want = values_of(t), se = values_of(r, true);
    for (const auto& [name, v] : values_of(r)) {
      CAPTURE(name);
      CHECK(se.at(name) > 0.0);
      CHECK(std::abs(v - want.at(name)) <= 4.0 * se.at(name));
    }
    const double dof = static_cast<double>(s.size()) - 8.0;
    CHECK(r.chi2_reduced_dem == doctest::Approx(1.0).epsilon(3.0 * std::sqrt(2.0 / dof)));
    CHECK(r.model_scatter < 0.5 * sigma);
    CHECK(r.rms_log_residual == doctest::Approx(sigma).epsilon(0.2));
  }
}

TEST_CASE("op closure: limits — 0 in the dilute limit and without friction, below 1, rises with nu") {
  const params p{};
  CHECK(order_parameter(0.0, 0.5, 1e5, 0.7) == 0.0);
  CHECK(order_parameter(0.5, 0.0, 1e5, 0.7) == 0.0);
  CHECK(order_parameter(0.01, 1.0, 1e4, 0.5) < 1e-4);
  // ∝ ν^n as ν → 0: the local exponent between ν = 0.005 and 0.01 is n to 2 % (the correction is O(ν/φ_c))
  CHECK(std::log(order_parameter(0.01, 1.0, 1e4, 0.5) / order_parameter(0.005, 1.0, 1e4, 0.5)) / std::log(2.0) ==
        doctest::Approx(p.rise_exponent).epsilon(0.02));
  CHECK(order_parameter(0.05, 1.0, 1e4, 0.5) < 1e-3);
  for (double mu : {0.01, 0.1, 0.5, 1.0, 10.0})
    for (double ks : {1e2, 1e4, 1e5, 1e7, 1e12})
      for (double e : {0.05, 0.5, 0.7, 0.95}) {
        CAPTURE(mu);
        CAPTURE(ks);
        CAPTURE(e);
        const double rho_max = plateau(mu, ks, p);
        CHECK(rho_max < 1.0);
        CHECK(rho_max > 0.0);
        double prev = 0.0;
        for (int i = 0; i <= 400; ++i) {
          const double nu = 0.0025 * i * 0.999;
          const double rho = order_parameter(nu, mu, ks, e, p);
          CHECK(rho >= prev);  // non-decreasing in ν
          CHECK(rho >= 0.0);
          CHECK(rho < 1.0);
          CHECK(rho <= rho_max);
          prev = rho;
        }
        // the rise ends at the Chialvo closure's jamming point
        const double phi_c = rheodem::closure::chialvo::jamming_fraction(mu, e, p.jamming);  // φ_c(μ_p, e)
        CHECK(order_parameter(phi_c, mu, ks, e, p) == rho_max);
        CHECK(order_parameter(phi_c - 0.05, mu, ks, e, p) < rho_max);
      }
  // saturates below 1 even where 1 − exp(−A) rounds to 1
  CHECK(plateau(1000.0, 1e15, p) < 1.0);
  CHECK(order_parameter(0.9, 1000.0, 1e15, 0.7, p) < 1.0);
}

TEST_CASE("op closure: softness widens the rise, friction raises the plateau, dissipation the dilute tail") {
  // well below jamming soft grains have more enduring contacts; jammed, stiff grains do
  CHECK(order_parameter(0.45, 0.5, 1e4, 0.7) > order_parameter(0.45, 0.5, 1e6, 0.7));
  CHECK(order_parameter(0.62, 0.5, 1e4, 0.7) < order_parameter(0.62, 0.5, 1e6, 0.7));
  CHECK(width(0.5, 1e4, 0.7) > width(0.5, 1e6, 0.7));
  CHECK(plateau(1.0, 1e5) > plateau(0.5, 1e5));
  CHECK(plateau(0.5, 1e5) > plateau(0.1, 1e5));
  CHECK(order_parameter(0.45, 1.0, 1e5, 0.5) > order_parameter(0.45, 1.0, 1e5, 0.9));
  // e is felt in the dilute tail only: at and above φ_c ρ = ρ_max(μ_p, k*) whatever e
  CHECK(order_parameter(0.62, 1.0, 1e5, 0.5) == order_parameter(0.62, 1.0, 1e5, 0.9));
}

TEST_CASE("op closure: bad input throws a domain_error naming the parameter") {
  using rheodem::domain_error;
  const auto name_of = [](auto&& f) {
    try {
      f();
    } catch (const domain_error& e) {
      return e.parameter();
    }
    return std::string("(no throw)");
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(name_of([] { (void)order_parameter(-0.1, 0.5, 1e5, 0.7); }) == "nu");
  CHECK(name_of([] { (void)order_parameter(1.0, 0.5, 1e5, 0.7); }) == "nu");
  CHECK(name_of([&] { (void)order_parameter(nan, 0.5, 1e5, 0.7); }) == "nu");
  CHECK(name_of([] { (void)order_parameter(0.5, -0.1, 1e5, 0.7); }) == "mu_p");
  CHECK(name_of([] { (void)order_parameter(0.5, 0.5, 0.0, 0.7); }) == "kstar");
  CHECK(name_of([] { (void)order_parameter(0.5, 0.5, 1e5, 1.0); }) == "e");
  CHECK(name_of([] { (void)order_parameter(0.5, 0.5, 1e5, 0.0); }) == "e");
  params p;
  p.rise_exponent = 1.0;
  CHECK(name_of([&] { (void)order_parameter(0.5, 0.5, 1e5, 0.7, p); }) == "rise_exponent");
  p = {};
  p.width = 0.0;
  CHECK(name_of([&] { (void)order_parameter(0.5, 0.5, 1e5, 0.7, p); }) == "width");
  p = {};
  p.plateau_mu_ref = -1.0;
  CHECK(name_of([&] { (void)plateau(0.5, 1e5, p); }) == "plateau_mu_ref");
  p = {};
  p.e_ref = 1.0;
  CHECK(name_of([&] { (void)order_parameter(0.5, 0.5, 1e5, 0.7, p); }) == "e_ref");
  try {
    (void)order_parameter(0.5, 0.5, 1e5, 1.5);
    FAIL("no throw");
  } catch (const domain_error& e) {
    CHECK(std::string(e.what()).find("(0, 1)") != std::string::npos);
  }
  // the fit: too few states, a zero ρ, a missing error bar in a weighted fit
  auto s = synthetic(truth(), 0.03, 3);
  CHECK_THROWS_AS(fit(std::span(s.data(), 8), params{}, {.weighted = false}), domain_error);
  auto zero = s;
  zero[5].op = 0.0;
  CHECK(name_of([&] { (void)fit(zero); }) == "op (fitted sample)");
  auto no_err = s;
  no_err[5].op_err = 0.0;
  CHECK(name_of([&] { (void)fit(no_err); }) == "op_err (weighted fit)");
  CHECK_NOTHROW(fit(no_err, params{}, {.weighted = false}));
}

TEST_CASE("op closure: the default constants are the calibration on the committed training states") {
  // fit_closures --model op-closure on validation/medium's op_nu, op_kstar, models, rop_kt, op_e,
  // op_mu, op_edge (the training states but the frictionless ones; heldout.csv is never fitted), with the Chialvo closure's
  // φ_c(μ_p, e). The defaults are written with 5 significant digits (4 moved ρ by 0.2 % on a
  // training state); the refit must agree within half a unit of the last printed digit.
  const auto s = committed_training_states();
  CHECK(s.size() == 140);
  const fit_report r = fit(s);
  const std::map<std::string, std::string> printed = {
      {"plateau_mu_ref", "0.35304"}, {"plateau_friction_exponent", "0.98642"}, {"plateau_kstar_exponent", "0.16682"},
      {"width", "0.024517"}, {"width_kstar_exponent", "0.28538"}, {"width_restitution", "1.9865"},
      {"width_friction_exponent", "0.52648"}, {"rise_exponent", "1.8985"}};
  const auto defaults = values_of(params{});
  for (const auto& [name, v] : values_of(r)) {
    CAPTURE(name);
    CHECK(rheodem_test::matches_printed(v, printed.at(name)));
    CHECK(defaults.at(name) == std::stod(printed.at(name)));
  }
  // the fit quality quoted in docs/validation.md §9
  CHECK(r.model_scatter == doctest::Approx(0.2260).epsilon(0.005));
  CHECK(r.median_relative_error == doctest::Approx(0.1081).epsilon(0.01));
}
