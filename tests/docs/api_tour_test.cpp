// The code shown in docs/api.md, compiled and run so the documentation cannot drift.
#include <doctest/doctest.h>

#include <rheodem/rheodem.hpp>

#include <filesystem>
#include <sstream>

TEST_CASE("docs/api.md tour") {
  using namespace rheodem;
  // [tour]
  // 1. Compose a system from policies: contact law, boundary, integrator, features.
  using sim_t = simulation<contact::linear_spring_dashpot,      // Silbert linear law with friction
                           boundary::lees_edwards,              // homogeneous shear (SLLOD)
                           integrate::velocity_verlet,          // LAMMPS nve/sphere style
                           features<>>;    // no walls/gravity/damping; OP on
  sim_t sim;

  // 2. Set it up: here the thesis' scene (k* = 1e5, e = 0.7, dt = t_c/50) in a small box.
  scenes::homogeneous_shear_params scene;
  scene.nu = 0.58;
  scene.mu = 0.5;
  scene.box = 6;
  scenes::setup_homogeneous_shear(sim, scene);
  sim.initialize();

  // 3. Observe: a sampler measures stress, T, Z, OP (box and slabs) on sampling steps only.
  measure::sampler<sim_t> sample(measure::sampler_options{.axis = 1, .slabs = 3});
  measure::time_average avg;
  run(sim, 2000);  // warm-up, no observers: the bare loop
  run(sim, 2000, sample_every(20, [&](const sim_t& s) { avg.add(sample(s)); }));

  // 4. Read the averages (value ± standard error from blocking).
  const measure::estimate tau = avg.shear_stress(), rho = avg.order_parameter();

  // 5. Closures are pure functions of a flow state: e.g. ROP-KT at the DEM order parameter.
  closure::flow_state state;
  state.nu = scene.nu;
  state.e = scene.e;
  state.grad_u = closure::simple_shear(1.0);
  state.op = rho.value;

  // ROP-KT with T from the steady PTE of homogeneous shear; compression-positive stresses
  const closure::rop::composed model = closure::rop::rop_kt_steady(state);
  const Eigen::Matrix3d sigma = model.total;

  // 6. Checkpoint, and resume into a fresh object: the continuation is bit-identical.
  const auto file = std::filesystem::temp_directory_path() / "api_tour.ckpt";
  io::save_checkpoint(file, sim);
  sim_t again;
  io::load_checkpoint(file, again);
  run(sim, 100);
  run(again, 100);

  // 7. Report as JSON (every mean with its _err).
  std::ostringstream json;
  io::json_writer(json).begin_object().value("shear_stress", tau.value).value("shear_stress_err", tau.error).end_object();
  // [tour]
  CHECK(again.parts.position == sim.parts.position);
  CHECK(-sigma(0, 1) > 0);
  std::filesystem::remove(file);
  CHECK(tau.value > 0);
  CHECK(rho.value >= 0);
  CHECK(rho.value <= 1);
  CHECK(avg.samples() == 100);
  CHECK(json.str().find("shear_stress") != std::string::npos);
}
