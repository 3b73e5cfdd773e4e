// Determinism: the same seed gives bit-identical runs; 1, 2, 3 and 4 threads agree to round-off
// (the force loop adds the reactions across its thread blocks after the loop, in thread order, so
// only the order of those sums differs).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "rheodem/core/parallel.hpp"
#include "rheodem/integrate/velocity_verlet.hpp"
#include "reliability/scenes.hpp"

using namespace rheodem;

namespace {
using Sim = testing::sheared_sim<integrate::velocity_verlet>;

/// An 8 d box (≈ 590 particles: enough for the force loop to use 2 threads, n/256 ≥ 2).
/// The packing is built on one thread (the same bits as on any other count: core/packing_test);
/// the time stepping runs on `threads`.
Sim prepared(std::uint64_t seed = 7, double box = 8) {
  parallel::set_threads(1);
  Sim s;
  scenes::homogeneous_shear_params p;
  p.nu = 0.6;
  p.box = box;
  p.kstar = 1e4;
  p.seed = seed;
  p.initial_temperature = 0.1;
  scenes::setup_homogeneous_shear(s, p);
  return s;
}
Sim run(int threads, int steps, std::uint64_t seed = 7, double box = 8) {
  Sim s = prepared(seed, box);
  parallel::set_threads(threads);
  for (int k = 0; k < steps; ++k) s.advance();
  parallel::set_threads(1);
  return s;
}
/// Largest difference of a per-particle field between two runs, matched by particle id (the two
/// runs may sort a particle sitting on a cell boundary differently), positions by the nearest
/// Lees–Edwards image (a particle on the box face may be wrapped in one run and not the other).
double max_difference(const Sim& a, const Sim& b, bool positions) {
  std::vector<std::size_t> where(b.parts.size());
  for (std::size_t i = 0; i < b.parts.size(); ++i) where[b.parts.id[i]] = i;
  const vec3 L = a.box.length();
  double worst = 0;
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    const std::size_t j = where[a.parts.id[i]];
    vec3 d = positions ? a.parts.position[i] - b.parts.position[j] : a.parts.velocity[i] - b.parts.velocity[j];
    if (positions) {
      const double sy = std::round(d.y / L.y);
      d.y -= sy * L.y;
      d.x -= sy * a.box.offset;
      d.x -= L.x * std::round(d.x / L.x);
      d.z -= L.z * std::round(d.z / L.z);
    }
    worst = std::max(worst, norm(d));
  }
  return worst;
}
}  // namespace

TEST_CASE("same seed, same thread count: bit-identical runs") {
  const Sim a = run(1, 300), b = run(1, 300);
  CHECK(testing::same_bits(a.parts.position, b.parts.position));
  CHECK(testing::same_bits(a.parts.velocity, b.parts.velocity));
  CHECK(testing::same_bits(a.parts.omega, b.parts.omega));
  const Sim c = run(1, 300, 8);  // and a different seed really is different
  CHECK_FALSE(testing::same_bits(a.parts.position, c.parts.position));
}

TEST_CASE("1 vs 2 threads agree to round-off") {
#if !defined(_OPENMP)
#if defined(RHEODEM_OPENMP_OFF)
  MESSAGE("not run: configured with RHEODEM_USE_OPENMP=OFF (no threads to compare)");
  return;
#else
  FAIL("built without OpenMP although RHEODEM_USE_OPENMP is ON (the compiler has no OpenMP): the "
       "thread-count independence cannot be tested");
#endif
#endif
  parallel::set_threads(2);
  REQUIRE(parallel::max_threads() >= 2);  // OpenMP is there: two threads must be available
  const Sim a = run(1, 300), b = run(2, 300), c = run(2, 300);
  // 2 threads are themselves reproducible bit for bit
  CHECK(testing::same_bits(b.parts.position, c.parts.position));
  // Round-off of the per-thread force sums (~1e-16 relative) grows by the dense flow's
  // Lyapunov instability; over 300 steps (0.03 strain) it stays far below 1e-9 d (measured 4e-15 d, velocities 5e-13).
  const double dx = max_difference(a, b, true), dv = max_difference(a, b, false);
  MESSAGE("1 vs 2 threads after 300 steps: max |dx| = " << dx << ", max |dv| = " << dv);
  CHECK(dx < 1e-9);
  CHECK(dv < 1e-7);
}

TEST_CASE("3 and 4 threads agree with 1 to round-off, and conserve momentum") {
#if defined(_OPENMP)
  // A 10 d box (≈ 1150 particles, n/256 ≥ 4): with more than two blocks a block receives the
  // deferred reactions of several earlier ones, and passes its own to several later ones.
  const Sim a = run(1, 300, 7, 10);
  for (int threads : {3, 4}) {
    const Sim b = run(threads, 300, 7, 10), c = run(threads, 300, 7, 10);
    CHECK(testing::same_bits(b.parts.position, c.parts.position));
    const double dx = max_difference(a, b, true), dv = max_difference(a, b, false);
    MESSAGE(threads << " threads vs 1 after 300 steps: max |dx| = " << dx << ", max |dv| = " << dv);
    CHECK(dx < 1e-9);  // the bounds of the 2-thread case above, for the same reason
    CHECK(dv < 1e-7);
    // Newton's third law across the blocks: the pair forces sum to zero to round-off
    // (|Σ F| against the sum of |F|, relative 1e-12: a lost or doubled reaction is O(1)).
    vec3 total{};
    double scale = 0;
    for (std::size_t i = 0; i < b.parts.size(); ++i) total += b.parts.force[i], scale += norm(b.parts.force[i]);
    CHECK(norm(total) < 1e-12 * scale);
  }
#endif
}

TEST_CASE("a smaller team than the force loop asks for gives the same bits") {
#if defined(_OPENMP)
  // Stepped from inside a parallel region (nesting off: every inner region gets one thread), the
  // force loop still splits the rows into the blocks of two threads, and its one thread takes
  // both blocks: the same sums in the same order as two threads.
  const Sim two = run(2, 100);
  Sim s = prepared();
  parallel::set_threads(2);
  omp_set_max_active_levels(1);
  int inner_team = 0;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    {
#pragma omp parallel
      inner_team = omp_get_num_threads();
      for (int k = 0; k < 100; ++k) s.advance();
    }
  }
  parallel::set_threads(1);
  REQUIRE(inner_team == 1);
  CHECK(testing::same_bits(two.parts.position, s.parts.position));
  CHECK(testing::same_bits(two.parts.velocity, s.parts.velocity));
#endif
}
