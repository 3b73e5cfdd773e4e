// Stability bounds and the blow-up guard: the von Neumann bound of every integrator measured on
// its own step map, dt above the bound refused, and NaN / runaway overlap / runaway speed stopped
// at the step they appear with the step, particle and quantity named — never a silent NaN.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <algorithm>

#include <cmath>
#include <limits>
#include <string>

#include "rheodem/core/parallel.hpp"
#include "rheodem/integrate/gear.hpp"
#include "rheodem/integrate/leapfrog.hpp"
#include "rheodem/integrate/symplectic_euler.hpp"
#include "rheodem/integrate/velocity_verlet.hpp"
#include "reliability/scenes.hpp"
#include "reliability/von_neumann.hpp"

using namespace rheodem;

TEST_CASE_TEMPLATE("von Neumann: the symplectic schemes are stable exactly up to omega dt = 2", I,
                   integrate::velocity_verlet, integrate::leapfrog, integrate::symplectic_euler) {
  // Below the bound the step map of x'' = −ω²x has |eigenvalues| = 1 to round-off (symplectic):
  CHECK(testing::spectral_radius<I>(1.9) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(testing::spectral_radius<I>(2.05) > 1.5);  // and real eigenvalues beyond it
  // The bisected threshold (growth ≤ 5 % per period) sits just above 2: ρ − 1 ∝ sqrt(ω dt − 2).
  const double w = testing::measured_stability_limit<I>();
  CHECK(w == doctest::Approx(2.0).epsilon(1e-3));
  CHECK(testing::sheared_sim<I>::stability_limit() <= w);
}

namespace {
/// The spectral radius of Gear's method on x'' = −ω²x built from its published form (Allen &
/// Tildesley, App. E), independently of the policy's code: the predictor is the Pascal matrix on
/// the scaled derivatives r_k = dt^k/k! x^(k), k = 0..4; the corrector adds c Δ with
/// Δ = dt²/2 x''(r0_pred) − r2_pred and c = (19/120, 3/4, 1, 1/2, 1/12). The spin block (4 values,
/// first order, no torque here: Δ = −w1_pred, d = (3/8, 1, 3/4, 1/6)) is included, as the
/// policy's step map contains it.
double gear_reference_radius(double wdt) {
  auto pascal = [](int n) {
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j) {
        double b = 1;  // binomial(j, i)
        for (int k = 0; k < i; ++k) b = b * (j - k) / (k + 1);
        P(i, j) = b;
      }
    return P;
  };
  Eigen::VectorXd c(5), g = Eigen::VectorXd::Zero(5);
  c << 19.0 / 120, 3.0 / 4, 1.0, 1.0 / 2, 1.0 / 12;
  g(0) = -0.5 * wdt * wdt;  // Δ = −(ω dt)²/2 r0 − r2
  g(2) = -1;
  const Eigen::MatrixXd Mx = (Eigen::MatrixXd::Identity(5, 5) + c * g.transpose()) * pascal(5);
  Eigen::VectorXd d(4), h = Eigen::VectorXd::Zero(4);
  d << 3.0 / 8, 1.0, 3.0 / 4, 1.0 / 6;
  h(1) = -1;
  const Eigen::MatrixXd Mw = (Eigen::MatrixXd::Identity(4, 4) + d * h.transpose()) * pascal(4);
  return std::max(Mx.eigenvalues().cwiseAbs().maxCoeff(), Mw.eigenvalues().cwiseAbs().maxCoeff());
}
}  // namespace

TEST_CASE("von Neumann: Gear-5 is weakly unstable, strongly beyond omega dt = 1.106") {
  using G = integrate::gear;
  // The policy's step map against the method's published matrices (round-off: the eigenvalues of
  // two 9×9 maps that agree to ~1e-16 per entry).
  for (double wdt : {0.1, 0.3, 0.5, 0.8, 1.0, 1.1, 1.2})
    CHECK(testing::spectral_radius<G>(wdt) == doctest::Approx(gear_reference_radius(wdt)).epsilon(1e-10));
  // weak growth: ρ − 1 ∝ (ω dt)^6 at small ω dt (the method's local error is O(dt^6) in x for an
  // oscillator whose corrector is not exact): doubling ω dt multiplies ρ − 1 by 2^6
  const double g1 = gear_reference_radius(0.05) - 1, g2 = gear_reference_radius(0.1) - 1;
  CHECK(g1 > 0);
  CHECK(g2 / g1 == doctest::Approx(64).epsilon(0.05));
  const double w = testing::measured_stability_limit<G>();
  CHECK(w > 1.10);
  CHECK(w < 1.12);
  // the library's bound must be at or below the measured one, and not needlessly far below
  const double lib = testing::sheared_sim<G>::stability_limit();
  CHECK(lib <= w);
  CHECK(lib > 0.95 * w);
}

TEST_CASE("a dt above the stability bound is refused unless forced") {
  parallel::set_threads(1);
  using Sim = testing::sheared_sim<integrate::velocity_verlet>;
  Sim s;
  testing::setup_small_shear(s);
  const double omega = std::sqrt(s.contact.kn / 0.5);
  s.dt = 10 * Sim::stability_limit() / omega;
  CHECK_THROWS_WITH_AS(s.initialize(), doctest::Contains("invalid dt"), domain_error);
  CHECK_THROWS_WITH_AS(s.initialize(), doctest::Contains("stability bound omega*dt <= 2"), domain_error);
  s.force_dt = true;
  CHECK_NOTHROW(s.initialize());
  // forced and far too large: the guard stops the run with a library error within a few steps
  bool stopped = false;
  std::string what;
  for (int k = 0; k < 200 && !stopped; ++k) {
    try {
      s.advance();
      s.check_finite();  // every step here: prove that no step ever passes with a NaN
    } catch (const instability_error& e) {
      stopped = true;
      what = e.what();
    }
  }
  CHECK(stopped);
  CHECK(what.find("at step") != std::string::npos);
  CHECK(what.find("particle id") != std::string::npos);
}

TEST_CASE("the bound covers the walls and every particle size, not only particle 0") {
  using floor_box = boundary::orthogonal_box<true, true, false>;
  using Sim = simulation<contact::linear_spring_dashpot, floor_box, integrate::velocity_verlet,
                         features<scene_features{.walls = 1}>>;
  Sim s;
  s.box = floor_box({0, 0, 0}, {6, 6, 6});
  s.contact.kn = 1e5;
  s.parts.add({2, 2, 2}, 0.5, 1.0);
  s.parts.add({4, 4, 2}, 0.25, 0.125);  // a small sphere: m_eff 1/8 of the large pair's, ω sqrt(8) higher
  auto wall_params = s.contact;
  s.walls[0] = {2, 0.0, +1, {}, wall_params};
  const double omega_large = std::sqrt(1e5 / 0.5), omega_small = std::sqrt(1e5 / 0.0625);
  s.dt = 0.9 * 2 / omega_large;  // stable for particle 0's size only
  CHECK_THROWS_WITH_AS(s.initialize(), doctest::Contains("stability bound"), domain_error);
  s.dt = 0.9 * 2 / omega_small;
  CHECK_NOTHROW(s.initialize());
  // a wall 100 times stiffer than the particles: its contact (m_eff = m) sets the bound
  s.walls[0].params.kn = 1e7;
  CHECK_THROWS_WITH_AS(s.initialize(), doctest::Contains("stability bound"), domain_error);
}

TEST_CASE("Hertz: the bound uses the tangent stiffness at the overlap limit; Gear's bound is 1.1") {
  using Sim = simulation<contact::hertz_mindlin, boundary::lees_edwards, integrate::gear>;
  Sim s;
  testing::setup_small_shear(s);
  const double k_tangent = 1.5 * s.contact.kn * std::sqrt(s.overlap_limit);
  s.dt = 1.05 * 1.1 / std::sqrt(k_tangent / 0.5);
  CHECK_THROWS_WITH_AS(s.initialize(), doctest::Contains("gear stability bound omega*dt <= 1.1"), domain_error);
  s.dt = 0.95 * 1.1 / std::sqrt(k_tangent / 0.5);
  CHECK_NOTHROW(s.initialize());
}

TEST_CASE_TEMPLATE("an injected NaN is caught at the step it appears, naming the particle", I, integrate::velocity_verlet,
                   integrate::leapfrog, integrate::gear, integrate::symplectic_euler) {
  parallel::set_threads(1);
  using Sim = testing::sheared_sim<I>;
  Sim s;
  testing::setup_small_shear(s);
  for (int k = 0; k < 37; ++k) s.advance();
  const std::size_t victim = 42;
  const auto id = s.parts.id[victim];
  s.parts.position[victim].y = std::numeric_limits<double>::quiet_NaN();
  // guard_every = 100 would find it only at step 100; the per-step guard finds it at step 38.
  // Its neighbours' forces and velocities are NaN by then too; the causal scan order names it
  // alone — except under Gear, whose corrector moves the neighbours' positions by their (NaN)
  // forces within the same step: then it is among the (≤ 5 listed) ids.
  std::string what;
  try {
    s.advance();
  } catch (const instability_error& e) {
    what = e.what();
  }
  CAPTURE(what);
  CHECK(what.find("non-finite position of particle id") == 0);
  CHECK(what.find("at step 38") != std::string::npos);
  if constexpr (std::is_same_v<I, integrate::gear>) {
    // listed first ("id 186 (" / "id 186, ...") or further down the list (", 186," / ", 186 (")
    const std::string sid = std::to_string(id);
    const bool listed = what.find("id " + sid + " (") != std::string::npos ||
                        what.find("id " + sid + ",") != std::string::npos ||
                        what.find(", " + sid + ",") != std::string::npos ||
                        what.find(", " + sid + " (") != std::string::npos;
    CHECK(listed);
  } else {
    const std::string expected = "particle id " + std::to_string(id) + " (1 particle) at step 38";
    CHECK(what.find(expected) != std::string::npos);
  }
}

TEST_CASE("a NaN velocity (velocity Verlet) is caught one step later, at its particle") {
  parallel::set_threads(1);
  using Sim = testing::sheared_sim<integrate::velocity_verlet>;
  Sim s;
  testing::setup_small_shear(s);
  for (int k = 0; k < 20; ++k) s.advance();
  const auto id = s.parts.id[5];
  s.parts.velocity[5].z = std::numeric_limits<double>::quiet_NaN();
  const std::string expected = "non-finite position of particle id " + std::to_string(id) + " (1 particle) at step 21";
  CHECK_THROWS_WITH_AS(s.advance(), doctest::Contains(expected.c_str()), instability_error);
}

TEST_CASE("a runaway speed is reported as a kinetic-energy explosion with the particle") {
  parallel::set_threads(1);
  using Sim = testing::sheared_sim<integrate::velocity_verlet>;
  Sim s;
  testing::setup_small_shear(s);
  for (int k = 0; k < 10; ++k) s.advance();
  const auto id = s.parts.id[7];
  // finite, but 1e6 × dt ≈ 60 d per step (in a run the overlap guard may fire first: either way
  // the run stops with the particle named)
  s.parts.velocity[7] = {1e6, 0, 0};
  const std::string who = "kinetic energy explosion at step 10 (t = ";
  CHECK_THROWS_WITH_AS(s.check_step(), doctest::Contains(who.c_str()), instability_error);
  const std::string particle = "particle id " + std::to_string(id) + " moves";
  CHECK_THROWS_WITH_AS(s.check_step(), doctest::Contains(particle.c_str()), instability_error);
  CHECK_THROWS_AS(s.advance(), instability_error);
}

TEST_CASE("an overlap beyond overlap_limit stops the run naming step and particle") {
  parallel::set_threads(1);
  using Sim = testing::sheared_sim<integrate::velocity_verlet>;
  Sim s;
  testing::setup_small_shear(s);
  s.initialize();
  s.overlap_limit = 1e-6;  // the packing's residual overlaps (≤ 1e-3) exceed it at once
  CHECK_THROWS_WITH_AS(s.advance(), doctest::Contains("overlap blow-up at step 1"), instability_error);
}
