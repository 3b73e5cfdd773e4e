// Reference values of the closures, computed independently of this code by
// scripts/closure_reference_values.py, which writes every formula out again from its published
// form (thesis chapter 4 with the corrections of docs/physics.md; Lun et al. 1984 in the MFIX
// form, Johnson & Jackson 1987, Losert et al. 2000, Jop et al. 2006) in plain Python. Rerun it
// with `/usr/bin/python3 scripts/closure_reference_values.py`: it prints each value beside the
// string used here and exits non-zero if one disagrees. Tolerance: ½ unit of the last printed
// digit (printed.hpp).
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "printed.hpp"
#include "rheodem/closure/closure.hpp"

using namespace rheodem::closure;
using rheodem_test::matches_printed;

namespace {
flow_state shear_state(double nu, double e, double gdot = 1.0) {
  flow_state s;
  s.nu = nu;
  s.e = e;
  s.grad_u = simple_shear(gdot);
  return s;
}
}  // namespace

TEST_CASE("g0 (thesis 4.21, nu_max = 0.65) matches the reference values") {
  const radial_distribution g0{};
  CHECK(matches_printed(g0(0.45), "8.66849"));
  CHECK(matches_printed(g0(0.62), "63.989"));
}

TEST_CASE("KTGF at the Lun steady temperature matches the reference table") {
  struct row { double nu, e; std::string g0, T, Talg, Talg2, p, mus, etamub, kappa, ratio; };
  const std::vector<row> rows = {
      {0.45, 0.7, "8.6685", "0.293287", "0.264827", "0.529654", "3.5951", "1.83859", "2.32182", "4.4792", "0.51142"},
      {0.5, 0.7, "11.942", "0.286517", "0.259703", "0.519405", "5.82803", "3.01934", "3.90299", "7.31408", "0.51807"},
      {0.53, 0.7, "15.205", "0.283385", "0.257201", "0.514402", "8.14618", "4.24885", "5.55305", "10.2628", "0.52158"},
      {0.55, 0.7, "18.463", "0.281588", "0.255724", "0.511448", "10.508", "5.50333", "7.23847", "13.2699", "0.52373"},
      {0.57, 0.7, "23.346", "0.279987", "0.254379", "0.508758", "14.0952", "7.41043", "9.80261", "17.8398", "0.52574"},
      {0.58, 0.7, "26.832", "0.279251", "0.253751", "0.507502", "16.6768", "8.78365", "11.6498", "21.1297", "0.5267"},
      {0.6, 0.7, "37.982", "0.277892", "0.252576", "0.505153", "24.9924", "13.2091", "17.605", "31.7304", "0.52853"},
      {0.62, 0.7, "63.989", "0.276669", "0.2515", "0.502999", "44.5185", "23.6053", "31.5999", "56.6289", "0.53024"},
      {0.45, 0.9, "8.6685", "0.951001", "0.859819", "1.71964", "12.9326", "3.99946", "4.67281", "11.9921", "0.30925"},
      {0.53, 0.9, "15.205", "0.917585", "0.83306", "1.66612", "29.3708", "9.22274", "11.1679", "27.2893", "0.31401"},
      {0.62, 0.9, "63.989", "0.89441", "0.813055", "1.62611", "160.726", "51.1162", "63.5008", "149.643", "0.31803"},
  };
  for (const auto& r : rows) {
    CAPTURE(r.nu);
    CAPTURE(r.e);
    flow_state s = shear_state(r.nu, r.e);
    const auto steady = pte::steady_temperature(s);
    REQUIRE(steady.converged);
    s.T = steady.T;
    const auto c = ktgf::evaluate(s);
    CHECK(matches_printed(c.g0, r.g0));
    CHECK(matches_printed(s.T, r.T));
    CHECK(matches_printed(pte::algebraic_temperature(s), r.Talg));
    CHECK(matches_printed(pte::algebraic_temperature(s, {.invariant = pte::strain_invariant::gdot_squared}), r.Talg2));
    CHECK(matches_printed(c.pressure, r.p));
    CHECK(matches_printed(c.mu_s, r.mus));
    CHECK(matches_printed(0.5 * (1.0 + r.e) * c.mu_b, r.etamub));
    CHECK(matches_printed(c.conductivity, r.kappa));
    const Eigen::Matrix3d sig = ktgf::stress(s);
    CHECK(matches_printed(shear_stress(sig) / mean_stress(sig), r.ratio));
    // At the steady state production τγ̇ = μ_s γ̇² equals the dissipation J (thesis 4.27).
    CHECK(c.mu_s == doctest::Approx(c.dissipation).epsilon(1e-12));
  }
}

TEST_CASE("ROP alpha, beta (A = +0.96) match the reference table") {
  CHECK(matches_printed(rop::alpha(0.0), "0.97000"));
  CHECK(matches_printed(rop::beta(0.0), "0.96000"));
  CHECK(matches_printed(rop::alpha(0.2), "0.71616"));
  CHECK(matches_printed(rop::beta(0.2), "0.65144"));
  CHECK(matches_printed(rop::alpha(0.5), "0.34875"));
  CHECK(matches_printed(rop::beta(0.5), "0.29375"));
  CHECK(matches_printed(rop::alpha(0.8), "0.07944"));
  CHECK(matches_printed(rop::beta(0.8), "0.05216"));
  CHECK(matches_printed(rop::alpha(0.9), "0.02743"));
  CHECK(matches_printed(rop::beta(0.9), "-0.00453"));
  // α(1) = 0.97 − 1.23 − 0.31 + 0.57 = 0 exactly; only round-off remains.
  CHECK(std::abs(rop::alpha(1.0)) < 1e-15);
  CHECK(matches_printed(rop::beta(1.0), "-0.05000"));
  // β changes sign at the documented root 0.891205 (±5e-7, its printed precision).
  CHECK(rop::beta(rop::beta_root - 5e-7) > 0.0);
  CHECK(rop::beta(rop::beta_root + 5e-7) < 0.0);
  const auto g = gao::gao_coefficients(0.3);
  CHECK(matches_printed(g.alpha, "0.526"));
  CHECK(matches_printed(g.beta, "0.410"));
}

TEST_CASE("ROP-KT at nu = 0.62, e = 0.7 matches the reference values") {
  flow_state s = shear_state(0.62, 0.7);
  struct row { double rho; std::string p, tau; };
  for (const row& r : {row{0.0, "45.895", "24.589"}, row{0.5, "127.65", "80.359"}, row{0.8, "560.40", "452.56"}}) {
    s.op = r.rho;
    const auto c = rop::rop_kt_steady(s);
    CHECK(matches_printed(mean_stress(c.total), r.p));
    CHECK(matches_printed(shear_stress(c.total), r.tau));
  }
}

TEST_CASE("FSM critical pressure p_c/Fr matches the reference values") {
  const fsm::params p{};
  const std::vector<std::pair<double, std::string>> rows = {
      {0.53, "36.169"}, {0.55, "250"}, {0.57, "1495.36"}, {0.58, "3807.94"}, {0.60, "32000"}, {0.62, "592593"}};
  for (const auto& row : rows) {
    const double nu = row.first;  // no structured binding: doctest CAPTURE lambdas on clang 14
    const std::string& ref = row.second;
    CAPTURE(nu);
    CHECK(matches_printed(fsm::critical_pressure(nu, p) / p.Fr, ref));
  }
  CHECK(fsm::critical_pressure(0.5, p) == 0.0);
  CHECK(fsm::critical_pressure(0.3, p) == 0.0);
}

TEST_CASE("Losert shear stress matches the reference values") {
  CHECK(matches_printed(losert::shear_stress(shear_state(0.45, 0.7)), "16.7185"));
  CHECK(matches_printed(losert::shear_stress(shear_state(0.62, 0.7)), "462.421"));
}

TEST_CASE("mu(I) table (gdot = 1, d = 1, rho_s = 6/pi) matches the reference values") {
  const flow_state s = shear_state(0.6, 0.7);
  struct row { double P; std::string I, mu; };
  for (const row& r : {row{0.01, "13.8198", "0.638291"}, row{0.1, "4.37019", "0.627769"}, row{1, "1.38198", "0.599526"},
                       row{10, "0.437019", "0.541533"}, row{100, "0.138198", "0.468520"}}) {
    CAPTURE(r.P);
    const auto m = mu_i::evaluate(s, r.P);
    CHECK(matches_printed(m.inertial_number, r.I));
    CHECK(matches_printed(m.friction, r.mu));
    CHECK(m.shear_stress == doctest::Approx(m.friction * r.P).epsilon(1e-12));
    CHECK(shear_stress(m.stress) == doctest::Approx(m.shear_stress).epsilon(1e-12));
  }
  CHECK(matches_printed(mu_i::params{}.mu_s, "0.381863"));
  CHECK(matches_printed(mu_i::params{}.mu_2, "0.643468"));
}

TEST_CASE("Jop-KT (P = Lun p at the steady T, e = 0.7) matches the reference values") {
  struct row { double nu; std::string I, mu, tau; };
  for (const row& r : {row{0.45, "0.728862", "0.571050", "2.05298"}, row{0.62, "0.207124", "0.493326", "21.9621"}}) {
    CAPTURE(r.nu);
    const auto m = mu_i::evaluate_kt(shear_state(r.nu, 0.7));
    CHECK(matches_printed(m.inertial_number, r.I));
    CHECK(matches_printed(m.friction, r.mu));
    CHECK(matches_printed(m.shear_stress, r.tau));
  }
}

TEST_CASE("Table 4.1 'PTE solution' is Eq. 4.28 with S_ijS_ij := gdot^2 (variant A)") {
  // Thesis Table 4.1 (e = 0.7, gdot = 1): printed to 3 decimals (±5e-4). At nu_max = 0.65 the
  // largest residual is 6.5e-4 (row 0.45), and no nu_max rounds all five rows (the best, 0.6493,
  // leaves 5.7e-4; scripts/closure_reference_values.py). The tolerance 7e-4 is that bound, i.e.
  // the test fails if the convention or K3 form is wrong (variant C, the 1993 K3, misses row
  // 0.45 by 1e-2; the consistent convention halves T).
  const pte::options thesis{.invariant = pte::strain_invariant::gdot_squared};
  const std::vector<std::pair<double, double>> table = {{0.45, 0.529}, {0.53, 0.514}, {0.58, 0.508}, {0.60, 0.505}, {0.62, 0.503}};
  for (const auto& row : table) {
    const double nu = row.first, T = row.second;  // (see above)
    CAPTURE(nu);
    const flow_state s = shear_state(nu, 0.7);
    CHECK(std::abs(pte::algebraic_temperature(s, thesis) - T) <= 7e-4);
    // Exactly twice the consistent value: T ∝ S_ijS_ij in simple shear (tr D = 0).
    CHECK(pte::algebraic_temperature(s, thesis) == doctest::Approx(2.0 * pte::algebraic_temperature(s)).epsilon(1e-14));
  }
  // Variant C (MFIX 1993 / OpenFOAM K3) and variant E (Lun steady T with doubled production).
  const flow_state s45 = shear_state(0.45, 0.7);
  // 0.5191645 (scripts/closure_reference_values.py). An earlier hand tabulation printed 0.51917,
  // rounded twice via 0.519165; the reference here is the value rounded once.
  CHECK(matches_printed(pte::algebraic_temperature(s45, {.invariant = pte::strain_invariant::gdot_squared, .k3 = pte::k3_form::mfix_1993}), "0.51916"));
  CHECK(matches_printed(pte::steady_temperature(s45, {.invariant = pte::strain_invariant::gdot_squared}).T, "0.58657"));
  // alpha_visc = 1.6 (MFIX) column D(α 1.6).
  ktgf::params mfix;
  mfix.alpha_visc = 1.6;
  CHECK(matches_printed(pte::steady_temperature(s45, {.kt = mfix}).T, "0.31995"));
}
