// The laws beyond the thesis, each one header of the contract (contact/law.hpp), against theory:
// Hertz–Mindlin with material parameters (Hertz contact time, a speed-independent restitution,
// the no-slip oblique impact of Maw, Barber & Fawcett), JKR cohesion (the branch relations, the
// pull-off force, the contact radius under load, the hysteresis), and rolling resistance (a
// rolling sphere decelerating at (5/7) μ_r g).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "rheodem/boundary/periodic_box.hpp"
#include "rheodem/contact/hertz_mindlin_material.hpp"
#include "rheodem/contact/jkr.hpp"
#include "rheodem/contact/rolling_resistance.hpp"
#include "rheodem/integrate/velocity_verlet.hpp"
#include "rheodem/scenes/binary_collision.hpp"
#include "rheodem/simulation.hpp"

using namespace rheodem;

static_assert(contact::contact_law<contact::hertz_mindlin_material>);
static_assert(contact::contact_law<contact::jkr>);
static_assert(contact::contact_law<contact::with_rolling<contact::linear_spring_dashpot>>);
static_assert(contact::contact_law<contact::with_rolling<contact::hertz_mindlin_material>>);

namespace {

contact::hertz_mindlin_params glass(double e, double mu) {
  // reduced units: E chosen so that a unit-speed impact of unit spheres overlaps δ/d ≈ 1e-3
  return contact::hertz_mindlin_params::from_materials(2e6, 0.3, 2e6, 0.3, e, mu);
}

scenes::binary_collision_params impact(double vn, double vt, double N) {
  scenes::binary_collision_params b;
  b.vn = vn;
  b.vt = vt;
  b.dt_fraction = N;
  return b;
}

/// The no-slip oblique impact of two Hertz–Mindlin spheres, integrated independently (RK4, 20000
/// steps per contact) in the idealised model of Maw, Barber & Fawcett (1976) with the normal
/// fixed: δ̈ = −(4/3)E*√R* δ^{3/2}/m*, v̇_t = −S_t(δ) u_t/m_t, S_t = 8 G* √(R* δ),
/// m_t = m*/(1 + m* a²/I_i + m* a²/I_j) = m*/3.5 for equal solid spheres, and the elastic
/// displacement u̇_t = v_t + (ȧ/a) u_t while the contact unloads (ȧ < 0: the rescaling of
/// Walton/LAMMPS' mindlin_rescale; a = √(R* δ), so ȧ/a = δ̇/(2δ)). Returns β_t.
double mbf_tangential_restitution(const contact::hertz_mindlin_params& p, double R, double meff, double vn, double vt) {
  const double K = 4.0 / 3.0 * p.E_star * std::sqrt(R), mt = meff / 3.5;
  const double tc = contact::contact_time_hertz(K * std::sqrt(4 * R), 4 * R, meff, vn);
  const double h = tc / 20000;
  // state: δ, δ', u, u' (u: tangential displacement of the contact points, u' = v_t)
  auto rhs = [&](const std::array<double, 4>& y) {
    const double d = y[0] > 0 ? y[0] : 0.0;
    const double shrink = (y[1] < 0 && d > 0) ? y[1] / (2 * d) : 0.0;
    return std::array<double, 4>{y[1], -K * d * std::sqrt(d) / meff, y[3] + shrink * y[2],
                                 -8 * p.G_star * std::sqrt(R * d) * y[2] / mt};
  };
  std::array<double, 4> y{0, vn, 0, vt};  // δ, δ̇, u_t, v_t
  for (int k = 0; k < 100000; ++k) {
    auto add = [](const std::array<double, 4>& a, const std::array<double, 4>& b, double s) {
      return std::array<double, 4>{a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2], a[3] + s * b[3]};
    };
    const auto k1 = rhs(y), k2 = rhs(add(y, k1, h / 2)), k3 = rhs(add(y, k2, h / 2)), k4 = rhs(add(y, k3, h));
    std::array<double, 4> yn;
    for (int c = 0; c < 4; ++c) yn[c] = y[c] + h / 6 * (k1[c] + 2 * k2[c] + 2 * k3[c] + k4[c]);
    if (k > 0 && yn[0] <= 0) {
      const double s = y[0] / (y[0] - yn[0]);
      return -(y[3] + s * (yn[3] - y[3])) / vt;
    }
    y = yn;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

TEST_CASE("Hertz-Mindlin material: elastic contact time is Hertz's; the restitution does not depend on the speed") {
  using HM = contact::hertz_mindlin_material;
  // elastic: t_c = 2.94327 δ_max/v of Hertz (law.collision_time at the impact speed), to 0.5 %
  for (double v : {0.5, 2.0}) {
    auto p = glass(1.0, 0.0);
    p.reference_speed = v;
    const auto r = scenes::binary_collision<HM, integrate::velocity_verlet>(impact(v, 0, 100), p);
    CAPTURE(v);
    CHECK(r.contact_time == doctest::Approx(r.contact_time_analytic).epsilon(5e-3));
    CHECK(r.restitution == doctest::Approx(1.0).epsilon(2e-3));
  }
  // Damped (Tsuji's form, damping ∝ sqrt(S_n m*)): the equations are scale free in the speed, so
  // e is the same at every impact speed — to the time-step error (measured below 1e-3 at t_c/200).
  for (double e : {0.5, 0.8}) {
    const auto slow = scenes::binary_collision<HM, integrate::velocity_verlet>(impact(0.2, 0, 200), glass(e, 0.0));
    const auto fast = scenes::binary_collision<HM, integrate::velocity_verlet>(impact(5.0, 0, 200), glass(e, 0.0));
    CAPTURE(e);
    MESSAGE("HM e = " << e << ": measured " << slow.restitution << " (v = 0.2), " << fast.restitution << " (v = 5)");
    CHECK(slow.restitution == doctest::Approx(fast.restitution).epsilon(2e-3));
    // Tsuji's factor 2 sqrt(5/6) calibrates β for the Hertzian spring: the measured restitution is
    // the stated one to the time-step error (0.4994 for 0.5, 0.7998 for 0.8 at t_c/200)
    CHECK(slow.restitution == doctest::Approx(e).epsilon(3e-3));
  }
}

TEST_CASE("Hertz-Mindlin material: a no-slip oblique impact reverses the contact points as Maw, Barber and Fawcett") {
  using HM = contact::hertz_mindlin_material;
  const auto p = glass(1.0, 100.0);  // elastic, always stuck
  const double R = 0.25, meff = 0.5, vn = 1.0, vt = 0.5;
  const double theory = mbf_tangential_restitution(p, R, meff, vn, vt);
  const auto r = scenes::binary_collision<HM, integrate::velocity_verlet>(impact(vn, vt, 400), p);
  MESSAGE("HM beta_t: DEM " << r.tangential_restitution << ", MBF model " << theory);
  // the rotation of the normal during the contact, which the model neglects, is O(δ_max/d) = 1e-3;
  // measured −0.6256 against −0.6235
  CHECK(r.tangential_restitution == doctest::Approx(theory).epsilon(5e-3));
  // S_t/S_n = 2(1 − ν)/(2 − ν) = 0.82 makes the tangential oscillation √(3.5 × 0.82) = 1.7 times
  // faster than the normal one: it goes through most of a period during the contact, and the
  // contact points leave in their original direction of sliding (β_t < 0)
  CHECK(theory < 0);
}

TEST_CASE("JKR: the branch relations of Johnson's theory") {
  const contact::jkr_relations j{1e5, 2.0, 0.25};
  // contact radius from overlap inverts δ(a), to round-off, on the whole loaded branch
  for (double a : {1.01 * j.end_radius(), 2 * j.end_radius(), 0.01, 0.03}) {
    const double d = j.overlap(a);
    CAPTURE(a);
    CHECK(j.contact_radius(d) == doctest::Approx(a).epsilon(1e-10));
  }
  // zero load at a0³ = 9π w R²/(2E*); the branch ends at −δ_c with a_c = (π w R²/(8E*))^{1/3}
  const double a0 = std::cbrt(9 * std::numbers::pi * j.w * j.R * j.R / (2 * j.E));
  CHECK(j.force(a0) == doctest::Approx(0.0).scale(j.pull_off_force()).epsilon(1e-12));
  CHECK(j.overlap(j.end_radius()) == doctest::Approx(-j.separation_distance()).epsilon(1e-12));
  // the largest tensile force on the branch is (3/2) π w R* (at a = (9π w R²/(8E*))^{1/3})
  double worst = 0;
  for (double a = j.end_radius(); a < a0; a += 1e-4 * a0) worst = std::min(worst, j.force(a));
  CHECK(-worst == doctest::Approx(j.pull_off_force()).epsilon(1e-6));
  CHECK(j.pull_off_force() == doctest::Approx(1.5 * std::numbers::pi * 2.0 * 0.25));
}

TEST_CASE("JKR: two spheres that separate pull off at (3/2) pi w R*, and hold beyond touching") {
  contact::jkr_params p;
  p.E_star = 1e5;
  p.w = 0.5;
  p.kt = 0;
  p.mu = 0;
  // fast enough to tear the contact apart again (the adhesion energy is ~ w π a0²)
  const auto r = scenes::binary_collision<contact::jkr, integrate::velocity_verlet>(impact(1.0, 0, 400), p);
  MESSAGE("JKR: pull-off " << r.pull_off_force << " vs " << r.pull_off_force_analytic << ", e = " << r.restitution);
  // The force is a function of δ along the branch, which the spheres traverse past its minimum;
  // the discrete sampling of the minimum costs O((dt/t_c)²) (a step of t_c/400 here).
  CHECK(r.pull_off_force == doctest::Approx(r.pull_off_force_analytic).epsilon(2e-3));
  CHECK(r.pull_off_force_analytic == doctest::Approx(1.5 * std::numbers::pi * 0.5 * 0.25));
  // elastic, but the contact lost energy to the hysteresis: it formed with a snap at δ = 0 and
  // broke at −δ_c
  CHECK(r.restitution < 1);
  CHECK(r.restitution > 0.5);
}

TEST_CASE("JKR: a sphere resting on an adhesive floor has Johnson's contact radius under its weight") {
  using floor_box = boundary::orthogonal_box<true, true, false>;
  simulation<contact::jkr, floor_box, integrate::velocity_verlet, features<scene_features{.walls = 1, .gravity = true, .track_age = false}>> s;
  s.box = floor_box({0, 0, 0}, {4, 4, 4});
  contact::jkr_params p;
  p.E_star = 1e5;
  p.w = 0.05;
  p.gamma_n = 50;  // settle
  s.contact = p;
  s.walls[0] = {2, 0.0, +1, {}, p};
  const double g = 1.0, m = 1.0, a_s = 0.5;
  s.gravity.g = {0, 0, -g};
  s.parts.add({2, 2, a_s}, a_s, m);
  s.dt = s.collision_time() / 100;
  s.initialize();
  for (int k = 0; k < 40000; ++k) s.advance();
  REQUIRE(std::abs(s.parts.velocity[0].z) < 1e-8);
  // Johnson (5.5): a³ = (R/K)[P + 3πwR + sqrt(6πwRP + (3πwR)²)], K = (4/3)E*, R = a (a wall),
  // P = m g the load
  const double R = a_s, K = 4.0 / 3.0 * p.E_star, P = m * g, c = 3 * std::numbers::pi * p.w * R;
  const double a_theory = std::cbrt(R / K * (P + c + std::sqrt(2 * c * P + c * c)));
  const double delta = a_s - s.parts.position[0].z;
  const double a_dem = contact::jkr::relations(p, a_s, contact::wall_radius).contact_radius(delta);
  CHECK(a_dem == doctest::Approx(a_theory).epsilon(1e-6));
  // adhesion makes the contact larger than Hertz's under the same load
  CHECK(a_dem > std::cbrt(R * P / K) * 1.1);
}

TEST_CASE("rolling resistance: a sphere rolling on a floor decelerates at (5/7) mu_r g") {
  using law = contact::with_rolling<contact::linear_spring_dashpot>;
  using floor_box = boundary::orthogonal_box<true, true, false>;
  simulation<law, floor_box, integrate::velocity_verlet, features<scene_features{.walls = 1, .gravity = true, .track_age = false}>> s;
  s.box = floor_box({0, 0, 0}, {6, 6, 6});
  const double kn = 2e5, mu = 0.5, mu_r = 0.05, g = 1.0, v0 = 1.0, a = 0.5, m = 1.0;
  law::params p;
  static_cast<contact::spring_dashpot_params&>(p) = {kn, contact::default_kt(kn),
                                                     contact::gamma_n_from_restitution(0.5, kn, 1.0), 0, mu};
  p.k_roll = 0.1 * kn;  // stiff: the rolling spring reaches the cap within a few steps
  p.gamma_roll = 0;
  p.mu_roll = mu_r;
  s.contact = p;
  s.walls[0] = {2, 0.0, +1, {}, p};
  s.gravity.g = {0, 0, -g};
  // resting at its static overlap, rolling without slip: v = a ω
  s.parts.add({1, 3, a - m * g / kn}, a, m, {v0, 0, 0}, {0, v0 / a, 0});
  s.dt = s.collision_time() / 50;
  s.initialize();
  const double t1 = 0.2, t2 = 0.8;
  double v1 = 0;
  while (s.time < t2) {
    s.advance();
    if (v1 == 0 && s.time >= t1) v1 = s.parts.velocity[0].x;
  }
  const double decel = (v1 - s.parts.velocity[0].x) / (s.time - t1);
  // the rolling torque at its cap μ_r m g a, friction keeping the rolling condition:
  // (7/5) m a dv/dt = −M  →  dv/dt = −(5/7) μ_r g
  CHECK(decel == doctest::Approx(5.0 / 7.0 * mu_r * g).epsilon(0.01));
  // still rolling without slipping: the contact point at rest
  CHECK(std::abs(s.parts.velocity[0].x - a * s.parts.omega[0].y) < 1e-3 * v0);
}

TEST_CASE("rolling resistance: spheres rolling on each other lose spin by the rolling friction's impulse") {
  // Two spheres meet head-on spinning at ±ω0 about z: they roll on each other without sliding
  // (the contact points move together), so only the rolling resistance acts. With the rolling
  // spring at its cap from the first step (k_r R* 2ω0 > μ_r k_n v_n: 0.1 k_n · 1.5 > 0.05 k_n),
  // the torque is μ_r |F_n| R* throughout, and the relative spin changes by
  // 2 R* μ_r J_n / I with J_n = (1 + e) m* v_n (elastic: F_n ≥ 0 at every step, so ∫|F_n| = J_n):
  // spin_restitution = 1 − R* μ_r J_n / (I ω0). Velocity Verlet at t_c/50: 2e-7 (measured;
  // 5e-7, 2e-7, 2e-8, 3e-9 at t_c/25 … t_c/200).
  using law = contact::with_rolling<contact::linear_spring_dashpot>;
  scenes::binary_collision_params in;
  in.e = 1.0;
  in.spin = 3.0;
  law::params c = law::from_stiffness(in.kn, in.e, in.mu, 0.5 * in.m, in.d, in.vn);
  c.k_roll = 0.1 * in.kn;
  c.gamma_roll = 0;
  c.mu_roll = 0.05;
  const auto r = scenes::binary_collision<law, integrate::velocity_verlet>(in, c);
  const double R = 0.25, I = 0.1 * in.m * in.d * in.d, J = 2 * 0.5 * in.m * in.vn;
  CHECK(r.spin_restitution == doctest::Approx(1 - R * c.mu_roll * J / (I * in.spin)).epsilon(1e-6));
  CHECK(r.restitution == doctest::Approx(1.0).epsilon(1e-4));  // a pure torque pair: no normal work
  // without rolling resistance nothing changes the spins
  c.mu_roll = 0;
  CHECK(scenes::binary_collision<law, integrate::velocity_verlet>(in, c).spin_restitution == 1.0);
}

TEST_CASE("rolling resistance: a pure torque pair, and zero without relative rolling") {
  using law = contact::with_rolling<contact::linear_frictionless>;
  law::params p;
  p.kn = 1e4;
  p.k_roll = 1e3;
  p.gamma_roll = 1;
  p.mu_roll = 0.1;
  contact::geometry g{};
  g.n = {1, 0, 0};
  g.delta = 1e-3;
  g.d = 1;
  g.ai = g.aj = 0.5;
  g.meff = 0.5;
  g.wrel = g.wrel_step = {0, 0, 2};  // relative rolling about z
  law::history<double> h{};
  const auto r = law{}.evaluate(p, g, h, 1e-4);
  const vec3 ti = r.total_torque_i(g.n, true), tj = r.total_torque_j(g.n, true);
  CHECK(norm(ti + tj) < 1e-15 * norm(ti));
  CHECK(norm(ti) > 0);
  CHECK(dot(ti, g.wrel) < 0);  // it resists the relative rolling
  // the same contact with the spins equal: nothing rolls, no torque
  g.wrel = g.wrel_step = {};
  law::history<double> h2{};
  const auto r2 = law{}.evaluate(p, g, h2, 1e-4);
  CHECK(norm(r2.total_torque_i(g.n, true)) == 0);
}
