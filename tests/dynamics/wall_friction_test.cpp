// Friction against a flat wall: the gross-sliding oblique impact (impulse ratio μ) and a sphere
// sliding on a floor under gravity until it rolls at 5/7 of its initial speed.
#include <doctest/doctest.h>

#include <cmath>

#include "rheodem/boundary/periodic_box.hpp"
#include "rheodem/boundary/plane_wall.hpp"
#include "rheodem/contact/collision.hpp"
#include "rheodem/integrate/leapfrog.hpp"
#include "rheodem/integrate/velocity_verlet.hpp"
#include "rheodem/simulation.hpp"

using namespace rheodem;

namespace {
using floor_box = boundary::orthogonal_box<true, true, false>;

template <class Sim>
void add_floor(Sim& s, double kn, double e, double mu, double gamma_t = 0) {
  s.walls[0].axis = 2;
  s.walls[0].position = 0;
  s.walls[0].side = +1;
  s.walls[0].params = {kn, contact::default_kt(kn), contact::gamma_n_from_restitution(e, kn, 1.0), gamma_t, mu};
}
}  // namespace

TEST_CASE_TEMPLATE("oblique impact in gross sliding: Δv_t = μ(1+e)v_n and Δω = 5Δv_t/(2a)", Integrator,
                   integrate::velocity_verlet, integrate::leapfrog) {
  // Clipped normal force, so that ∫|F_n| dt equals the normal impulse m(1 + e')v_n exactly
  // (unclipped, the attractive tail adds a few per cent to ∫|F_n| — see the second check).
  using law = contact::spring_dashpot<contact::linear_shape, true, true>;
  simulation<law, floor_box, Integrator, features<scene_features{.walls = 1, .track_age = false}>> s;
  s.box = floor_box({0, 0, 0}, {6, 6, 6});
  const double kn = 2e5, e = 0.7, mu = 0.3, vn = 1.0, vt = 5.0, a = 0.5;
  s.contact = {kn, contact::default_kt(kn), 0, 0, 0};
  add_floor(s, kn, e, mu);
  // gross sliding needs v_t/v_n > (7/2) μ (1+e) = 1.785: here 5
  s.parts.add({3, 3, a + 0.01}, a, 1.0, {vt, 0, -vn});
  s.dt = contact::contact_time_linear(kn, s.walls[0].params.gamma_n, 1.0) / 100;
  s.initialize();
  while (s.time < 0.01 / vn + 0.05) s.advance();
  const vec3 v = s.parts.velocity[0], w = s.parts.omega[0];
  const double e_actual = v.z / vn;
  CHECK(e_actual == doctest::Approx(e).epsilon(0.05));  // clipping changes e a little
  const double dvt = vt - v.x;
  CHECK(dvt == doctest::Approx(mu * (1 + e_actual) * vn).epsilon(1e-3));
  // spin from the same tangential impulse J_t = m Δv_t about the lever a: I Δω = a J_t
  CHECK(w.y == doctest::Approx(a * dvt / (0.4 * a * a)).epsilon(1e-3));
  CHECK(std::abs(v.y) < 1e-12);
}

TEST_CASE("sphere sliding on a frictional floor ends rolling at 5/7 v0 after 2 v0/(7 μ g)") {
  using law = contact::linear_spring_dashpot;
  simulation<law, floor_box, integrate::leapfrog, features<scene_features{.walls = 1, .gravity = true, .track_age = false}>> s;
  s.box = floor_box({0, 0, 0}, {6, 6, 6});
  const double kn = 2e5, mu = 0.4, g = 1.0, v0 = 1.0, a = 0.5, m = 1.0;
  s.contact = {kn, contact::default_kt(kn), 0, 0, 0};
  add_floor(s, kn, 0.3, mu);
  s.gravity.g = {0, 0, -g};
  s.parts.add({3, 3, a - m * g / kn}, a, m, {v0, 0, 0});  // resting at the static overlap
  s.dt = contact::contact_time_linear(kn, s.walls[0].params.gamma_n, 1.0) / 50;
  s.initialize();
  const double t_slide = 2 * v0 / (7 * mu * g);
  double t_stick = -1;
  while (s.time < 2 * t_slide) {
    s.advance();
    const double slip = s.parts.velocity[0].x - a * s.parts.omega[0].y;  // contact-point speed
    if (t_stick < 0 && slip < 1e-3 * v0) t_stick = s.time;
  }
  REQUIRE(t_stick > 0);
  // the sliding time is resolved to the slip threshold 1e-3 v0, i.e. 1e-3 / (7/2 μ g) = 7e-4
  CHECK(t_stick == doctest::Approx(t_slide).epsilon(3e-3));
  // once stuck, the tangential spring holds the contact: rolling without slipping at 5/7 v0
  CHECK(s.parts.velocity[0].x == doctest::Approx(5.0 / 7.0 * v0).epsilon(2e-3));
  CHECK(a * s.parts.omega[0].y == doctest::Approx(5.0 / 7.0 * v0).epsilon(2e-3));
}
