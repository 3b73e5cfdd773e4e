// homogeneous_shear — the thesis' homogeneous-shear scene (§4.3): a Lees–Edwards box at
// solid fraction ν sheared at γ̇ = 1 (shear scaling, d = m = 1: stresses are in m γ̇²/d).
//
//   homogeneous_shear --nu NU --mu MU --e E --kstar K --box L --strain S --warmup W --seed N
//       [--contact linear|hertz] [--integrator NAME] [--threads N] [--dt-fraction N]
//       [--sample-every N] [--slabs N] [--profile FILE] [--series FILE] [--vtk FILE] [--dump FILE] [--json]
//       [--vtk-every STEPS] [--contacts FILE.vtp]
//       [--checkpoint FILE --checkpoint-every STEPS] [--resume FILE]
//       [--pressure P [--pressure-relaxation T]] [--oscillate AMPLITUDE:FREQUENCY]
//
// --pressure P: the box height follows the target σ_yy = P (scenes/pressure_control.hpp; --nu is
// then only the initial packing); reports solid_fraction(_err) and inertial_number(_err), which
// every run reports too. --oscillate γ0:ω: oscillatory shear γ(t) = γ0 sin(ω t) (ω the angular
// frequency, in units of the scene's γ̇); --warmup and --strain are then times in 1/γ̇, and the
// run reports strain_amplitude (the largest |γ| seen) and the first-harmonic moduli
// storage_modulus G' = (2/(γ0 T)) ∫ τ sin ωt dt and loss_modulus G'' = (2/(γ0 T)) ∫ τ cos ωt dt
// over the averaging window (whole cycles advised).
//
// --checkpoint writes the complete run state (simulation, contact history, integrator state,
// averages) every STEPS steps and at the end, atomically; --resume continues the run described by
// the other flags from a checkpoint's step. A run to strain S resumed from the final checkpoint of
// the same run to S/2 prints the same JSON as one uninterrupted run to S (wall-clock keys aside).
//
// --vtk FILE writes the final configuration: legacy VTK, or VTK XML PolyData when FILE ends in
// .vtp; --vtk-every STEPS (with --vtk FILE.vtp) also writes FILE_000000.vtp, FILE_000001.vtp, …
// (the number is step / STEPS) every STEPS steps from the start, and the collection FILE.pvd;
// --contacts FILE.vtp writes the final contact network. Writing files never changes the run
// (the JSON is the same with and without them, wall-clock keys aside). docs/output.md.
//
// W strain units are run first (not averaged), then S strain units with a sample every N steps.
// Progress (strain, ETA) goes to stderr at most every 2 s; results to stdout.
//
// Structure: all the run's state lives in shear_run<Law, Integrator> (simulation + sampler +
// averages + the step counters of both phases), and main() is parse → set up → advance the
// phases → report. A checkpoint then only has to save and restore that object.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include "cli.hpp"
#include "integrator_dispatch.hpp"
#include "rheodem/core/parallel.hpp"
#include "rheodem/io/checkpoint.hpp"
#include "rheodem/io/contacts_vtp.hpp"
#include "rheodem/io/csv.hpp"
#include "rheodem/io/json.hpp"
#include "rheodem/io/lammps_dump.hpp"
#include "rheodem/io/measure_json.hpp"
#include "rheodem/io/vtk.hpp"
#include "rheodem/io/vtp.hpp"
#include "rheodem/measure/oscillation.hpp"
#include "rheodem/measure/sampler.hpp"
#include "rheodem/measure/time_average.hpp"
#include "rheodem/run.hpp"
#include "rheodem/scenes/homogeneous_shear.hpp"
#include "rheodem/scenes/pressure_control.hpp"

namespace {

using namespace rheodem;

struct options {
  scenes::homogeneous_shear_params scene;
  double strain = 5, warmup = 2;
  std::uint64_t sample_every = 10;
  std::size_t slabs = 1;
  std::string contact = "linear", integrator = "velocity_verlet";
  std::string profile_file, series_file, vtk_file, dump_file, contacts_file;
  std::uint64_t vtk_every = 0;  // > 0: a .vtp series every that many steps (with --vtk FILE.vtp)
  std::string checkpoint_file, resume_file;
  std::uint64_t checkpoint_every = 0;
  bool json = false;
  double pressure = 0, pressure_relaxation = 1;  // > 0: pressure-controlled
  double amplitude = 0, omega = 0;               // > 0: oscillatory shear
};

/// The protocol of a run, saved with its checkpoints (a resumed run must use the same one).
struct protocol {
  double pressure = 0, pressure_relaxation = 1, amplitude = 0, omega = 0;
};

/// --vtk-every: one .vtp per STEPS steps (FILE_<step/STEPS>.vtp) and the .pvd collection,
/// rewritten with every frame (a run stopped early leaves a valid series).
struct vtp_frames {
  std::string stem;  // FILE without ".vtp"
  std::uint64_t every = 0;
  double t_star = 0;
  io::pvd_series pvd;
  vtp_frames(const std::string& vtk_file, std::uint64_t n, double tstar)
      : stem(vtk_file.substr(0, vtk_file.size() - 4)), every(n), t_star(tstar), pvd(stem + ".pvd") {}
  template <class Sim>
  void operator()(const Sim& s) {
    const std::string file = io::numbered_file(stem, s.step / every);
    io::write_vtp(file, s, {t_star});
    pvd.add(s.time, file);
    pvd.write();
  }
};

template <class Law, class Integrator>
struct shear_run {
  using sim_t = simulation<Law, boundary::lees_edwards, Integrator, features<>>;
  sim_t sim;
  measure::sampler<sim_t> sampler;
  measure::time_average averages;
  packing_report packing;
  scenes::homogeneous_shear_params scene;
  std::uint64_t warmup_steps = 0, production_steps = 0;
  std::uint64_t step0 = 0;      // sim.step at the start of production
  double stepping_seconds = 0;  // wall time of the time-stepping loops (packing excluded)
  protocol proto;
  measure::first_harmonic response;  // oscillatory shear: G', G'' and the strain amplitude

  explicit shear_run(const options& o) {
    scene = o.scene;
    proto = {o.pressure, o.pressure_relaxation, o.amplitude, o.omega};
    if (proto.omega > 0) response = measure::first_harmonic(proto.amplitude, proto.omega);
    if (o.resume_file.empty()) {
      scenes::setup_homogeneous_shear(sim, o.scene, &packing);
      if (proto.omega > 0) sim.box.oscillate(proto.amplitude, proto.omega, sim.dt);
      sim.initialize();
    } else {
      resume(o.resume_file, o.scene);
    }
    measure::sampler_options so;
    so.slabs = o.slabs;
    sampler = measure::sampler<sim_t>(so, sim);  // t* resolved now: reported even with nothing left to run
    const double strain_per_step = o.scene.gdot * sim.dt;
    warmup_steps = static_cast<std::uint64_t>(std::ceil(o.warmup / strain_per_step - 1e-9));
    production_steps = static_cast<std::uint64_t>(std::ceil(o.strain / strain_per_step - 1e-9));
  }
  std::uint64_t total_steps() const noexcept { return warmup_steps + production_steps; }
  bool in_production() const noexcept { return sim.step >= warmup_steps; }

  /// Save the complete state: the simulation plus the averages and the packing report.
  void save(const std::string& file) {
    io::checkpoint_extras x;
    averages.for_each_array([&](const std::string& name, const auto& a) { x.put_array("avg." + name, a); });
    x.put("avg.samples", averages.sample_count());
    x.put("packing", packing);
    x.put("scene", scene);
    x.put("protocol", proto);
    x.put("oscillation.response", response);
    io::save_checkpoint(file, sim, x);
  }
  /// Continue from a checkpoint; the flags must describe the same scene as the checkpoint's.
  void resume(const std::string& file, const scenes::homogeneous_shear_params& flags) {
    io::checkpoint_extras x;
    io::load_checkpoint(file, sim, x);
    const auto saved = x.get<scenes::homogeneous_shear_params>("scene");
    cli::require_resumed_flag("--nu", saved.nu, flags.nu);
    cli::require_resumed_flag("--mu", saved.mu, flags.mu);
    cli::require_resumed_flag("--e", saved.e, flags.e);
    cli::require_resumed_flag("--kstar", saved.kstar, flags.kstar);
    cli::require_resumed_flag("--box", saved.box, flags.box);
    cli::require_resumed_flag("--dt-fraction", saved.dt_fraction, flags.dt_fraction);
    cli::require_resumed_flag("--seed", static_cast<double>(saved.seed), static_cast<double>(flags.seed));
    scene = saved;
    averages.for_each_array([&](const std::string& name, auto& a) {
      a = x.get_array<typename std::decay_t<decltype(a)>::value_type>("avg." + name);
    });
    averages.sample_count() = x.get<std::size_t>("avg.samples");
    packing = x.get<packing_report>("packing");
    const auto saved_protocol = x.get<protocol>("protocol");
    cli::require_resumed_flag("--pressure", saved_protocol.pressure, proto.pressure);
    cli::require_resumed_flag("--pressure-relaxation", saved_protocol.pressure_relaxation, proto.pressure_relaxation);
    cli::require_resumed_flag("--oscillate amplitude", saved_protocol.amplitude, proto.amplitude);
    cli::require_resumed_flag("--oscillate frequency", saved_protocol.omega, proto.omega);
    response = x.get<measure::first_harmonic>("oscillation.response");
  }
  bool pressure_controlled() const noexcept { return proto.pressure > 0; }
  bool oscillating() const noexcept { return proto.omega > 0; }
  /// Height control at every sample (warm-up and production alike).
  void control(const measure::snapshot& snap, std::uint64_t sample_every) {
    if (!pressure_controlled()) return;
    const scenes::pressure_control pc{proto.pressure, proto.pressure_relaxation};
    pc.update(sim, snap.box.stress.total()(1, 1), static_cast<double>(sample_every) * sim.dt);
  }

  /// Run whatever is left of both phases (a resumed run continues from sim.step).
  void advance(std::uint64_t sample_every, const std::string& checkpoint_file = {}, std::uint64_t checkpoint_every = 0,
               vtp_frames* frames = nullptr) {
    const auto start = std::chrono::steady_clock::now();
    const std::uint64_t first = sim.step;
    auto progress = every_seconds(2.0, [&](const sim_t& s) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double done = static_cast<double>(s.step - first), left = static_cast<double>(total_steps() - s.step);
      std::fprintf(stderr, "strain %.3f of %.3f (%s), ETA %.0f s\n", s.box.strain,
                   s.dt * static_cast<double>(total_steps()), s.step < warmup_steps ? "warmup" : "averaging",
                   done > 0 ? el * left / done : 0.0);
    });
    // periodic checkpoints (observers run after the step's samples have been taken)
    auto checkpoint = every(checkpoint_file.empty() ? 0 : checkpoint_every, [&](const sim_t&) { save(checkpoint_file); });
    // the .vtp series: state only (no samples), so the trajectory is the one without it
    auto snapshots = every(frames ? frames->every : 0, [frames](const sim_t& s) { (*frames)(s); });
    if (frames && sim.step < total_steps() && sim.step % frames->every == 0) (*frames)(sim);  // the first frame
    if (sim.step < warmup_steps) {
      if (pressure_controlled()) {  // the height already follows the target during the warm-up
        auto steer = rheodem::sample_every(sample_every, [&](const sim_t& s) { control(sampler(s), sample_every); });
        stepping_seconds += run(sim, warmup_steps - sim.step, steer, progress, checkpoint, snapshots).wall_seconds;
      } else {
        stepping_seconds += run(sim, warmup_steps - sim.step, progress, checkpoint, snapshots).wall_seconds;
      }
    }
    if (sim.step == warmup_steps) step0 = sim.step;
    if (sim.step < total_steps()) {
      auto sample = sample_every_steps(sample_every);
      stepping_seconds += run(sim, total_steps() - sim.step, sample, progress, checkpoint, snapshots).wall_seconds;
    }
    if (!checkpoint_file.empty()) save(checkpoint_file);  // and always at the end
  }

private:
  auto sample_every_steps(std::uint64_t n) {
    return rheodem::sample_every(n, [this, n](const sim_t& s) {
      const measure::snapshot& snap = sampler(s);
      averages.add(snap);
      if (oscillating()) response.add(s.box.clock, measure::shear_stress(snap.box.stress.total()), s.box.strain);
      control(snap, n);
    });
  }
};

template <class Run>
void report(const Run& r, const options& o) {
  const auto& s = r.sim;
  const double n = static_cast<double>(s.parts.size());
  const double pss = n * static_cast<double>(r.total_steps()) / r.stepping_seconds;
  const auto& a = r.averages;
  if (o.json) {
    io::json_writer j(std::cout);
    j.begin_object()
        .value("n_particles", s.parts.size())
        .value("steps", static_cast<long long>(r.total_steps()))
        .value("samples", a.samples())
        .value("nu", o.scene.nu)
        .value("mu", o.scene.mu)
        .value("e", o.scene.e)
        .value("kstar", o.scene.kstar)
        .value("box", o.scene.box)
        .value("strain", o.strain)
        .value("warmup", o.warmup)
        .value("seed", static_cast<long long>(o.scene.seed))
        .value("contact", o.contact)
        .value("integrator", o.integrator)
        .value("threads", parallel::max_threads())
        .value("dt", s.dt)
        .value("t_star", r.sampler.t_star())
        .value("packing_max_overlap", r.packing.max_overlap);
    io::write_measurements(j, a);
    // ν (set by the packing, or measured in a pressure-controlled box) and I = γ̇ d sqrt(ρ_s/σ_yy)
    const auto nu = a.solid_fraction();
    const auto syy = a.stress(measure::part::total)[1];
    const auto I = scenes::inertial_number(o.scene.gdot, 1.0, units::unit_sphere_density, syy.value, syy.error);
    j.value("solid_fraction", nu.value).value("solid_fraction_err", nu.error);
    j.value("inertial_number", I.value).value("inertial_number_err", I.error);
    if (r.pressure_controlled())
      j.value("pressure_target", r.proto.pressure).value("pressure_relaxation", r.proto.pressure_relaxation);
    if (r.oscillating()) {
      j.begin_object("oscillation").value("amplitude", r.proto.amplitude).value("frequency", r.proto.omega).end_object();
      j.value("strain_amplitude", r.response.strain_max);
      j.value("storage_modulus", r.response.storage_modulus()).value("loss_modulus", r.response.loss_modulus());
    }
    io::write_steady_state(j, a);
    j.value("wall_seconds", r.stepping_seconds).value("particle_steps_per_second", pss).end_object();
  } else {
    const auto t = a.stress(measure::part::total);
    std::printf("N = %zu, steps = %llu, dt = %.4g, samples = %zu\n", s.parts.size(),
                static_cast<unsigned long long>(r.total_steps()), s.dt, a.samples());
    auto line = [](const char* name, measure::estimate e) { std::printf("%-22s %.6g +- %.2g\n", name, e.value, e.error); };
    line("sigma_yy", t[1]);
    line("shear stress", a.shear_stress());
    line("pressure", a.pressure());
    line("mu_eff", a.mu_eff());
    line("temperature", a.temperature());
    line("order parameter", a.order_parameter());
    line("coordination", a.coordination());
    std::printf("%-22s %.4g\n", "particle-steps/s", pss);
  }
}

template <class Run>
void write_files(Run& r, const options& o) {
  auto open = [](const std::string& name) {
    std::ofstream f(name);
    if (!f) throw io_error("cannot open '" + name + "' for writing");
    return f;
  };
  if (!o.profile_file.empty()) {
    auto f = open(o.profile_file);
    io::write_profile_csv(f, measure::slabs_of(r.sim.box, 1, o.slabs), r.averages.profile());
  }
  if (!o.series_file.empty()) {
    auto f = open(o.series_file);
    io::write_time_series_csv(f, r.averages);
  }
  if (o.vtk_file.ends_with(".vtp")) io::write_vtp(o.vtk_file, r.sim, {r.sampler.t_star()});  // XML PolyData
  if (!o.contacts_file.empty()) io::write_contacts_vtp(o.contacts_file, r.sim, {r.sampler.t_star(), true});
  const bool legacy_vtk = !o.vtk_file.empty() && !o.vtk_file.ends_with(".vtp");
  if (legacy_vtk || !o.dump_file.empty()) {
    r.sim.refresh_samples();  // current samples for the enduring fractions (the state is untouched)
    r.sampler(r.sim);
    const auto& fr = r.sampler.enduring_fraction();
    if (legacy_vtk) {
      auto f = open(o.vtk_file);
      io::write_vtk(f, r.sim.parts, r.sim.box, r.sim.step, r.sim.time, {{"enduring_fraction", fr}});
    }
    if (!o.dump_file.empty()) {
      auto f = open(o.dump_file);
      io::write_lammps_dump(f, r.sim.parts, r.sim.box, r.sim.step, r.sim.time, {{"enduring_fraction", fr}});
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rheodem;
  cli::parser args(argc, argv,
                   "usage: homogeneous_shear [--nu NU in (0,0.66), default 0.6] [--mu MU >= 0, 0.5] [--e E in (0,1], 0.7] "
                   "[--kstar K > 0, 1e5] [--box L >= 2.6, 14] [--strain S > 0, 5] [--warmup W >= 0, 2] [--seed N, 1] "
                   "[--contact linear|hertz] [--integrator velocity_verlet|leapfrog|gear|symplectic_euler] "
                   "[--threads N, 1] [--dt-fraction N in [2,1e7], 50] [--sample-every N >= 1, 10] [--slabs N, 1] "
                   "[--profile FILE.csv] [--series FILE.csv] [--vtk FILE.vtk|FILE.vtp [--vtk-every STEPS >= 1]] "
                   "[--contacts FILE.vtp] [--dump FILE.dump] [--json] "
                   "[--checkpoint FILE --checkpoint-every STEPS] [--resume FILE] "
                   "[--pressure P > 0 [--pressure-relaxation T > 0, 1]] [--oscillate AMPLITUDE:FREQUENCY]\n"
                   "Lees-Edwards homogeneous shear at shear rate 1 (stresses in m gdot^2/d). Runs W strain units\n"
                   "of warm-up, then averages over S strain units, sampling every N steps. The defaults (the\n"
                   "thesis scene: 3100 particles, k* = 1e5, dt = t_c/50, at nu = 0.6, 7 strain units) take\n"
                   "about a minute on one core. --profile writes slab profiles along y, --series the sampled\n"
                   "time series, --vtk / --dump the final configuration (ParaView / LAMMPS; --vtk FILE.vtp: VTK XML,\n"
                   "with --vtk-every STEPS also FILE_000000.vtp, ... every STEPS steps and FILE.pvd), --contacts\n"
                   "the final contact network (.vtp). Files never change the run (docs/output.md). --checkpoint\n"
                   "saves the whole run every STEPS steps and at the end; --resume FILE continues the run given\n"
                   "by the other flags from that checkpoint (resuming a run to S/2 with --strain S gives the\n"
                   "JSON of an uninterrupted run to S). --pressure P: the box height follows the target normal\n"
                   "stress sigma_yy = P over the relaxation time T (in 1/gdot); --nu is then the initial packing.\n"
                   "--oscillate G0:W: oscillatory shear strain G0 sin(W t), W the angular frequency; --warmup and\n"
                   "--strain are then times. Every run reports solid_fraction and inertial_number.");
  args.flag("--nu").flag("--mu").flag("--e").flag("--kstar").flag("--box").flag("--strain").flag("--warmup")
      .flag("--seed").flag("--contact").flag("--integrator").flag("--threads").flag("--dt-fraction")
      .flag("--sample-every").flag("--slabs").flag("--profile").flag("--series").flag("--vtk").flag("--dump")
      .flag("--vtk-every").flag("--contacts")
      .flag("--checkpoint").flag("--checkpoint-every").flag("--resume").flag("--pressure").flag("--pressure-relaxation")
      .flag("--oscillate").option("--json");
  args.parse();
  options o;
  o.scene.nu = args.get_double("--nu", 0.6, 0.0, 0.66, true, true);
  o.scene.mu = args.get_double("--mu", 0.5, 0.0, 1e3);
  o.scene.e = args.get_double("--e", 0.7, 0.0, 1.0, true, false);
  o.scene.kstar = args.get_double("--kstar", 1e5, 0.0, 1e12, true, false);
  o.scene.box = args.get_double("--box", 14, 2.6, 1e4);
  o.scene.dt_fraction = args.get_double("--dt-fraction", 50, 2.0, 1e7);
  o.scene.seed = static_cast<std::uint64_t>(args.get_int("--seed", 1, 0, 1ll << 62));
  o.strain = args.get_double("--strain", 5, 0.0, 1e6, true, false);
  o.warmup = args.get_double("--warmup", 2, 0.0, 1e6);
  o.sample_every = static_cast<std::uint64_t>(args.get_int("--sample-every", 10, 1, 1ll << 40));
  o.slabs = static_cast<std::size_t>(args.get_int("--slabs", 1, 1, 1 << 16));
  o.contact = args.get_string("--contact", "linear", cli::contact_names);
  o.integrator = args.get_string("--integrator", "velocity_verlet", cli::integrator_names);
  o.profile_file = args.get_string("--profile", "");
  o.series_file = args.get_string("--series", "");
  o.vtk_file = args.get_string("--vtk", "");
  o.dump_file = args.get_string("--dump", "");
  o.vtk_every = static_cast<std::uint64_t>(args.get_int("--vtk-every", 0, 1, 1ll << 40));
  if (o.vtk_every > 0 && !o.vtk_file.ends_with(".vtp")) args.fail("--vtk-every needs --vtk FILE.vtp");
  o.contacts_file = args.get_string("--contacts", "");
  if (args.has("--contacts") && (o.contacts_file.size() <= 4 || !o.contacts_file.ends_with(".vtp")))
    args.fail("--contacts = '" + o.contacts_file + "': must be a FILE.vtp");
  if (args.has("--vtk") && o.vtk_file.size() <= 4 && o.vtk_file.ends_with(".vtp"))
    args.fail("--vtk = '" + o.vtk_file + "': needs a file name before .vtp");
  o.json = args.has("--json");
  o.checkpoint_file = args.get_string("--checkpoint", "");
  o.checkpoint_every = static_cast<std::uint64_t>(args.get_int("--checkpoint-every", 0, 0, 1ll << 40));
  o.resume_file = args.get_string("--resume", "");
  if (o.checkpoint_every > 0 && o.checkpoint_file.empty()) args.fail("--checkpoint-every needs --checkpoint FILE");
  o.pressure = args.get_double("--pressure", 0.0, 0.0, 1e15, true, false);
  if (args.has("--pressure-relaxation") && o.pressure == 0) args.fail("--pressure-relaxation needs --pressure P");
  o.pressure_relaxation = args.get_double("--pressure-relaxation", 1.0, 0.0, 1e9, true, false);
  if (const auto osc = args.get_string("--oscillate", ""); !osc.empty()) {
    const auto colon = osc.find(':');
    double a = -1, w = -1;
    try {
      if (colon != std::string::npos) a = std::stod(osc.substr(0, colon)), w = std::stod(osc.substr(colon + 1));
    } catch (...) {
    }
    if (!(a > 0 && a < 1e6 && w > 0 && w < 1e9))
      args.fail("--oscillate = '" + osc + "': must be AMPLITUDE:FREQUENCY with AMPLITUDE in (0, 1e6) and FREQUENCY in (0, 1e9)");
    if (o.pressure > 0) args.fail("--oscillate and --pressure: choose one protocol");
    o.amplitude = a, o.omega = w;
  }
  // Default one thread: the force loop scales, but on a shared or small machine OpenMP barriers in
  // the per-step particle loops can cost far more than they save (measured: 80x slower with 2
  // threads on a loaded 2-core machine at N = 393). Ask for threads explicitly.
  parallel::set_threads(static_cast<int>(args.get_int("--threads", 1, 1, 4096)));
  try {
    cli::dispatch(o.contact, o.integrator, [&]<class Law, class Integrator>() {
      shear_run<Law, Integrator> r(o);
      std::optional<vtp_frames> frames;
      if (o.vtk_every > 0) frames.emplace(o.vtk_file, o.vtk_every, r.sampler.t_star());
      r.advance(o.sample_every, o.checkpoint_file, o.checkpoint_every, frames ? &*frames : nullptr);
      report(r, o);
      write_files(r, o);
    });
  } catch (const rheodem::error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
