// bench/bench_couette.cpp — one full time step of the Couette slice (thesis §3.2 scene, Table 3.2
// parameters, batch mode at the nominal shear rate 0.14): pair and wall forces, gravity, contact
// ages, neighbour-list checks and rebuilds as they come. items_per_second = particle-steps/s.
// Arg: the box (L_x = gap = fill height, in d); 14 is the thesis' 3348-particle slice.
// The bed is settled to a looser bound than the scene's default (K per particle < 1e-3 instead of
// 1e-5: the bed has collapsed onto the floor, contacts as in the flow) and sheared for 0.2 t0
// before timing, so the timed steps see the flowing contact network.
#include <benchmark/benchmark.h>

#include "rheodem/core/parallel.hpp"
#include "rheodem/scenes/couette_slice.hpp"

namespace {

using namespace rheodem;
using system_t = simulation<contact::linear_spring_dashpot, boundary::couette_box, integrate::velocity_verlet,
                            features<scene_features{.walls = 3, .gravity = true}>>;

void bm_couette_step(benchmark::State& st) {
  parallel::set_threads(1);
  scenes::couette_slice_params p;
  p.length_x = p.gap = p.fill_height = static_cast<double>(st.range(0));
  p.settle_kinetic = 1e-3;
  system_t s;
  auto g = scenes::setup_couette_slice(s, p);
  scenes::settle_couette_slice(s, p);
  scenes::start_shear(s, g, p);
  for (int k = 0; k < 2000; ++k) s.advance();
  for (auto _ : st) {
    s.advance();
    benchmark::DoNotOptimize(s.parts.force.data());
  }
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(s.parts.size()));
  st.counters["particles"] = static_cast<double>(s.parts.size());
  st.counters["neighbour_builds"] = static_cast<double>(s.nlist.builds);
}

}  // namespace

BENCHMARK(bm_couette_step)->Arg(8)->Arg(14)->Unit(benchmark::kMicrosecond);
