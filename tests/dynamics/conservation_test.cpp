// Conservation laws of the force loop + integrators: linear momentum to round-off in a dense
// periodic box, angular momentum in an isolated cluster (exactly with the contact-point lever,
// within the stated O(δ) bound with A.8's radius lever), and the energy of an elastic
// frictionless gas (bounded, error ∝ dt² for the second-order integrators).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "rheodem/boundary/periodic_box.hpp"
#include "rheodem/contact/collision.hpp"
#include "rheodem/core/packing.hpp"
#include "rheodem/core/rng.hpp"
#include "rheodem/integrate/gear.hpp"
#include "rheodem/integrate/leapfrog.hpp"
#include "rheodem/integrate/velocity_verlet.hpp"
#include "rheodem/simulation.hpp"

using namespace rheodem;

namespace {

template <class Sim>
void random_velocities(Sim& s, double sd, std::uint64_t seed) {
  counter_rng rng(seed);
  vec3 mean{};
  for (std::size_t i = 0; i < s.parts.size(); ++i) {
    const std::uint64_t c = 6 * std::uint64_t(s.parts.id[i]);
    s.parts.velocity[i] = sd * vec3{rng.normal(c), rng.normal(c + 1), rng.normal(c + 2)};
    s.parts.omega[i] = sd * vec3{rng.normal(c + 3), rng.normal(c + 4), rng.normal(c + 5)};
    mean += s.parts.velocity[i];
  }
  mean *= 1.0 / s.parts.size();
  for (auto& v : s.parts.velocity) v -= mean;
}

template <class Sim>
vec3 momentum(const Sim& s) {
  vec3 P{};
  for (std::size_t i = 0; i < s.parts.size(); ++i) P += s.parts.mass[i] * s.parts.velocity[i];
  return P;
}

template <class Sim>
vec3 angular_momentum(const Sim& s) {
  vec3 L{};
  for (std::size_t i = 0; i < s.parts.size(); ++i) {
    L += s.parts.mass[i] * cross(s.parts.position[i], s.parts.velocity[i]);
    L += (1.0 / s.parts.inv_inertia[i]) * s.parts.omega[i];
  }
  return L;
}

template <class Sim>
double total_energy_frictionless(const Sim& s) {
  double E = 0;
  for (std::size_t i = 0; i < s.parts.size(); ++i)
    E += 0.5 * s.parts.mass[i] * norm2(s.parts.velocity[i]) +
         0.5 / s.parts.inv_inertia[i] * norm2(s.parts.omega[i]);
  const auto& nl = s.nlist;
  for (std::size_t i = 0; i < nl.particle_count(); ++i)
    for (auto k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      const auto j = nl.partner[k];
      const vec3 r = s.parts.position[i] - (s.parts.position[j] + s.box.image_shift(nl.image[k]));
      const double delta = s.parts.radius[i] + s.parts.radius[j] - norm(r);
      if (delta > 0) E += 0.5 * s.contact.kn * delta * delta;
    }
  return E;
}

}  // namespace

TEST_CASE("linear momentum is conserved to round-off in a dense periodic box (1000 particles, 1e4 steps)") {
  const double L = std::cbrt(1000 * std::numbers::pi / 6 / 0.6);
  simulation<contact::linear_spring_dashpot, boundary::periodic_box> s;
  s.box = boundary::periodic_box({0, 0, 0}, {L, L, L});
  packing_params pp;
  pp.solid_fraction = 0.6;
  s.parts = make_packing(s.box, pp);
  s.contact = {2e5, contact::default_kt(2e5), contact::gamma_n_from_restitution(0.7, 2e5, 0.5), 0, 0.5};
  s.dt = s.collision_time() / 50;
  random_velocities(s, 1.0, 5);
  s.initialize();
  double scale = 0;  // Σ m|v|: the natural size of momentum round-off
  for (std::size_t i = 0; i < s.parts.size(); ++i) scale += s.parts.mass[i] * norm(s.parts.velocity[i]);
  const vec3 P0 = momentum(s);
  for (int k = 0; k < 10000; ++k) s.advance();
  const vec3 P = momentum(s);
  // Newton's third law holds pair by pair in the loop, so only the rounding of the force sums
  // and kicks remains: 1e4 steps × ~1e-16 relative each.
  CHECK(norm(P - P0) < 1e-12 * scale);
  CHECK(s.nlist.builds > 1);  // the run crossed rebuilds and re-sorts
}

TEST_CASE("angular momentum of an isolated cluster: exact with the contact-point lever") {
  using box_t = boundary::orthogonal_box<false, false, false>;
  auto run = [](auto law_tag, double& change, double& bound, double& scale) {
    using Law = decltype(law_tag);
    simulation<Law, box_t> s;
    s.box = box_t({-12, -12, -12}, {12, 12, 12});
    packing_params pp;
    // a confined packing: the faces exclude centres, so a moderate nominal ν is already dense
    pp.solid_fraction = 0.4;
    s.parts = make_packing(boundary::orthogonal_box<false, false, false>({-3, -3, -3}, {3, 3, 3}), pp);
    s.contact = {2e5, contact::default_kt(2e5), contact::gamma_n_from_restitution(0.8, 2e5, 0.5), 10.0, 0.5};
    s.dt = s.collision_time() / 50;
    random_velocities(s, 0.5, 9);
    s.initialize();
    scale = 0;
    for (std::size_t i = 0; i < s.parts.size(); ++i)
      scale += s.parts.mass[i] * norm(s.parts.position[i]) * norm(s.parts.velocity[i]);
    const vec3 L0 = angular_momentum(s);
    bound = 0;
    for (int k = 0; k < 3000; ++k) {
      s.template advance<true>();
      // Σ δ |F_t| dt over the contacts: the rate bound of the radius-lever violation
      for (std::size_t q = 0; q < s.samples.size(); ++q) {
        const auto& c = s.samples[q];
        if (norm2(c.fn) == 0) continue;
        bound += s.dt * norm(c.ft) * std::max(0.0, 1.0 - norm(c.r));  // δ = d − |r|, unit diameters
      }
    }
    change = norm(angular_momentum(s) - L0);
  };
  double change = 0, bound = 0, scale = 0;
  run(contact::spring_dashpot<contact::linear_shape, true, false, contact::contact_point_lever>{}, change, bound, scale);
  CHECK(change < 1e-12 * scale);
  run(contact::linear_spring_dashpot{}, change, bound, scale);
  // A.8's radius lever: the change is real but within ∫ Σ δ|F_t| dt (triangle inequality)
  CHECK(change <= bound * (1 + 1e-9));
  CHECK(change > 1e3 * 1e-12 * scale);  // and it is not round-off: the documented O(δ) effect
}

TEST_CASE_TEMPLATE("elastic frictionless gas: energy error bounded and ∝ dt²", Integrator,
                   integrate::velocity_verlet, integrate::leapfrog) {
  const double L = 8;
  auto max_energy_error = [&](double fraction) {
    simulation<contact::linear_frictionless, boundary::periodic_box, Integrator, features<scene_features{.track_age = false}>> s;
    s.box = boundary::periodic_box({0, 0, 0}, {L, L, L});
    packing_params pp;
    pp.solid_fraction = 0.3;
    pp.seed = 4;
    s.parts = make_packing(s.box, pp);
    s.contact = {1e4, 0, 0, 0, 0};
    s.dt = s.collision_time() / fraction;
    random_velocities(s, 1.0, 3);
    s.initialize();
    const double E0 = total_energy_frictionless(s);
    double worst = 0;
    const double t_end = 2.0;  // ~ 20 collisions per particle at ν = 0.3, T = 1
    while (s.time < t_end) {
      s.advance();
      worst = std::max(worst, std::abs(total_energy_frictionless(s) - E0) / E0);
    }
    return worst;
  };
  const double e50 = max_energy_error(50), e100 = max_energy_error(100);
  std::printf("%s: max |dE|/E over t = 2: %.3e (t_c/50), %.3e (t_c/100), ratio %.2f\n", Integrator::name, e50,
              e100, e50 / e100);
  CHECK(e50 < 1e-2);  // bounded: no secular drift for these symplectic schemes
  // second order: halving dt divides the energy error by 4 (±25 %: the error is a maximum over
  // collisions of a chaotic gas, whose trajectories differ between the two runs)
  CHECK(e50 / e100 == doctest::Approx(4.0).epsilon(0.25));
}
