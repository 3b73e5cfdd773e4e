// bench/compile_time_user.cpp — the "user TU" of bench/compile_time.sh: dem.hpp and one sheared
// scene run with a sampler, the smallest complete use of the engine.
#include <rheodem/dem.hpp>
using namespace rheodem;
int main() {
  simulation<contact::linear_spring_dashpot, boundary::lees_edwards> sim;
  scenes::homogeneous_shear_params p;
  p.nu = 0.58; p.box = 5;
  scenes::setup_homogeneous_shear(sim, p);
  sim.initialize();
  measure::sampler<decltype(sim)> sample;
  measure::time_average avg;
  run(sim, 200, sample_every(20, [&](const auto& s) { avg.add(sample(s)); }));
  return avg.shear_stress().value > 0 ? 0 : 1;
}
