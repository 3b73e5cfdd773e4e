// bench/bench_kernels.cpp — Google Benchmark microbenchmarks of issue #2 and the feature-cost
// ratios of issue #7 §5, on the homogeneous-shear scene at solid fraction ν = 0.6:
//   * the contact-force kernel alone (linear spring–dashpot with friction, Hertz–Mindlin,
//     linear frictionless), N ≈ 3 000 (box 14, 3144 particles) and N ≈ 30 000 (box 15 tiled 2³,
//     30 936 particles);
//   * the neighbour-list build (wrap + sort + bin + list + history carry-over: simulation::rebuild);
//   * one full step (velocity Verlet), and variants that drop a feature: no OP tracking
//     (TrackAge = false), frictionless, and a scene *with* two (untouched) walls and gravity
//     (g = 0) so the cost of those features when present is visible as a ratio.
// Arguments: {box tiling k, threads}. items_per_second = particle-steps per second.
//
//   bench_kernels --benchmark_filter=step --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "bench_common.hpp"

using namespace rheodem;

namespace {

using frictional = contact::linear_spring_dashpot;
using frictionless = contact::linear_frictionless;
using hertz = contact::hertz_mindlin;

scenes::homogeneous_shear_params scene_for(int k) {
  scenes::homogeneous_shear_params p;
  p.nu = 0.6;
  p.box = k == 1 ? 14 : 15;  // 3144 or 8 × 3867 = 30 936 particles
  return p;
}

/// A prepared system (packed, initialised, sheared for 200 steps so the contact network is that
/// of the flow), built once per (type, k) and copied for each benchmark.
template <class Sys>
const Sys& prepared(int k) {
  static std::map<int, std::unique_ptr<Sys>> cache;
  auto& s = cache[k];
  if (!s) {
    s = std::make_unique<Sys>();
    bench::setup_shear(*s, scene_for(k), k == 1 ? 1 : 2);
    if constexpr (Sys::n_walls > 0) {
      // two walls far below/above the particles (never touched): the cost of the wall loop
      for (std::size_t w = 0; w < Sys::n_walls; ++w) {
        s->walls[w].axis = 2;
        s->walls[w].side = w == 0 ? +1 : -1;
        s->walls[w].position = w == 0 ? -100.0 : 1e3;
        s->walls[w].params = s->contact;
      }
    }
    if constexpr (Sys::features_type::gravity) s->gravity.g = {0, 0, 0};
    s->initialize();
    for (int n = 0; n < 200; ++n) s->advance();
  }
  return *s;
}

/// The same counters on every benchmark (the CSV reporter needs one header for all rows).
template <class Sys>
void set_counters(benchmark::State& st, const Sys& s, double rebuilds_per_1000 = 0) {
  st.SetItemsProcessed(int64_t(st.iterations()) * int64_t(s.parts.size()));
  st.counters["N"] = double(s.parts.size());
  st.counters["pairs_listed"] = double(s.nlist.size());
  st.counters["rebuilds_per_1000_steps"] = rebuilds_per_1000;
}

template <class Law, class Features = features<>>
using shear_sys = simulation<Law, boundary::lees_edwards, integrate::velocity_verlet, Features>;

template <class Law>
void BM_pair_forces(benchmark::State& st) {
  parallel::set_threads(static_cast<int>(st.range(1)));
  auto s = prepared<shear_sys<Law>>(static_cast<int>(st.range(0)));
  contact::force_scratch scratch;
  for (auto _ : st) {
    const double mo = contact::pair_forces<false, true, false, Law>(s.parts, s.nlist, s.records, s.samples, s.contact, s.box, s.dt, {},
                                                                  s.parts.force.data(), s.parts.torque.data(), scratch);
    benchmark::DoNotOptimize(mo);
  }
  set_counters(st, s);
}

/// A sampling step's kernel: the same loop writing each touching pair's forces and torques for
/// the stress and order-parameter measurements (a run-time switch inside the batched loop).
template <class Law>
void BM_pair_forces_sampled(benchmark::State& st) {
  parallel::set_threads(static_cast<int>(st.range(1)));
  auto s = prepared<shear_sys<Law>>(static_cast<int>(st.range(0)));
  s.samples.assign(s.nlist.size(), {});
  contact::force_scratch scratch;
  for (auto _ : st) {
    const double mo = contact::pair_forces<true, true, false, Law>(s.parts, s.nlist, s.records, s.samples, s.contact, s.box, s.dt, {},
                                                                 s.parts.force.data(), s.parts.torque.data(), scratch);
    benchmark::DoNotOptimize(mo);
  }
  set_counters(st, s);
}

/// The same kernel with the native copy forced where the CPU would run the AVX2 copy of the
/// batched loop: in a baseline x86-64 build the scalar body (what a CPU without AVX2 runs), so the
/// gain of the run-time dispatch; the 2-lane SSE2 loop with -DRHEODEM_NO_DISPATCH.
template <class Law>
void BM_pair_forces_native(benchmark::State& st) {
  const auto chosen = contact::batched_kernel();
  contact::batched_kernel() = contact::lanes_kernel::native;
  BM_pair_forces<Law>(st);
  contact::batched_kernel() = chosen;
}

/// Locality: the force kernel with the particles in cell order (what every rebuild produces) and
/// in a random order (list rebuilt, history carried over by id). The gap bounds what any better
/// space-filling order (Morton, Hilbert) could still gain over the row-major cell order.
void BM_pair_forces_order(benchmark::State& st) {
  parallel::set_threads(1);
  auto s = prepared<shear_sys<frictional>>(static_cast<int>(st.range(0)));
  if (st.range(1) == 1) {
    const auto table = s.history_table();
    std::vector<std::uint32_t> order(s.parts.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
    const counter_rng rng(99, 1);
    for (std::size_t i = order.size() - 1; i > 0; --i)  // Fisher–Yates
      std::swap(order[i], order[static_cast<std::size_t>(rng.uniform(i) * double(i + 1)) % (i + 1)]);
    s.parts.permute(order);
    s.nlist.build(s.parts, s.box, s.time);
    s.restore_history(table);
  }
  contact::force_scratch scratch;
  for (auto _ : st) {
    const double mo = contact::pair_forces<false, true, false, frictional>(s.parts, s.nlist, s.records, s.samples, s.contact, s.box, s.dt, {},
                                                                         s.parts.force.data(), s.parts.torque.data(), scratch);
    benchmark::DoNotOptimize(mo);
  }
  set_counters(st, s);
}

void BM_neighbour_build(benchmark::State& st) {
  parallel::set_threads(static_cast<int>(st.range(1)));
  auto s = prepared<shear_sys<frictional>>(static_cast<int>(st.range(0)));
  for (auto _ : st) s.rebuild();
  set_counters(st, s);
}

template <class Sys>
void BM_step(benchmark::State& st) {
  parallel::set_threads(static_cast<int>(st.range(1)));
  auto s = prepared<Sys>(static_cast<int>(st.range(0)));
  const std::size_t b0 = s.nlist.builds;
  for (auto _ : st) s.advance();
  set_counters(st, s, 1000.0 * double(s.nlist.builds - b0) / double(st.iterations()));
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int k : {1, 2})
    for (int t : {1, 2}) b->Args({k, t});
  b->ArgNames({"k", "threads"})->Unit(benchmark::kMicrosecond)->UseRealTime();
}

}  // namespace

BENCHMARK(BM_pair_forces<frictional>)->Name("pair_forces/linear")->Apply(sizes);
BENCHMARK(BM_pair_forces<hertz>)->Name("pair_forces/hertz")->Apply(sizes);
BENCHMARK(BM_pair_forces<frictionless>)->Name("pair_forces/frictionless")->Apply(sizes);
BENCHMARK(BM_pair_forces_sampled<frictional>)->Name("pair_forces_sampled/linear")->Apply(sizes);
BENCHMARK(BM_pair_forces_sampled<hertz>)->Name("pair_forces_sampled/hertz")->Apply(sizes);
// The scalar path of the same laws (contact::scalar_path): the gain of the batched SIMD loop.
BENCHMARK(BM_pair_forces<contact::scalar_path<frictional>>)->Name("pair_forces_scalar/linear")->Apply(sizes);
BENCHMARK(BM_pair_forces<contact::scalar_path<hertz>>)->Name("pair_forces_scalar/hertz")->Apply(sizes);
BENCHMARK(BM_pair_forces<contact::scalar_path<frictionless>>)->Name("pair_forces_scalar/frictionless")->Apply(sizes);
BENCHMARK(BM_pair_forces_native<frictional>)->Name("pair_forces_native_lanes/linear")->Apply(sizes);
BENCHMARK(BM_pair_forces_native<hertz>)->Name("pair_forces_native_lanes/hertz")->Apply(sizes);
BENCHMARK(BM_pair_forces_native<frictionless>)->Name("pair_forces_native_lanes/frictionless")->Apply(sizes);
BENCHMARK(BM_pair_forces_order)->Name("pair_forces_order/linear")->ArgNames({"k", "shuffled"})
    ->Args({1, 0})->Args({1, 1})->Args({2, 0})->Args({2, 1})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_neighbour_build)->Name("neighbour_build")->Apply(sizes);
BENCHMARK(BM_step<shear_sys<frictional>>)->Name("step/full")->Apply(sizes);
BENCHMARK(BM_step<shear_sys<frictional, features<scene_features{.track_age = false}>>>)->Name("step/no_age")->Apply(sizes);
BENCHMARK(BM_step<shear_sys<frictionless>>)->Name("step/frictionless")->Apply(sizes);
BENCHMARK(BM_step<shear_sys<frictionless, features<scene_features{.track_age = false}>>>)->Name("step/frictionless_no_age")->Apply(sizes);
BENCHMARK(BM_step<shear_sys<frictional, features<scene_features{.walls = 2, .gravity = true}>>>)->Name("step/walls_gravity")->Apply(sizes);
