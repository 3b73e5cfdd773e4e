// Per-pass step timing (features<{.timing = true}>, core/step_timers.hpp): it counts what it
// should, its passes add up to no more than the time the steps took, and it changes nothing of
// the physics: the same scene without the feature follows the same trajectory to the last bit.
#include <doctest/doctest.h>

#include <cstring>
#include <type_traits>

#include "rheodem/boundary/lees_edwards.hpp"
#include "rheodem/core/step_timers.hpp"
#include "rheodem/scenes/homogeneous_shear.hpp"
#include "rheodem/simulation.hpp"

using namespace rheodem;

namespace {
template <bool Timing>
using shear_sim = simulation<contact::linear_spring_dashpot, boundary::lees_edwards, integrate::velocity_verlet,
                             features<scene_features{.timing = Timing}>>;

template <class Sim>
void set_up(Sim& s) {
  scenes::homogeneous_shear_params p;
  p.nu = 0.6;
  p.box = 6;
  p.kstar = 1e4;
  p.seed = 3;
  scenes::setup_homogeneous_shear(s, p);
}

bool same_bits(const std::vector<vec3>& a, const std::vector<vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(vec3)) == 0;
}
}  // namespace

TEST_CASE("step timers: an empty member without the feature, and no clock read") {
  static_assert(!decltype(shear_sim<false>::timers)::enabled);
  static_assert(std::is_empty_v<decltype(shear_sim<false>::timers)>);
  static_assert(decltype(shear_sim<true>::timers)::enabled);
  static_assert(std::is_base_of_v<step_timers, decltype(shear_sim<true>::timers)>);
}

TEST_CASE("step timers: counts, non-negative passes that add up to at most the elapsed time, same trajectory") {
  shear_sim<true> timed;
  shear_sim<false> plain;
  set_up(timed);
  set_up(plain);
  // initialize() (which advance() would otherwise call first) builds the list outside any step:
  // it is not a pass of advance() and is not timed
  timed.initialize();
  plain.initialize();
  timed.timers.clear();
  const std::size_t builds0 = timed.nlist.builds;
  const int steps = 400;  // at k* = 1e4 and ν = 0.6 the list is rebuilt a few times in 400 steps
  const double t0 = detail::monotonic_seconds();
  for (int k = 0; k < steps; ++k) timed.advance();
  const double elapsed = detail::monotonic_seconds() - t0;
  for (int k = 0; k < steps; ++k) plain.advance();

  const step_timers& t = timed.timers;
  CHECK(t.steps == static_cast<std::uint64_t>(steps));
  CHECK(t.rebuilds == timed.nlist.builds - builds0);
  CHECK(t.rebuilds > 0);  // else the neighbour pass was never exercised
  for (double pass : {t.integrate, t.rebuild_check, t.neighbour, t.force, t.guard}) CHECK(pass >= 0);
  CHECK(t.force > 0);
  CHECK(t.neighbour > 0);
  CHECK(t.total() <= elapsed);
  // every second of the steps is in some pass (the laps are contiguous): only the loop's own
  // overhead outside advance() is missing, far below half of the elapsed time
  CHECK(t.total() > 0.5 * elapsed);

  CHECK(same_bits(timed.parts.position, plain.parts.position));
  CHECK(same_bits(timed.parts.velocity, plain.parts.velocity));
  CHECK(same_bits(timed.parts.omega, plain.parts.omega));

  timed.timers.clear();
  CHECK(timed.timers.total() == 0);
  CHECK(timed.timers.steps == 0);
}
