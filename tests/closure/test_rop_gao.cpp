// ROP and Gao: split/inverse round trips, objectivity, coefficient identities.
#include <doctest/doctest.h>

#include <random>

#include "random_tensors.hpp"
#include "rheodem/closure/closure.hpp"

using namespace rheodem::closure;
using namespace rheodem_test;

TEST_CASE("ROP: split then inverse returns the original from both sides") {
  // 1e-12 relative: the inverse amplifies round-off by at most 1/β ≈ 1600 (at ρ = 0.89) or
  // 1/(1−β) ≤ 25, times ~1e-16 per operation, i.e. ≤ 1e-12 with margin.
  std::mt19937_64 g(12345);
  std::uniform_real_distribution<double> urho(0.0, 0.89);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Matrix3d sigma = random_symmetric(g, k % 2 ? 2.0 : 0.0);  // also σ0 ≈ 0 cases
    const double rho = urho(g);
    const rop::parts p = rop::split(sigma, rho);
    CHECK(rel_diff(p.fluid + p.solid, sigma) < 1e-15);
    CHECK(rel_diff(rop::total_from_fluid(p.fluid, rho), sigma) < 1e-12);
    CHECK(rel_diff(rop::total_from_solid(p.solid, rho), sigma) < 1e-12);
  }
}

TEST_CASE("ROP: the split matches the defining form sigma0 (alpha I + beta b)") {
  const Eigen::Matrix3d sigma{{1.2, -0.3, 0.05}, {-0.3, 1.0, 0.0}, {0.05, 0.0, 0.8}};  // a synthetic stress
  for (double rho : {0.0, 0.2, 0.5, 0.8, 0.9, 1.0}) {
    const double s0 = mean_stress(sigma);
    const Eigen::Matrix3d b = sigma / s0 - Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d f = s0 * (rop::alpha(rho) * Eigen::Matrix3d::Identity() + rop::beta(rho) * b);
    CHECK(rel_diff(rop::split(sigma, rho).fluid, f) < 1e-14);
    // solid part = σ0((1−α)I + (1−β)b), Eq. 4.13
    const Eigen::Matrix3d s = s0 * ((1 - rop::alpha(rho)) * Eigen::Matrix3d::Identity() + (1 - rop::beta(rho)) * b);
    CHECK(rel_diff(rop::split(sigma, rho).solid, s) < 1e-14);
  }
  // The text says α = β = 1 at ρ = 0, but the polynomial gives 0.97/0.96: we test the polynomial.
  CHECK(rop::alpha(0.0) == doctest::Approx(0.97).epsilon(1e-15));
  CHECK(rop::beta(0.0) == doctest::Approx(0.96).epsilon(1e-15));
}

TEST_CASE("ROP and Gao splits are objective: R sigma R^T in gives R sigma' R^T out") {
  std::mt19937_64 g(777);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Matrix3d sigma = random_symmetric(g);
    const Eigen::Matrix3d R = random_rotation(g);
    const double rho = 0.8 * (k % 10) / 9.0;
    const auto p = rop::split(sigma, rho);
    const auto pr = rop::split(R * sigma * R.transpose(), rho);
    CHECK(rel_diff(pr.fluid, R * p.fluid * R.transpose()) < 1e-13);
    CHECK(rel_diff(rop::total_from_fluid(R * p.fluid * R.transpose(), rho), R * sigma * R.transpose()) < 1e-12);
    const gao::coefficients c = gao::gao_coefficients(rho, 0.1);
    CHECK(rel_diff(gao::fluid_stress(R * sigma * R.transpose(), c), R * gao::fluid_stress(sigma, c) * R.transpose()) < 1e-13);
  }
}

TEST_CASE("Gao: gamma term is traceless; gamma = 0 equals the linear split and inverts") {
  std::mt19937_64 g(99);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Matrix3d sigma = random_symmetric(g);
    const double rho = 0.05 + 0.9 * (k % 20) / 19.0;
    const auto c = gao::gao_coefficients(rho, 0.37);
    const Eigen::Matrix3d f = gao::fluid_stress(sigma, c);
    CHECK(f.trace() == doctest::Approx(3.0 * c.alpha * mean_stress(sigma)).epsilon(1e-13));
    const auto c0 = gao::gao_coefficients(rho);
    CHECK(rel_diff(gao::fluid_stress(sigma, c0), rop::split(sigma, c0.alpha, c0.beta).fluid) < 1e-13);
    const auto p0 = gao::split(sigma, c0);
    CHECK(rel_diff(rop::total_from_fluid(p0.fluid, c0.alpha, c0.beta), sigma) < 1e-12);
    CHECK(rel_diff(rop::total_from_solid(p0.solid, c0.alpha, c0.beta), sigma) < 1e-10);  // 1/(1−α) ≤ 1/0.09 here
  }
}

TEST_CASE("ROP compositions: ROP-DEM inverts DEM parts; ROP-FSM solid part is the FSM stress") {
  flow_state s;
  s.nu = 0.6;
  s.op = 0.4;
  s.grad_u = simple_shear(2.0);
  const auto c = rop::rop_fsm(s);
  CHECK(rel_diff(c.solid, fsm::stress(s)) < 1e-15);
  CHECK(rel_diff(rop::split(c.total, s.op).solid, c.solid) < 1e-12);
  CHECK(rel_diff(rop::rop_dem_from_solid(c.solid, s.op), c.total) < 1e-15);
  s.T = 0.3;
  const auto k = rop::rop_kt(s);
  CHECK(rel_diff(rop::split(k.total, s.op).fluid, ktgf::stress(s)) < 1e-12);
  CHECK(rel_diff(rop::rop_dem_from_fluid(k.fluid, s.op), k.total) < 1e-15);
}
