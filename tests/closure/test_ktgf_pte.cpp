// KTGF limits and invariances; PTE solvers.
#include <doctest/doctest.h>

#include <random>

#include "random_tensors.hpp"
#include "rheodem/closure/closure.hpp"

using namespace rheodem::closure;
using namespace rheodem_test;

namespace {
flow_state shear_state(double nu, double e, double gdot = 1.0, double T = 0.0) {
  flow_state s;
  s.nu = nu;
  s.e = e;
  s.T = T;
  s.grad_u = simple_shear(gdot);
  return s;
}
}  // namespace

TEST_CASE("flow_state kinematics: simple shear invariants") {
  const Eigen::Matrix3d L = simple_shear(3.0);
  const Eigen::Matrix3d D = rate_of_strain(L);
  CHECK(double_dot(D, D) == doctest::Approx(4.5));  // γ̇²/2
  CHECK(double_dot(deviator(D), deviator(D)) == doctest::Approx(4.5));
  CHECK(shear_rate_magnitude(L) == doctest::Approx(3.0));
  CHECK(D(0, 1) == 1.5);
}

TEST_CASE("KTGF dilute limit: p -> rho_s nu T and mu_s -> Lun's dilute viscosity") {
  const flow_state s = shear_state(1e-9, 1.0, 1.0, 2.0);
  // p/(ρ_s ν T) − 1 = 4ηνg0 ≈ 4e-9 here.
  CHECK(std::abs(ktgf::pressure(s) / (s.rho_s * s.nu * s.T) - 1.0) < 1e-8);
  // e = 1 (η = 1), α_visc = 1: μ_s → μ = 5 ρ_s d √(πT)/96; the first collisional correction is
  // O(ν^{1/3}) through 1/g0 = 1 − (ν/ν_max)^{1/3} ≈ 1 − 1.2e-3.
  ktgf::params lun;
  lun.alpha_visc = 1.0;
  const double mu = 5.0 * s.rho_s * s.d * std::sqrt(std::numbers::pi * s.T) / 96.0;
  CHECK(ktgf::shear_viscosity(s, lun) == doctest::Approx(mu).epsilon(3e-3));
  CHECK(ktgf::dissipation(s) == 0.0);  // e = 1: elastic
}

TEST_CASE("KTGF coefficients are positive and finite over the domain; kappa > 0 even for e < 0.61") {
  // With the thesis' (41η − 33) typo, κ_coll turns negative for e < 0.61 (docs/physics.md, corrections (d)).
  for (double nu : {0.01, 0.1, 0.3, 0.5, 0.6, 0.64, 0.6499}) {
    for (double e : {0.05, 0.3, 0.6, 0.7, 0.9, 1.0}) {
      for (double T : {1e-6, 1.0, 1e4}) {
        CAPTURE(nu); CAPTURE(e); CAPTURE(T);
        const auto c = ktgf::evaluate(shear_state(nu, e, 1.0, T));
        for (double v : {c.g0, c.pressure, c.mu, c.mu_b, c.mu_s, c.conductivity}) {
          CHECK(std::isfinite(v));
          CHECK(v > 0.0);
        }
        CHECK(std::isfinite(c.dissipation));
        CHECK(c.dissipation >= 0.0);
      }
    }
  }
}

TEST_CASE("KTGF divergence at nu_max: g0 ~ 3 nu_max/(nu_max - nu), and nu >= nu_max throws") {
  const double nm = 0.65;
  for (double eps : {1e-4, 1e-6}) {
    const double g = radial_distribution{}(nm - eps);
    // next-order term of 1/(1 − x^{1/3}) near x = 1 is a relative (1 − x)/3 ≈ eps/(3 nm)
    CHECK(g * eps / (3.0 * nm) == doctest::Approx(1.0).epsilon(eps));
  }
  CHECK_THROWS_AS(ktgf::pressure(shear_state(nm, 0.7, 1.0, 1.0)), rheodem::domain_error);
  CHECK(ktgf::pressure(shear_state(nm - 1e-6, 0.7, 1.0, 1.0)) > 1e4 * ktgf::pressure(shear_state(0.45, 0.7, 1.0, 1.0)));
}

TEST_CASE("g0 variants") {
  radial_distribution cs{g0_model::carnahan_starling};
  CHECK(cs(0.3) == doctest::Approx((1 - 0.15) / std::pow(0.7, 3)));
  radial_distribution ls{g0_model::lun_savage, 0.65};
  CHECK(ls(0.3) == doctest::Approx(std::pow(1 - 0.3 / 0.65, -2.5 * 0.65)));
  radial_distribution ch{g0_model::chialvo_sundaresan, 0.6};
  CHECK(ch(0.5) == doctest::Approx(cs(0.5) + 0.58 * 0.25 / std::pow(0.1, 1.5)));
  CHECK_THROWS_AS(ch(0.6), rheodem::domain_error);
  CHECK(radial_distribution{}(0.0) == 1.0);
}

TEST_CASE("KTGF stress is objective and the shear stress scales as gdot^2 at the steady T") {
  std::mt19937_64 g(5);
  for (int k = 0; k < 100; ++k) {
    flow_state s = shear_state(0.55, 0.8, 1.0, 0.4);
    s.grad_u = random_matrix(g);
    const Eigen::Matrix3d R = random_rotation(g);
    flow_state sr = s;
    sr.grad_u = R * s.grad_u * R.transpose();
    CHECK(rel_diff(ktgf::stress(sr), R * ktgf::stress(s) * R.transpose()) < 1e-13);
  }
  const auto tau = [](double gd) {
    return shear_stress(ktgf::stress(pte::with_steady_temperature(shear_state(0.5, 0.7, gd))));
  };
  CHECK(tau(10.0) / tau(1.0) == doctest::Approx(100.0).epsilon(1e-12));  // inertial (Bagnold) scaling
}

TEST_CASE("PTE: explicit Euler, Newton and the closed form agree") {
  for (double nu : {0.45, 0.53, 0.58, 0.62}) {
    for (double e : {0.7, 0.9}) {
      CAPTURE(nu); CAPTURE(e);
      const flow_state s = shear_state(nu, e, 1.7);
      const auto newton = pte::steady_temperature(s);
      const auto euler = pte::explicit_euler(s);
      const double closed = pte::make_balance(s).steady_T();
      REQUIRE(newton.converged);
      REQUIRE(euler.converged);
      CHECK(newton.T == doctest::Approx(closed).epsilon(1e-13));
      CHECK(newton.residual < 1e-12);
      // Euler with dt = 0.5/λ contracts the error by 1/2 per step, so at the stop rule
      // |ΔT| < 1e-13 T the remaining error is ≲ 1e-13 T; 1e-11 leaves room for the
      // non-linearity of the first steps.
      CHECK(euler.T == doctest::Approx(newton.T).epsilon(1e-11));
      // simple shear: T* = μ_s,T γ̇² / J_T
      const auto k = ktgf::scaled_coefficients(s);
      CHECK(newton.T == doctest::Approx(k.mu_s_T * 1.7 * 1.7 / k.J_T).epsilon(1e-13));
    }
  }
}

TEST_CASE("PTE: the thesis' fixed step dt = 0.02/gdot is stable at nu = 0.62 but not near nu_max") {
  const flow_state s = shear_state(0.62, 0.7);
  const double lambda = pte::make_balance(s).relaxation_rate();
  CHECK(lambda == doctest::Approx(48.0).epsilon(0.02));  // λ/γ̇ = 48.04 (scripts/closure_reference_values.py)
  pte::euler_options fixed;
  fixed.dt = 0.02;
  const auto r = pte::explicit_euler(s, {}, fixed);
  CHECK(r.T == doctest::Approx(pte::steady_temperature(s).T).epsilon(1e-10));
  fixed.dt = 2.01 / lambda;
  CHECK_THROWS_AS(pte::explicit_euler(s, {}, fixed), rheodem::domain_error);
  fixed.dt = 0.02;
  CHECK_THROWS_AS(pte::explicit_euler(shear_state(0.645, 0.7), {}, fixed), rheodem::domain_error);
  CHECK(pte::steady_temperature(shear_state(0.645, 0.7)).converged);
}

TEST_CASE("PTE: Newton converges from any positive start, also in compressible flow") {
  std::mt19937_64 g(3);
  for (int k = 0; k < 50; ++k) {
    flow_state s = shear_state(0.5, 0.75);
    s.grad_u = random_matrix(g);
    const double closed = pte::make_balance(s).steady_T();
    for (double T0 : {1e-12, 1e-3, 1.0, 1e6}) {
      const auto r = pte::steady_temperature(s, {}, {.T0 = T0});
      CHECK(r.converged);
      CHECK(r.T == doctest::Approx(closed).epsilon(1e-12));
      CHECK(std::abs(pte::make_balance(s).rhs(r.T)) <= 1e-11 * pte::make_balance(s).production(r.T));
    }
  }
  // No deformation: nothing produces fluctuation energy, T = 0.
  flow_state rest = shear_state(0.5, 0.7, 0.0);
  CHECK(pte::steady_temperature(rest).T == 0.0);
}

TEST_CASE("PTE: e = 1 has no steady state under shear; Euler that cannot finish throws") {
  CHECK_THROWS_AS(pte::steady_temperature(shear_state(0.5, 1.0)), rheodem::domain_error);
  CHECK_THROWS_AS(pte::algebraic_temperature(shear_state(0.5, 1.0)), rheodem::domain_error);
  pte::euler_options few;
  few.max_steps = 3;
  few.T0 = 100.0;
  CHECK_THROWS_AS(pte::explicit_euler(shear_state(0.5, 0.7), {}, few), rheodem::convergence_error);
}
