// FSM, Losert, mu(I), Chialvo–Sun–Sundaresan: limits, rate (in)dependence, objectivity.
#include <doctest/doctest.h>

#include <random>

#include "random_tensors.hpp"
#include "rheodem/closure/closure.hpp"

using namespace rheodem::closure;
using namespace rheodem_test;

namespace {
flow_state shear_state(double nu, double gdot = 1.0) {
  flow_state s;
  s.nu = nu;
  s.grad_u = simple_shear(gdot);
  return s;
}
}  // namespace

TEST_CASE("FSM (4.33): stress independent of shear rate and tau/p_c = sin(phi)") {
  const fsm::params p{};
  for (double nu : {0.53, 0.6, 0.62}) {
    const Eigen::Matrix3d ref = fsm::stress(shear_state(nu, 1.0));
    for (double gd : {1e-3, 0.1, 10.0, 1e3}) CHECK(rel_diff(fsm::stress(shear_state(nu, gd)), ref) < 1e-12);
    const double pc = fsm::critical_pressure(nu, p);
    CHECK(shear_stress(ref) / pc == doctest::Approx(0.477159).epsilon(1e-6));  // sin 28.5° (6 digits)
    CHECK(shear_stress(ref) / pc == doctest::Approx(fsm::sin_phi(p)).epsilon(1e-13));
    CHECK(mean_stress(ref) == doctest::Approx(pc).epsilon(1e-15));
  }
  // S = 0 is regularised: isotropic p_c, no NaN.
  const Eigen::Matrix3d rest = fsm::stress(shear_state(0.6, 0.0));
  CHECK(rel_diff(rest, fsm::critical_pressure(0.6) * Eigen::Matrix3d::Identity()) < 1e-15);
}

TEST_CASE("FSM full S&S form: reduces to 4.33 at T = 0, div u = 0; Savage term lowers tau/p_c") {
  flow_state s = shear_state(0.62, 2.0);
  CHECK(rel_diff(fsm::stress_full(s), fsm::stress(s)) < 1e-12);
  s.grad_u = simple_shear(1.0);
  s.e = 0.7;
  s = pte::with_steady_temperature(s);
  const double pc = fsm::critical_pressure(0.62);
  const double ratio = shear_stress(fsm::stress_full(s)) / pc;
  CHECK(ratio == doctest::Approx(fsm::sin_phi({}) * std::sqrt(0.5 / (0.5 + s.T))).epsilon(1e-12));
  CHECK(ratio > 0.381);  // 0.3829 (scripts/closure_reference_values.py); 0.381–0.383 for ν = 0.53–0.62
  CHECK(ratio < 0.383);
  // dilation (div u > 0) lowers, compaction raises the frictional pressure
  flow_state dil = shear_state(0.6, 1.0);
  dil.grad_u(1, 1) = 0.05;
  CHECK(mean_stress(fsm::stress_full(dil)) < fsm::critical_pressure(0.6));
  dil.grad_u(1, 1) = -0.05;
  CHECK(mean_stress(fsm::stress_full(dil)) > fsm::critical_pressure(0.6));
}

TEST_CASE("Objectivity of the strain-rate closures") {
  std::mt19937_64 g(42);
  for (int k = 0; k < 100; ++k) {
    flow_state s = shear_state(0.6);
    s.grad_u = random_matrix(g);
    s.T = 0.2;
    const Eigen::Matrix3d R = random_rotation(g);
    flow_state r = s;
    r.grad_u = R * s.grad_u * R.transpose();
    CHECK(rel_diff(fsm::stress(r), R * fsm::stress(s) * R.transpose()) < 1e-13);
    CHECK(rel_diff(fsm::stress_full(r), R * fsm::stress_full(s) * R.transpose()) < 1e-13);
    CHECK(rel_diff(losert::stress(r), R * losert::stress(s) * R.transpose()) < 1e-13);
    CHECK(rel_diff(mu_i::evaluate(r, 3.0).stress, R * mu_i::evaluate(s, 3.0).stress * R.transpose()) < 1e-13);
    CHECK(rel_diff(chialvo::evaluate(r, 1e5).stress, R * chialvo::evaluate(s, 1e5).stress * R.transpose()) < 1e-13);
  }
}

TEST_CASE("Losert: tau = eta0 (nu_max - nu)^-1.75 gdot, linear in gdot and in eta0") {
  losert::params p;
  p.eta0 = 2.5;
  CHECK(losert::shear_stress(shear_state(0.5, 3.0), p) == doctest::Approx(2.5 * std::pow(0.15, -1.75) * 3.0).epsilon(1e-14));
  CHECK(shear_stress(losert::stress(shear_state(0.5, 3.0), p)) == doctest::Approx(losert::shear_stress(shear_state(0.5, 3.0), p)).epsilon(1e-14));
}

TEST_CASE("mu(I): mu -> mu_s as I -> 0 and mu -> mu_2 as I -> infinity") {
  const mu_i::params p{};
  CHECK(mu_i::friction(0.0, p) == p.mu_s);
  // μ_2 − μ(I) = Δμ I0/(I0 + I) ≤ 0.26·0.279/1e12
  CHECK(std::abs(mu_i::friction(1e12, p) - p.mu_2) < 1e-13);
  CHECK(mu_i::friction(std::numeric_limits<double>::infinity(), p) == p.mu_2);
  CHECK(mu_i::friction(p.I0, p) == doctest::Approx(0.5 * (p.mu_s + p.mu_2)).epsilon(1e-15));
  // through the full evaluation: huge P → I → 0 → μ_s; tiny P → μ_2
  CHECK(mu_i::evaluate(shear_state(0.6), 1e16).friction == doctest::Approx(p.mu_s).epsilon(1e-7));
  CHECK(mu_i::evaluate(shear_state(0.6), 1e-16).friction == doctest::Approx(p.mu_2).epsilon(1e-7));
  // the stress trace is 3P (pressure is the input), even for a compressible ∇u
  flow_state s = shear_state(0.6);
  s.grad_u(0, 0) = 0.3;
  CHECK(mean_stress(mu_i::evaluate(s, 7.0).stress) == doctest::Approx(7.0).epsilon(1e-15));
}

TEST_CASE("Chialvo et al. 2012 blend: asymptotes, continuity at phi_c, intermediate exponent 1/2") {
  // the paper's exponents (2/3, 1/2, 2) and the defaults' fitted ones (docs/physics.md)
  chialvo::params paper{};
  paper.exp_qs = 2.0 / 3.0, paper.exp_int = 0.5, paper.exp_inertial = 2.0;
  for (const chialvo::params& p : {paper, chialvo::params{}}) {
    CAPTURE(p.exp_int);
    // intermediate: exactly a_int γ̂^{exp_int} at Δφ = 0, for every friction
    CHECK(chialvo::pressure_hat(0.0, 1e-4, p).p_hat == doctest::Approx(p.a_int * std::pow(1e-4, p.exp_int)).epsilon(1e-14));
    // continuity at Δφ = 0 from both sides (p̂_qs ∝ |Δφ|^{exp_qs}, 1/p̂_I ∝ Δφ^{exp_I}: relative ≲ 1e-5 at 1e-9)
    const double at = chialvo::pressure_hat(0.0, 1e-3, p).p_hat;
    CHECK(chialvo::pressure_hat(1e-9, 1e-3, p).p_hat == doctest::Approx(at).epsilon(1e-4));
    CHECK(chialvo::pressure_hat(-1e-9, 1e-3, p).p_hat == doctest::Approx(at).epsilon(1e-4));
    // inertial limit γ̂ → 0 below φ_c: Bagnold a_I γ̂² |Δφ|^{-exp_I}; correction p̂_I/p̂_int ≲ 1e-7 here
    const double pin = chialvo::pressure_hat(-0.05, 1e-8, p).p_hat;
    CHECK(pin == doctest::Approx(p.a_inertial * 1e-16 * std::pow(0.05, -p.exp_inertial)).epsilon(1e-6));
    CHECK(chialvo::pressure_hat(-0.05, 1e-8, p).dominant == chialvo::regime::inertial);
    // quasi-static limit γ̂ → 0 above φ_c: rate-independent a_qs Δφ^{exp_qs}
    CHECK(chialvo::pressure_hat(0.01, 1e-14, p).p_hat == doctest::Approx(p.a_qs * std::pow(0.01, p.exp_qs)).epsilon(1e-5));
    CHECK(chialvo::pressure_hat(0.01, 1e-14, p).dominant == chialvo::regime::quasi_static);
  }
  CHECK(chialvo::pressure_hat(0.0, 1e-4, paper).p_hat == doctest::Approx(paper.a_int * 1e-2).epsilon(1e-14));
}

TEST_CASE("Chialvo et al.: at fixed k_n the pressure exponent n (p ~ gdot^n) lies in (0, 2) near jamming") {
  // The thesis' intermediate case (ν = 0.62, μ_p = 0.1, k* = 1e5..1e9 at γ̇ = 1): both P and τ
  // scale as γ̇ⁿ with 0 < n < 2, which no hard-sphere closure reproduces at fixed ν.
  flow_state s;
  s.mu_p = 0.1;
  const double kn = 1e7;  // k* = 1e7 at γ̇ = 1
  for (double nu : {0.60, 0.6127, 0.62}) {
    s.nu = nu;
    s.grad_u = simple_shear(1.0);
    const auto a = chialvo::evaluate(s, kn);
    s.grad_u = simple_shear(1.1);
    const auto b = chialvo::evaluate(s, kn);
    const double n = std::log(b.pressure / a.pressure) / std::log(1.1);
    CAPTURE(nu);
    CHECK(n > 0.0);
    CHECK(n < 2.0);
    CHECK(b.shear_stress > a.shear_stress);
  }
  // far below jamming and slow: Bagnold, n → 2
  s.nu = 0.45;
  s.grad_u = simple_shear(1e-3);
  const auto a = chialvo::evaluate(s, kn);
  s.grad_u = simple_shear(1.1e-3);
  const auto b = chialvo::evaluate(s, kn);
  CHECK(std::log(b.pressure / a.pressure) / std::log(1.1) == doctest::Approx(2.0).epsilon(1e-3));
  // k* form is the same model
  s.grad_u = simple_shear(2.0);
  CHECK(chialvo::evaluate_kstar(s, 1e5).pressure == doctest::Approx(chialvo::evaluate(s, 1e5 * s.rho_s * 4.0).pressure).epsilon(1e-14));
}
