// The batched (SIMD-lane) force loop against the scalar reference loop.
//
// A law's one evaluate template, instantiated for the SIMD lanes, performs the scalar
// instantiation's IEEE operations in the same order, and the batched loop adds forces in the
// scalar loop's order (force_loop.hpp). So unless the compiler contracts a*b+c into FMAs (it may,
// differently in the two paths, once FMA is enabled, e.g. with -march=native), both give the same
// bits; with FMA they differ by round-off. The scalar reference is contact::scalar_path<Law>: the
// same law marked not vectorizable, which sends the force loop down its scalar path.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "rheodem/boundary/lees_edwards.hpp"
#include "rheodem/boundary/periodic_box.hpp"
#include "rheodem/contact/force_loop.hpp"
#include "rheodem/contact/spring_dashpot.hpp"
#include "rheodem/core/rng.hpp"
#include "rheodem/scenes/homogeneous_shear.hpp"
#include "rheodem/simulation.hpp"

using namespace rheodem;

namespace {

template <class Law>
using scalar_only = contact::scalar_path<Law>;

#if defined(__FMA__)
constexpr bool exact_expected = false;  // FMA contraction may differ between the two paths
#else
constexpr bool exact_expected = true;
#endif

/// |a − b| within a relative round-off budget of the scale s (or exact where expected).
[[maybe_unused]] bool same(double a, double b, double s, double rel) {
  if (exact_expected) return a == b;
  return std::abs(a - b) <= rel * std::max(s, 1e-300);
}
[[maybe_unused]] bool same(const vec3& a, const vec3& b, double s, double rel) {
  return same(a.x, b.x, s, rel) && same(a.y, b.y, s, rel) && same(a.z, b.z, s, rel);
}

[[maybe_unused]] double max_norm(const std::vector<vec3>& v) {
  double m = 0;
  for (const auto& x : v) m = std::max(m, norm(x));
  return m;
}

}  // namespace

#if RHEODEM_HAS_LANES
static_assert(contact::law_detail::vectorizable<contact::linear_spring_dashpot>());
static_assert(contact::law_detail::vectorizable<contact::hertz_frictionless>());
static_assert(!contact::law_detail::vectorizable<scalar_only<contact::linear_spring_dashpot>>());
static_assert(contact::contact_law<scalar_only<contact::linear_spring_dashpot>>);
using clipped_linear = contact::spring_dashpot<contact::linear_shape, true, true>;
using contact_point_linear = contact::spring_dashpot<contact::linear_shape, true, false, contact::contact_point_lever>;

/// Each of W lanes of Law's lane form against its scalar form.
template <class Law, int W>
void check_lanes_equal_scalar() {
  CAPTURE(W);
  // Random contacts from gentle to violent, with u_t from zero to far past the Coulomb cone
  // (so both stuck and sliding lanes occur in one batch), an exactly zero tangential force (the
  // scale = 0 branch), and parameter sets with k_t = 0 and μ = 0.
  const counter_rng rng(17, 3);
  std::uint64_t c = 0;
  int stuck_seen = 0, sliding_seen = 0;
  for (int set = 0; set < 3; ++set) {
    contact::spring_dashpot_params prm{2e5, 5.7e4, 140.0, 30.0, 0.5};
    if (set == 1) prm.kt = 0;
    if (set == 2) prm.mu = 0;
    for (int batch = 0; batch < 200; ++batch) {
      contact::geometry g[W];
      typename Law::template history<double> h[W];
      contact::pair_geometry<contact::lanes::basic_real<W>> gl;
      typename Law::template history<contact::lanes::basic_real<W>> hl;
      for (int l = 0; l < W; ++l) {
        vec3 n{rng.normal(c++), rng.normal(c++), rng.normal(c++)};
        n *= 1.0 / norm(n);
        g[l].n = n;
        g[l].delta = 0.05 * rng.uniform(c++);
        g[l].d = 1.0;
        g[l].ai = 0.4 + 0.2 * rng.uniform(c++);  // unequal radii: the levers differ
        g[l].aj = 0.4 + 0.2 * rng.uniform(c++);
        g[l].meff = 0.25 + 0.5 * rng.uniform(c++);
        g[l].vn = 3 * rng.normal(c++);
        vec3 vt{rng.normal(c++), rng.normal(c++), rng.normal(c++)};
        g[l].vt = vt - dot(vt, n) * n;
        // the step's contact-point velocity differs from the damping's (leapfrog, Gear, shear)
        const vec3 vs = vt + 0.1 * vec3{rng.normal(c++), rng.normal(c++), rng.normal(c++)};
        g[l].vt_step = vs - dot(vs, n) * n;
        if constexpr (Law::has_tangential) {
          const double size = std::pow(10.0, -6 + 5 * rng.uniform(c++));
          h[l].ut = size * vec3{rng.normal(c++), rng.normal(c++), rng.normal(c++)};
          if (batch == 0 && l == 0) h[l].ut = {}, g[l].vt = {}, g[l].vt_step = {};  // F_t = 0 exactly
        }
      }
      auto lane = [&](auto get) { return contact::lanes::gather<W>([&](int l) { return get(l); }); };
      gl.n = {lane([&](int l) { return g[l].n.x; }), lane([&](int l) { return g[l].n.y; }),
              lane([&](int l) { return g[l].n.z; })};
      gl.delta = lane([&](int l) { return g[l].delta; });
      gl.d = lane([&](int l) { return g[l].d; });
      gl.ai = lane([&](int l) { return g[l].ai; });
      gl.aj = lane([&](int l) { return g[l].aj; });
      gl.meff = lane([&](int l) { return g[l].meff; });
      gl.vn = lane([&](int l) { return g[l].vn; });
      gl.vt = {lane([&](int l) { return g[l].vt.x; }), lane([&](int l) { return g[l].vt.y; }),
               lane([&](int l) { return g[l].vt.z; })};
      gl.vt_step = {lane([&](int l) { return g[l].vt_step.x; }), lane([&](int l) { return g[l].vt_step.y; }),
                    lane([&](int l) { return g[l].vt_step.z; })};
      if constexpr (Law::has_tangential)
        hl.ut = {lane([&](int l) { return h[l].ut.x; }), lane([&](int l) { return h[l].ut.y; }),
                 lane([&](int l) { return h[l].ut.z; })};
      const double dt = 1e-4;
      const auto out = Law::evaluate(prm, gl, hl, dt);
      for (int l = 0; l < W; ++l) {
        const contact::force_pair ref = Law::evaluate(prm, g[l], h[l], dt);
        // Round-off budget with FMA: a few ulps of the largest term, 1e-13 of |F|.
        const double s = norm(ref.fn) + norm(ref.ft) + 1.0;
        CHECK(same(vec3{out.fn.x[l], out.fn.y[l], out.fn.z[l]}, ref.fn, s, 1e-13));
        CHECK(same(vec3{out.ft.x[l], out.ft.y[l], out.ft.z[l]}, ref.ft, s, 1e-13));
        if constexpr (Law::has_tangential) {
          CHECK(same(vec3{hl.ut.x[l], hl.ut.y[l], hl.ut.z[l]}, h[l].ut, norm(h[l].ut) + 1e-12, 1e-12));
          CHECK(same(out.lever_i[l], ref.lever_i, ref.lever_i, 1e-15));
          CHECK(same(out.lever_j[l], ref.lever_j, ref.lever_j, 1e-15));
          const vec3 ti = ref.total_torque_i(g[l].n, false), tj = ref.total_torque_j(g[l].n, false);
          const auto tli = out.total_torque_i(gl.n, false), tlj = out.total_torque_j(gl.n, false);
          const double ts = norm(ti) + norm(tj) + 1e-300;
          CHECK(same(vec3{tli.x[l], tli.y[l], tli.z[l]}, ti, ts, 1e-13));
          CHECK(same(vec3{tlj.x[l], tlj.y[l], tlj.z[l]}, tj, ts, 1e-13));
          CHECK(bool(out.stuck[l]) == ref.stuck);
          (ref.stuck ? stuck_seen : sliding_seen) += 1;
        }
      }
    }
  }
  if constexpr (Law::has_tangential) {
    CHECK(stuck_seen > 100);  // both branches of the Coulomb test were exercised
    CHECK(sliding_seen > 100);
  }
}

TEST_CASE_TEMPLATE("lanes: each lane of the law equals the scalar law", Law, contact::linear_spring_dashpot,
                   contact::hertz_mindlin, contact::linear_frictionless, contact::hertz_frictionless,
                   clipped_linear, contact_point_linear) {
  // The native width and 4 lanes (the AVX2 copy of the loop in a baseline build; here compiled
  // for this translation unit's target, which checks the lane arithmetic, not the AVX2 code).
  check_lanes_equal_scalar<Law, contact::lanes::width>();
  if constexpr (contact::lanes::width != 4) check_lanes_equal_scalar<Law, 4>();
}

TEST_CASE_TEMPLATE("batched loop: a sheared dense box follows the scalar loop", Law, contact::linear_spring_dashpot,
                   contact::hertz_mindlin, contact::linear_frictionless) {
  // 400 steps of the 6 d box at ν = 0.62 (≈ 260 particles, ≈ 8 t_c), sampling every 7th step, OP
  // ages tracked: trajectories, contact records and the sampled per-contact forces must agree.
  // With FMA the paths differ by round-off that the chaotic dynamics amplifies; 1e-9 relative
  // leaves a factor 10⁶ over the 1e-15 start for the growth over ~8 collision times.
  // Every copy of the loop this build has and this CPU runs (detail/isa.hpp; in a baseline x86-64
  // build "native" is the scalar body, which a CPU without AVX2 runs).
  std::vector<contact::lanes_kernel> kernels{contact::lanes_kernel::native};
  if (contact::has_avx2_kernel && contact::batched_kernel() == contact::lanes_kernel::avx2)
    kernels.push_back(contact::lanes_kernel::avx2);
  const contact::lanes_kernel chosen = contact::batched_kernel();
  for (const auto kernel : kernels) {
    contact::batched_kernel() = kernel;
    CAPTURE(contact::batched_kernel_name());
    scenes::homogeneous_shear_params hp;
    hp.box = 6;
    hp.kstar = 1e5;
    using lanes_sim = simulation<Law, boundary::lees_edwards>;
    using scalar_sim = simulation<scalar_only<Law>, boundary::lees_edwards>;
    lanes_sim a;
    scalar_sim b;
    scenes::setup_homogeneous_shear(a, hp);
    scenes::setup_homogeneous_shear(b, hp);
    REQUIRE(a.parts.size() == b.parts.size());
    for (int s = 1; s <= 400; ++s) {
      if (s % 7 == 0) {
        a.template advance<true>();
        b.template advance<true>();
      } else {
        a.advance();
        b.advance();
      }
    }
    const double L = hp.box, vs = max_norm(a.parts.velocity), ws = max_norm(a.parts.omega);
    bool positions = true, velocities = true, spins = true;
    for (std::size_t i = 0; i < a.parts.size(); ++i) {
      positions = positions && same(a.parts.position[i], b.parts.position[i], L, 1e-9);
      velocities = velocities && same(a.parts.velocity[i], b.parts.velocity[i], vs, 1e-9);
      spins = spins && same(a.parts.omega[i], b.parts.omega[i], ws + 1e-300, 1e-9);
    }
    CHECK(positions);
    CHECK(velocities);
    CHECK(spins);
    // Same list (same rebuild steps), so the records and samples correspond entry by entry.
    REQUIRE(a.nlist.partner == b.nlist.partner);
    REQUIRE(a.records.size() == b.records.size());
    int touching = 0, flags = 0;
    for (std::size_t k = 0; k < a.records.size(); ++k) {
      touching += a.records[k].touching;
      flags += a.records[k].touching != b.records[k].touching || a.records[k].stuck != b.records[k].stuck;
      if constexpr (Law::has_tangential) CHECK(same(a.records[k].ut, b.records[k].ut, 1e-3, 1e-9));
      CHECK(same(a.records[k].age, b.records[k].age, 1.0, 1e-12));
    }
    CHECK(touching > 100);  // a dense box: the comparison covered many live contacts
    CHECK(flags == 0);
    double fscale = 0;
    for (const auto& smp : a.samples) fscale = std::max(fscale, norm(smp.fn));
    bool samples = true;
    for (std::size_t k = 0; k < a.samples.size(); ++k)
      samples = samples && same(a.samples[k].fn, b.samples[k].fn, fscale, 1e-9) &&
                same(a.samples[k].ft, b.samples[k].ft, fscale, 1e-9) && same(a.samples[k].r, b.samples[k].r, L, 1e-9);
    CHECK(samples);
  }
  contact::batched_kernel() = chosen;
}

TEST_CASE("batched loop: one particle touching more pairs than a chunk holds") {
  // A sphere of radius 5 with 300 unit spheres pressed onto its surface (listed from the big one:
  // index 0, half list j > i), so its list overflows the 256-pair chunk and is flushed mid-particle.
  // The forces are then summed in a different order than by the scalar loop: equal to round-off
  // (1e-13 of the largest force), and momentum is still conserved to round-off.
  using law = contact::linear_spring_dashpot;
  simulation<law, boundary::periodic_box> a;
  simulation<scalar_only<law>, boundary::periodic_box> b;
  const double R = 5, a_small = 0.5, L = 32;  // ≥ 3 cutoffs of 2R + skin
  const counter_rng rng(5, 1);
  auto build = [&](auto& s) {
    s.box = boundary::periodic_box({0, 0, 0}, {L, L, L});
    s.contact = {2e5, 5.7e4, 140.0, 0.0, 0.5};
    s.dt = 1e-4;
    s.parts.add({L / 2, L / 2, L / 2}, R, 1000.0, {0.1, 0, 0}, {0, 0.3, 0});
    const int m = 300;
    for (int q = 0; q < m; ++q) {  // Fibonacci sphere: ≈ 1.1 d spacing, small spheres apart
      const double zq = 1 - (2.0 * q + 1) / m, rq = std::sqrt(1 - zq * zq);
      const double phi = q * std::numbers::pi * (3 - std::sqrt(5.0));
      const double rad = R + a_small - 0.02;
      const vec3 x{L / 2 + rad * rq * std::cos(phi), L / 2 + rad * rq * std::sin(phi), L / 2 + rad * zq};
      const std::uint64_t c = 6 * static_cast<std::uint64_t>(q);
      s.parts.add(x, a_small, 1.0, {rng.normal(c), rng.normal(c + 1), rng.normal(c + 2)},
                  {rng.normal(c + 3), rng.normal(c + 4), rng.normal(c + 5)});
    }
    s.initialize();
    for (int k = 0; k < 20; ++k) s.advance();
  };
  build(a);
  build(b);
  // After the spatial sort the big particle may no longer be first; count its touching pairs.
  std::size_t big = 0;
  for (std::size_t i = 0; i < a.parts.size(); ++i)
    if (a.parts.radius[i] > 1) big = i;
  int listed_big = 0;
  for (std::uint32_t k = a.nlist.offsets[big]; k < a.nlist.offsets[big + 1]; ++k) listed_big += a.records[k].touching;
  CAPTURE(listed_big);
  REQUIRE(listed_big > 256);
  const double fmax = max_norm(a.parts.force);
  vec3 total{};
  bool forces = true, torques = true;
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    // compare the forces of the same state: b's state is a's to round-off; the comparison is
    // of one force evaluation on a's exact state
    b.parts.position[i] = a.parts.position[i];
    b.parts.velocity[i] = a.parts.velocity[i];
    b.parts.omega[i] = a.parts.omega[i];
  }
  REQUIRE(a.nlist.partner == b.nlist.partner);
  for (std::size_t k = 0; k < a.records.size(); ++k) b.records[k] = a.records[k];
  auto a_records = a.records;
  a.compute_forces<false>();
  b.compute_forces<false>();
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    forces = forces && std::abs(a.parts.force[i].x - b.parts.force[i].x) <= 1e-13 * fmax &&
             std::abs(a.parts.force[i].y - b.parts.force[i].y) <= 1e-13 * fmax &&
             std::abs(a.parts.force[i].z - b.parts.force[i].z) <= 1e-13 * fmax;
    torques = torques && norm(a.parts.torque[i] - b.parts.torque[i]) <= 1e-13 * fmax * R;
    total += a.parts.force[i];
  }
  CHECK(forces);
  CHECK(torques);
  CHECK(norm(total) <= 1e-12 * fmax * std::sqrt(double(a.parts.size())));
  for (std::size_t k = 0; k < a.records.size(); ++k) {
    CHECK(a.records[k].touching == b.records[k].touching);
    CHECK(a.records[k].stuck == b.records[k].stuck);
  }
  (void)a_records;
}
#endif
