// Order parameter limits (4.1) and the solidlike/fluidlike split.
#include <doctest/doctest.h>

#include <cmath>

#include "helpers.hpp"
#include "rheodem/boundary/lees_edwards.hpp"
#include "rheodem/measure/sampler.hpp"
#include "rheodem/measure/time_average.hpp"
#include "rheodem/run.hpp"
#include "rheodem/scenes/homogeneous_shear.hpp"

using namespace rheodem;

static const int single_thread = (parallel::set_threads(1), 0);

// The slab sums, weighted by slab volume, add up to the box sums (½ of each contact per partner).
static void region_sum_check(const measure::snapshot& snap) {
  measure::region_state sum;
  for (const auto& r : snap.slab) {
    auto w = r;
    w.stress *= r.volume / snap.box.volume;
    sum += w;
  }
  CHECK(sum.particles == snap.box.particles);
  CHECK(sum.contacts == doctest::Approx(snap.box.contacts).epsilon(1e-12));
  CHECK(sum.enduring == doctest::Approx(snap.box.enduring).epsilon(1e-12));
  CHECK(sum.solid_volume == doctest::Approx(snap.box.solid_volume).epsilon(1e-12));
  CHECK(sum.kinetic_sum == doctest::Approx(snap.box.kinetic_sum).epsilon(1e-12));
  CHECK(sum.stress.contact(0, 1) == doctest::Approx(snap.box.stress.contact(0, 1)).epsilon(1e-10));
}

TEST_CASE("enduring = stuck AND age > t*") {
  neighbor::contact_record<contact::tangential_history<double>, true> r;
  r.touching = true;
  r.stuck = true;
  r.age = 1.0;
  CHECK(measure::is_enduring(r, 0.5));
  CHECK_FALSE(measure::is_enduring(r, 1.0));  // strictly older than t*
  r.stuck = false;                            // an old sliding contact
  CHECK_FALSE(measure::is_enduring(r, 0.5));
  r.stuck = true;
  r.age = 0.4;                                // stuck but young (a collision)
  CHECK_FALSE(measure::is_enduring(r, 0.5));
  r = {};
  CHECK_FALSE(measure::is_enduring(r, 0.0));  // not touching
}

TEST_CASE("the enduring threshold lies halfway between steps: a whole number of steps is no rounding tie") {
  // t* = 1.1 t_c at dt = t_c/50 is 55 steps, computed in floating point as 55 ± a few ulps; the
  // threshold must be 55.5 dt either way, so that a contact is enduring from step 56 on.
  const double tc = 0.00499921, dt = tc / 50;
  CHECK(measure::enduring_threshold(1.1 * tc, dt) == doctest::Approx(55.5 * dt).epsilon(1e-14));
  CHECK(measure::enduring_threshold(55 * dt * (1 - 1e-15), dt) == doctest::Approx(55.5 * dt).epsilon(1e-14));
  CHECK(measure::enduring_threshold(55 * dt * (1 + 1e-15), dt) == doctest::Approx(55.5 * dt).epsilon(1e-14));
  // between two steps the rule is "strictly longer than t*": 55.3 steps → enduring from 56 on
  CHECK(measure::enduring_threshold(55.3 * dt, dt) == doctest::Approx(55.5 * dt).epsilon(1e-14));
  CHECK(measure::enduring_threshold(55.7 * dt, dt) == doctest::Approx(55.5 * dt).epsilon(1e-14));
  // an age summed step by step compares the same whatever its last bits
  double age = 0;
  for (int k = 0; k < 55; ++k) age += dt;
  neighbor::contact_record<contact::tangential_history<double>, true> r;
  r.touching = r.stuck = true;
  r.age = age;
  CHECK_FALSE(measure::is_enduring(r, measure::enduring_threshold(1.1 * tc, dt)));
  r.age += dt;
  CHECK(measure::is_enduring(r, measure::enduring_threshold(1.1 * tc, dt)));
  CHECK_THROWS_AS(measure::enduring_threshold(1.0, 0.0), domain_error);
}

// A compressed FCC crystal (every nearest-neighbour pair overlaps by 1 %) at rest is in
// equilibrium by symmetry: its 6 N contacts never change, F_t = 0 < μ|F_n| (stuck) and all of
// them age together. So ρ = 0 exactly while age ≤ t* and ρ = 1 exactly afterwards.
TEST_CASE("static compressed frictional crystal: rho jumps from 0 to 1 at t*") {
  using sim_t = simulation<contact::linear_spring_dashpot, boundary::periodic_box>;
  sim_t s;
  test::fcc_lattice(s, 4, 0.99);
  s.contact.kn = 1e4;
  s.contact.kt = contact::default_kt(1e4);
  s.contact.gamma_n = contact::gamma_n_from_restitution(0.7, 1e4, 0.5);
  s.contact.mu = 0.5;
  s.dt = s.collision_time() / 50;
  s.initialize();
  measure::sampler<sim_t> sample;  // t* = 1.1 t_c = 55 dt
  std::vector<std::pair<std::uint64_t, double>> rho;
  run(s, 120, sample_every(1, [&](const sim_t& x) { rho.push_back({x.step, sample(x).box.order_parameter()}); }));
  CHECK(sample.t_star() == doctest::Approx(1.1 * s.collision_time()));
  CHECK(sample.last().box.coordination() == 12);
  // The age after step k is k dt (initialize() evaluates without advancing anything). t* = 1.1 t_c
  // is exactly 55 steps, so the contacts are enduring from step 56 on — decided by the rule of
  // measure::enduring_threshold, not by the last bits of the summed age (which before that rule
  // made it step 55 or 56 depending on d).
  REQUIRE(sample.t_star() / s.dt == doctest::Approx(55.0));
  for (const auto& e : rho) {
    const std::uint64_t step = e.first;  // (no structured binding: clang 14 cannot capture one)
    const double r = e.second;
    CAPTURE(step);
    CHECK(r == (step >= 56 ? 1.0 : 0.0));
  }
}

// The same crystal with every particle spinning fast: all contacts slide (|F_t| = μ|F_n|) for
// much longer than t* (the spin decays over ~ I ω / (12 a μ k_n δ) ≈ 0.3 ≫ t* ≈ 0.024), so old
// contacts are never enduring: ρ = 0.
TEST_CASE("old sliding contacts are not enduring") {
  using sim_t = simulation<contact::linear_spring_dashpot, boundary::periodic_box>;
  sim_t s;
  test::fcc_lattice(s, 4, 0.99);
  for (auto& w : s.parts.omega) w = {0, 0, 100};
  s.contact.kn = 1e4;
  s.contact.kt = contact::default_kt(1e4);
  s.contact.mu = 0.1;
  s.dt = s.collision_time() / 50;
  s.initialize();
  measure::sampler<sim_t> sample;
  run(s, 110);
  s.compute_forces<true>();
  const auto& snap = sample(s);
  REQUIRE(s.records[0].age > sample.t_star());
  CHECK(snap.box.coordination() == 12);
  CHECK(snap.box.order_parameter() == 0);
  CHECK(s.parts.omega[0].z > 50);  // still spinning, so still sliding
}

TEST_CASE("solidlike + fluidlike = total in every slab and component (sheared dense box)") {
  using sim_t = simulation<contact::linear_spring_dashpot, boundary::lees_edwards>;
  sim_t s;
  scenes::homogeneous_shear_params p;
  p.box = 7;
  p.nu = 0.6;
  p.kstar = 1e4;
  p.seed = 5;
  scenes::setup_homogeneous_shear(s, p);
  s.initialize();
  run(s, 3000);  // a strain of ~1 at k* = 1e4: contacts of all ages, stuck and sliding
  measure::sampler_options o;
  o.slabs = 5;
  for (auto rule : {measure::kinetic_split::enduring_fraction, measure::kinetic_split::all_fluidlike}) {
    o.kinetic = rule;
    measure::sampler<sim_t> sample(o);
    measure::time_average avg;
    run(s, 400, sample_every(50, [&](const sim_t& x) {
          const auto& snap = sample(x);
          avg.add(snap);
          std::vector<const measure::region_state*> regions{&snap.box};
          for (const auto& r : snap.slab) regions.push_back(&r);
          region_sum_check(snap);
          for (const auto* r : regions) {
            const auto& st = r->stress;
            const mat3 tot = st.total(), sum = st.solidlike() + st.fluidlike();
            double scale = 0;
            for (int i = 0; i < 3; ++i)
              for (int j = 0; j < 3; ++j) scale = std::max(scale, std::abs(tot(i, j)));
            // each of the three sums adds the same terms in a different grouping: round-off only
            for (int i = 0; i < 3; ++i)
              for (int j = 0; j < 3; ++j) CHECK(std::abs(sum(i, j) - tot(i, j)) <= 1e-12 * scale);
            if (rule == measure::kinetic_split::all_fluidlike) CHECK(st.kinetic_solid == mat3{});
          }
        }));
    const double rho = avg.order_parameter().value;
    CAPTURE(rho);
    CHECK(rho > 0.05);  // both parts are populated: the check above is not vacuous
    CHECK(rho < 0.95);
  }
}
