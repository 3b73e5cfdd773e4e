// bench_measure — what measuring costs on the thesis scene (14³ box, ν = 0.62, k* = 1e5, μ = 0.5,
// e = 0.7, linear law, velocity Verlet, γ̇ = 1):
//   BM_step/track_age:0|1      one plain step without / with contact-age tracking (order parameter)
//   BM_sampled/every:1|10|100  steps with per-contact sampling + a full measure::sampler pass and a
//                              time_average sample, every 1, 10 or 100 steps (age tracked)
// Each benchmark iteration is 100 steps; items/s = particle-steps per second. The scenes are built
// once (packing + 2000 warm-up steps, about 0.2 strain) and reused.
//   bench_measure --benchmark_min_time=2 (one thread: OMP_NUM_THREADS=1)
#include <benchmark/benchmark.h>

#include "rheodem/measure/sampler.hpp"
#include "rheodem/measure/time_average.hpp"
#include "rheodem/run.hpp"
#include "rheodem/scenes/homogeneous_shear.hpp"

namespace {

using namespace rheodem;

template <bool TrackAge>
using sim_t = simulation<contact::linear_spring_dashpot, boundary::lees_edwards, integrate::velocity_verlet,
                         features<scene_features{.track_age = TrackAge}>>;

template <bool TrackAge>
sim_t<TrackAge>& scene() {
  static sim_t<TrackAge> s = [] {
    sim_t<TrackAge> x;
    scenes::homogeneous_shear_params p;  // the thesis scene: box 14, ν 0.62, k* 1e5, e 0.7, μ 0.5
    scenes::setup_homogeneous_shear(x, p);
    x.initialize();
    run(x, 2000);
    return x;
  }();
  return s;
}

template <bool TrackAge>
void BM_step(benchmark::State& st) {
  auto& s = scene<TrackAge>();
  for (auto _ : st) run(s, 100);
  st.SetItemsProcessed(st.iterations() * 100 * static_cast<long long>(s.parts.size()));
}

void BM_sampled(benchmark::State& st) {
  auto& s = scene<true>();
  using S = sim_t<true>;
  measure::sampler<S> sample;
  measure::time_average avg;
  auto obs = sample_every(static_cast<std::uint64_t>(st.range(0)), [&](const S& x) { avg.add(sample(x)); });
  for (auto _ : st) run(s, 100, obs);
  st.SetItemsProcessed(st.iterations() * 100 * static_cast<long long>(s.parts.size()));
  st.counters["samples"] = static_cast<double>(avg.samples());
}

}  // namespace

BENCHMARK(BM_step<false>)->Name("BM_step/track_age:0")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_step<true>)->Name("BM_step/track_age:1")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sampled)->ArgName("every")->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond);
