// Dense random packings: the target solid fraction is met, residual overlaps are below the stated
// bound, and the result is reproducible from the seed.
#include <doctest/doctest.h>

#include <cstring>
#include <utility>

#include "rheodem/boundary/lees_edwards.hpp"
#include "rheodem/boundary/periodic_box.hpp"
#include "rheodem/contact/force_loop.hpp"
#include "rheodem/core/packing.hpp"
#include "rheodem/core/parallel.hpp"
#include "rheodem/simulation.hpp"

using namespace rheodem;

TEST_CASE("packings reach ν within 1e-3 with max δ/d under the bound, reproducibly") {
  const boundary::periodic_box box({0, 0, 0}, {7, 7, 7});
  for (double nu : {0.45, 0.58, 0.62, 0.64}) {
    CAPTURE(nu);
    packing_params p;
    p.solid_fraction = nu;
    p.seed = 17;
    packing_report r;
    const auto a = make_packing(box, p, &r);
    CHECK(r.solid_fraction == doctest::Approx(nu).epsilon(1e-3));
    // the stated bound is 1e-3; at ν = 0.64 (random close packing of monodisperse frictionless
    // spheres, φ_J ≈ 0.64) the minimisation jams first and leaves a few 1e-3 (documented)
    CHECK(r.max_overlap < (nu < 0.63 ? 1e-3 : 1e-2));
    const auto b = make_packing(box, p);
    REQUIRE(a.size() == b.size());
    bool same = true;
    for (std::size_t i = 0; i < a.size(); ++i) same = same && a.position[i] == b.position[i];
    CHECK(same);
  }
  packing_params p;
  p.solid_fraction = 0.7;
  CHECK_THROWS_AS(make_packing(box, p), domain_error);
}

TEST_CASE("a Lees-Edwards box at rest packs the periodic box's particles bit for bit") {
  // The homogeneous shear scene packs in its own boundary type at rest (one neighbour list per TU,
  // not two): at zero strain the sliding images are the periodic ones, the list holds the same
  // pairs in the same order, and the relaxation takes the same steps. Checked on the smallest
  // boxes the scene accepts and on polydisperse, dense and jammed packings.
  // (A box shorter than 2 (d_max + d/4) packs with a thinner skin: the next test.)
  int compared = 0;
  const std::pair<double, double> boxes[] = {{2.6, 0.0}, {3.0, 0.2}, {4.5, 0.0}, {4.5, 0.2}, {6.0, 0.0}, {6.0, 0.2}};
  for (const auto& box : boxes)
    for (double nu : {0.45, 0.62, 0.64}) {
      const double L = box.first, pd = box.second;
      CAPTURE(L);
      CAPTURE(nu);
      CAPTURE(pd);
      packing_params p;
      p.solid_fraction = nu;
      p.polydispersity = pd;
      p.seed = 5;
      packing_report rp, rl;
      const auto a = make_packing(boundary::periodic_box({0, 0, 0}, {L, L, L}), p, &rp);
      const auto b = make_packing(boundary::lees_edwards({0, 0, 0}, {L, L, L}, 0.0), p, &rl);
      REQUIRE(a.size() == b.size());
      CHECK(rp.iterations == rl.iterations);
      CHECK(rp.max_overlap == rl.max_overlap);
      bool same = true;
      for (std::size_t i = 0; i < a.size(); ++i)
        same = same && a.id[i] == b.id[i] && a.radius[i] == b.radius[i] &&
               std::memcmp(&a.position[i], &b.position[i], sizeof(vec3)) == 0;
      CHECK(same);
      ++compared;
    }
  CHECK(compared == 18);
}

TEST_CASE("a Lees-Edwards box shorter than two packing cutoffs packs with a thinner skin") {
  // The shear scene accepts a box of 2 (d + skin): with a thin skin, shorter than the 2.5 d that
  // the packing's own skin (d/4) needs along the sliding rows. It packs all the same, with a skin
  // that fits: the same packing as the periodic box up to the order of its force sums (the
  // rebuilds fall on other steps). In boxes this small neither relaxes below the 1e-3 bound
  // (a few 1e-2 left over: measured alike for both boxes).
  for (double L : {2.1, 2.3}) {
    CAPTURE(L);
    packing_params p;
    p.solid_fraction = 0.6;
    packing_report rl, rp;
    const auto a = make_packing(boundary::lees_edwards({0, 0, 0}, {L, L, L}, 0.0), p, &rl);
    make_packing(boundary::periodic_box({0, 0, 0}, {L, L, L}), p, &rp);
    CHECK(a.size() == rp.n);
    CHECK(rl.solid_fraction == rp.solid_fraction);
    CHECK(rl.max_overlap == doctest::Approx(rp.max_overlap).epsilon(1e-6));
  }
  packing_params p;
  p.solid_fraction = 0.2;
  CHECK_THROWS_AS(make_packing(boundary::lees_edwards({0, 0, 0}, {1.9, 8, 8}, 0.0), p), domain_error);
}

TEST_CASE("polydisperse packings keep the solid fraction") {
  packing_params p;
  p.solid_fraction = 0.6;
  p.polydispersity = 0.2;
  packing_report r;
  make_packing(boundary::periodic_box({0, 0, 0}, {7, 7, 7}), p, &r);
  CHECK(r.solid_fraction == doctest::Approx(0.6).epsilon(1e-3));
  CHECK(r.max_overlap < 1e-3);
}

TEST_CASE("packings in boxes with non-periodic faces stay inside and relax") {
  // faces are hard walls of the relaxation; a regression test for velocities that kept pushing
  // into a face (they grew and spread: max δ/d ≈ 0.9 at ν = 0.55 before the fix)
  const boundary::orthogonal_box<false, false, false> box({0, 0, 0}, {6, 6, 6});
  packing_params p;
  p.solid_fraction = 0.55;
  packing_report r;
  const auto parts = make_packing(box, p, &r);
  CHECK(r.max_overlap < 1e-3);
  for (std::size_t i = 0; i < parts.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      CHECK(parts.position[i][a] >= box.lo[a] + parts.radius[i] - 1e-12);
      CHECK(parts.position[i][a] <= box.hi[a] - parts.radius[i] + 1e-12);
    }
}

TEST_CASE("the packing's overlap forces are the engine's scalar loop's, bit for bit") {
  // The packing relaxes with a loop of its own (core/packing.hpp), not a simulation: it must give
  // the forces the engine's frictionless linear law gives through the scalar force loop, bit for
  // bit, so that packings are what they were. Overlaps made by growing a packing's radii 6 %.
  packing_params pp;
  pp.solid_fraction = 0.6;
  pp.polydispersity = 0.2;
  simulation<contact::scalar_path<contact::linear_frictionless>, boundary::lees_edwards> sim;
  sim.box = boundary::lees_edwards({0, 0, 0}, {6, 6, 6}, 0.0);
  sim.parts = make_packing(sim.box, pp);
  for (auto& a : sim.parts.radius) a *= 1.06;
  sim.contact.kn = 1.0;
  sim.nlist.skin = 0.25;
  sim.rebuild();
  sim.compute_forces<false>();
  REQUIRE(sim.max_overlap > 0.03);  // the contacts are real
  particles p = sim.parts;
  std::vector<vec3> pair_force;
  std::vector<unsigned char> touching;
  const double mo = detail::packing_overlap_forces(p, sim.nlist, sim.box, sim.contact, pair_force, touching);
  CHECK(mo == sim.max_overlap);
  bool same = true;
  for (std::size_t i = 0; i < p.size(); ++i) same = same && std::memcmp(&p.force[i], &sim.parts.force[i], sizeof(vec3)) == 0;
  CHECK(same);
}

TEST_CASE("a packing is the same for every thread count") {
  // The pair forces are computed in parallel (above 2048 particles), each into its own slot, and
  // summed serially in list order: the particles are bit for bit those of one thread. (Before,
  // the engine's per-thread force buffers summed in another order, and the relaxation, chaotic
  // near jamming, turned that round-off into another packing.)
  packing_params pp;
  pp.solid_fraction = 0.62;
  pp.growth_iterations = 1000;  // the test needs the forces' bits, not a relaxed packing
  pp.max_relax_iterations = 200;
  const boundary::lees_edwards box({0, 0, 0}, {16, 16, 16}, 0.0);
  const int threads = parallel::max_threads();
  parallel::set_threads(1);
  packing_report r1, r2;
  const auto a = make_packing(box, pp, &r1);
  parallel::set_threads(2);
  const auto b = make_packing(box, pp, &r2);
  parallel::set_threads(threads);
  REQUIRE(r1.n > 2048);
  CHECK(r1.iterations == r2.iterations);
  CHECK(r1.max_overlap == r2.max_overlap);
  REQUIRE(a.size() == b.size());
  bool same = true;
  for (std::size_t i = 0; i < a.size(); ++i)
    same = same && a.id[i] == b.id[i] && std::memcmp(&a.position[i], &b.position[i], sizeof(vec3)) == 0;
  CHECK(same);
}
