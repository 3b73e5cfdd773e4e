// couette_slice — the walled Couette slice with gravity (thesis §3.2, Fig. 3.2):
//   couette_slice --nu0 NU --mu MU --mu-wall MW --e E --shear-rate G --vz VZ --box L --time T
//                 --seed N [--warmup W] [--json] [--threads N] [--closed] [--kstar K]
//                 [--lammps-data FILE] [--series-interval DT]
//                 [--vtk FILE.vtk|FILE.vtp [--vtk-every STEPS]] [--contacts FILE.vtp]
// Prints wall_shear_stress, wall_normal_stress, stress_ratio, bed_height (each with _err),
// profiles {y, nu, vx, order_parameter}, series {t, wall_shear_stress, wall_normal_stress} (block
// means every DT from the start of the shear, warm-up included: Fig. 3.3), n_particles, steps,
// wall_seconds. Gravity scaling.
// --closed: the closed gap without gravity (thesis Fig. 4.1/B.1: z periodic, ν0 fixed; shear-rate
// scaling, time in 1/G), a two-wall simulation type. --lammps-data writes the settled (or
// compressed) configuration before the walls start, for scripts/lammps_couette.sh.
// --vtk FILE writes the final configuration (legacy VTK, or VTK XML PolyData when FILE ends in
// .vtp); --vtk-every STEPS (with --vtk FILE.vtp) also writes FILE_<shear step / STEPS>.vtp every
// STEPS shear steps from the start of the shear, and FILE.pvd; --contacts FILE.vtp writes the final
// particle–particle contact network. Files never change the run (docs/output.md).
//
// The run is split into a state object (everything a checkpoint must hold: the system, the
// sampler, the step counters) and the loop that advances it, so that --checkpoint/--resume only
// has to write and read `couette_state` and re-enter `run_shear`.
#include <chrono>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "cli.hpp"
#include "rheodem/core/parallel.hpp"
#include "rheodem/io/checkpoint.hpp"
#include "rheodem/io/contacts_vtp.hpp"
#include "rheodem/io/json.hpp"
#include "rheodem/io/lammps_data.hpp"
#include "rheodem/io/vtk.hpp"
#include "rheodem/io/vtp.hpp"
#include "rheodem/scenes/couette_slice.hpp"

namespace {

using namespace rheodem;
using system_t = simulation<contact::linear_spring_dashpot, boundary::couette_box, integrate::velocity_verlet,
                            features<scene_features{.walls = 3, .gravity = true}>>;
// --closed: two y-walls, x and z periodic, no gravity
using closed_system_t = simulation<contact::linear_spring_dashpot, boundary::closed_gap_box,
                                   integrate::velocity_verlet, features<scene_features{.walls = 2}>>;

struct run_plan {
  double time = 40;          // simulated time after settling [t0]
  double warmup = 10;        // the first part of it, not averaged [t0]
  int sample_every = 50;     // steps between samples
  double series_interval = 0.5;  // time per point of the stress-vs-time series [t0]
};

/// The particle and contact files of a run (none changes the trajectory).
struct outputs {
  std::string vtk_file;       // final configuration: .vtp (XML) or legacy VTK
  std::uint64_t vtk_every = 0;  // > 0: FILE_<shear_step / N>.vtp every N shear steps, and FILE.pvd
  std::string contacts_file;  // final contact network (.vtp)
};

/// --vtk-every: one .vtp every N shear steps and the .pvd, rewritten with every frame.
struct vtp_frames {
  std::string stem;
  std::uint64_t every = 0;
  double t_star = 0;
  io::pvd_series pvd;
  vtp_frames(const std::string& vtk_file, std::uint64_t n, double tstar)
      : stem(vtk_file.substr(0, vtk_file.size() - 4)), every(n), t_star(tstar), pvd(stem + ".pvd") {}
  template <class Sim>
  void write(const Sim& s, std::uint64_t shear_step) {
    const std::string file = io::numbered_file(stem, shear_step / every);
    io::write_vtp(file, s, {t_star});
    pvd.add(s.time, file);
    pvd.write();
  }
};

/// Everything that defines the run's progress (the future checkpoint's content).
template <class System>
struct couette_state {
  System sim;
  boundary::couette_slice geometry;
  scenes::couette_sampler sampler;
  scenes::couette_series series;
  scenes::settle_report settle;
  std::uint64_t shear_step = 0;     // steps done since the walls started
  std::uint64_t shear_steps = 0;    // total steps after settling
  std::uint64_t warmup_steps = 0;   // of which not averaged
};

/// Steps per point of the stress-vs-time series (at least one).
std::uint64_t series_block_steps(const run_plan& plan, double dt) {
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(plan.series_interval / dt)));
}

/// Build, settle (or compress the closed gap), optionally write the LAMMPS data file, start shearing.
template <class System>
void prepare(couette_state<System>& st, const scenes::couette_slice_params& p, const run_plan& plan,
             const std::string& lammps_data) {
  packing_report pr;
  st.geometry = scenes::setup_couette_slice(st.sim, p, &pr);
  std::cerr << "packing: " << pr.n << " particles poured from a fill at nu = " << pr.solid_fraction
            << ", max overlap " << pr.max_overlap << '\n';
  if (p.closed) {
    st.settle = scenes::compress_closed_gap(st.sim, st.geometry, p);
    std::cerr << "compressed to nu = " << p.nu0 << " in " << st.settle.time << " (" << st.settle.steps
              << " steps), kinetic energy per particle " << st.settle.kinetic_energy << '\n';
  } else {
    st.settle = scenes::settle_couette_slice(st.sim, p);
    std::cerr << "settled after " << st.settle.time << " t0 (" << st.settle.steps
              << " steps), kinetic energy per particle " << st.settle.kinetic_energy << '\n';
  }
  if (!lammps_data.empty()) {
    std::ofstream os(lammps_data);
    if (!os) throw io_error("--lammps-data: cannot open " + lammps_data);
    io::write_lammps_data(os, st.sim.parts, st.sim.box, "rheodem couette_slice, settled, walls at rest");
  }
  scenes::start_shear(st.sim, st.geometry, p);
  st.sampler = scenes::couette_sampler(st.geometry, p, st.sim.collision_time());
  st.series = scenes::couette_series(st.geometry, p, series_block_steps(plan, st.sim.dt), st.sim.dt);
  st.shear_steps = static_cast<std::uint64_t>(std::llround(plan.time / st.sim.dt));
  st.warmup_steps = static_cast<std::uint64_t>(std::llround(plan.warmup / st.sim.dt));
}

template <class T>
inline constexpr bool is_vector = false;
template <class T>
inline constexpr bool is_vector<std::vector<T>> = true;

/// Write (read) every state field of a measurement object (its static for_each_state) under
/// `prefix`: the sampler and the series go into the checkpoint the same way.
template <class Measurement>
void put_state(io::checkpoint_extras& x, const std::string& prefix, const Measurement& m) {
  Measurement::for_each_state(m, [&](const char* name, const auto& field) {
    if constexpr (is_vector<std::remove_cvref_t<decltype(field)>>) x.put_array(prefix + name, field);
    else x.put(prefix + name, field);
  });
}
template <class Measurement>
void get_state(const io::checkpoint_extras& x, const std::string& prefix, Measurement& m) {
  Measurement::for_each_state(m, [&](const char* name, auto& field) {
    using T = std::remove_cvref_t<decltype(field)>;
    if constexpr (is_vector<T>) field = x.get_array<double>(prefix + name);
    else field = x.get<T>(prefix + name);
  });
}

/// Save the whole run: simulation, geometry, sampler state, counters and the scene parameters.
template <class System>
void save(const std::string& file, const couette_state<System>& st, const scenes::couette_slice_params& p) {
  io::checkpoint_extras x;
  x.put("params", p);
  x.put("geometry", st.geometry);
  x.put("settle", st.settle);
  x.put("shear_step", st.shear_step);
  put_state(x, "sampler.", st.sampler);
  put_state(x, "series.", st.series);
  io::save_checkpoint(file, st.sim, x);
}

/// Continue from a checkpoint written by save(); the flags must describe the same scene.
template <class System>
void resume(const std::string& file, couette_state<System>& st, const scenes::couette_slice_params& p, const run_plan& plan) {
  io::checkpoint_extras x;
  io::load_checkpoint(file, st.sim, x);
  const auto saved = x.get<scenes::couette_slice_params>("params");
  cli::require_resumed_flag("--nu0", saved.nu0, p.nu0);
  cli::require_resumed_flag("--mu", saved.mu, p.mu);
  cli::require_resumed_flag("--mu-wall", saved.mu_wall, p.mu_wall);
  cli::require_resumed_flag("--e", saved.e, p.e);
  cli::require_resumed_flag("--kn", saved.kn, p.kn);
  cli::require_resumed_flag("--shear-rate", saved.shear_rate, p.shear_rate);
  cli::require_resumed_flag("--vz", saved.vz, p.vz);
  cli::require_resumed_flag("--box", saved.length_x, p.length_x);
  cli::require_resumed_flag("--dt-fraction", saved.dt_fraction, p.dt_fraction);
  cli::require_resumed_flag("--seed", static_cast<double>(saved.seed), static_cast<double>(p.seed));
  cli::require_resumed_flag("--closed", saved.closed ? 1.0 : 0.0, p.closed ? 1.0 : 0.0);
  st.geometry = x.get<boundary::couette_slice>("geometry");
  st.settle = x.get<scenes::settle_report>("settle");
  st.shear_step = x.get<std::uint64_t>("shear_step");
  get_state(x, "sampler.", st.sampler);
  get_state(x, "series.", st.series);
  cli::require_resumed_flag("--series-interval", static_cast<double>(st.series.block_steps) * st.sim.dt,
                            static_cast<double>(series_block_steps(plan, st.sim.dt)) * st.sim.dt);
  st.shear_steps = static_cast<std::uint64_t>(std::llround(plan.time / st.sim.dt));
  st.warmup_steps = static_cast<std::uint64_t>(std::llround(plan.warmup / st.sim.dt));
}

/// Advance to the end of the run; resumable from any shear_step.
template <class System>
void run_shear(couette_state<System>& st, const run_plan& plan, const scenes::couette_slice_params& p,
               const std::string& checkpoint_file, std::uint64_t checkpoint_every, vtp_frames* frames = nullptr) {
  const std::uint64_t report_every = std::max<std::uint64_t>(1, st.shear_steps / 20);
  if (frames && st.shear_step < st.shear_steps && st.shear_step % frames->every == 0) frames->write(st.sim, st.shear_step);
  while (st.shear_step < st.shear_steps) {
    st.sim.advance();
    ++st.shear_step;
    st.series.accumulate(st.sim);
    if (st.shear_step > st.warmup_steps) {
      st.sampler.accumulate(st.sim);
      if ((st.shear_step - st.warmup_steps) % static_cast<std::uint64_t>(plan.sample_every) == 0)
        st.sampler.sample(st.sim);
    }
    if (st.shear_step % report_every == 0)
      std::cerr << "t = " << static_cast<double>(st.shear_step) * st.sim.dt << " / " << plan.time
                << "  max overlap " << st.sim.max_overlap << '\n';
    if (checkpoint_every > 0 && !checkpoint_file.empty() && st.shear_step % checkpoint_every == 0)
      save(checkpoint_file, st, p);
    if (frames && st.shear_step % frames->every == 0) frames->write(st.sim, st.shear_step);
  }
  if (!checkpoint_file.empty()) save(checkpoint_file, st, p);  // and always at the end
}

/// The final particle and contact files (after the report: the run is over).
template <class System>
void write_outputs(couette_state<System>& st, const outputs& out) {
  const double t_star = st.sampler.t_star;
  if (out.vtk_file.ends_with(".vtp")) {
    io::write_vtp(out.vtk_file, st.sim, {t_star});
  } else if (!out.vtk_file.empty()) {
    std::vector<std::uint32_t> count;
    std::vector<double> fraction;
    io::particle_contact_counts(st.sim, t_star, count, fraction);
    std::ofstream os(out.vtk_file);
    if (!os) throw io_error("--vtk: cannot open '" + out.vtk_file + "' for writing");
    io::write_vtk(os, st.sim.parts, st.sim.box, st.sim.step, st.sim.time, {{"enduring_fraction", fraction}});
    os.close();
    if (!os) throw io_error("--vtk: writing '" + out.vtk_file + "' failed");
  }
  if (!out.contacts_file.empty()) io::write_contacts_vtp(out.contacts_file, st.sim, {t_star, true});
}

void write_measured(io::json_writer& j, const char* key, const std::string& err_key, const measure::estimate& m) {
  j.value(key, m.value).value(err_key, m.error);
}

/// One run of either system type (open-top slice or closed gap): build or resume, shear, report.
template <class System>
void run(const scenes::couette_slice_params& p, const run_plan& plan, const std::string& checkpoint_file,
         std::uint64_t checkpoint_every, const std::string& resume_file, const std::string& lammps_data, bool json,
         const outputs& out) {
  couette_state<System> st;
  if (resume_file.empty()) prepare(st, p, plan, lammps_data);
  else resume(resume_file, st, p, plan);
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<vtp_frames> frames;
  if (out.vtk_every > 0) frames.emplace(out.vtk_file, out.vtk_every, st.sampler.t_star);
  run_shear(st, plan, p, checkpoint_file, checkpoint_every, frames ? &*frames : nullptr);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto r = st.sampler.results();
  const std::size_t n = st.sim.parts.size();
  if (json) {
    io::json_writer j(std::cout);
    j.begin_object();
    write_measured(j, "wall_shear_stress", "wall_shear_stress_err", r.wall_shear_stress);
    write_measured(j, "wall_normal_stress", "wall_normal_stress_err", r.wall_normal_stress);
    write_measured(j, "stress_ratio", "stress_ratio_err", r.stress_ratio);
    write_measured(j, "bed_height", "bed_height_err", r.bed_height);
    write_measured(j, "bed_top", "bed_top_err", r.bed_top);
    write_measured(j, "fixed_wall_shear_stress", "fixed_wall_shear_stress_err", r.fixed_wall_shear_stress);
    write_measured(j, "fixed_wall_normal_stress", "fixed_wall_normal_stress_err", r.fixed_wall_normal_stress);
    write_measured(j, "order_parameter", "order_parameter_err", r.order_parameter);
    j.begin_object("profiles").array("y", r.y).array("nu", r.nu).array("vx", r.vx)
        .array("order_parameter", r.op).end_object();
    j.begin_object("series").array("t", st.series.time).array("wall_shear_stress", st.series.shear)
        .array("wall_normal_stress", st.series.normal).end_object();
    j.value("n_particles", n)
        .value("steps", static_cast<long long>(st.shear_step))
        .value("settle_steps", static_cast<long long>(st.settle.steps))
        .value("samples", r.samples)
        .value("dt", st.sim.dt)
        .value("moving_wall_speed", st.geometry.vx)
        .value("wall_seconds", seconds)
        .value("particle_steps_per_second", static_cast<double>(n) * static_cast<double>(st.shear_step) / seconds);
    // the contact parameters as used (scripts/lammps_couette.sh writes the LAMMPS scene from them)
    const auto contact_object = [&j](const char* key, const contact::spring_dashpot_params& c) {
      j.begin_object(key).value("kn", c.kn).value("kt", c.kt).value("gamma_n", c.gamma_n)
          .value("gamma_t", c.gamma_t).value("mu", c.mu).end_object();
    };
    contact_object("contact", st.sim.contact);
    contact_object("wall_contact", st.sim.walls[boundary::couette_slice::moving_wall].params);
    if constexpr (System::n_walls == boundary::couette_slice::wall_count)
      contact_object("floor_contact", st.sim.walls[boundary::couette_slice::floor_wall].params);
    j.value("skin", st.sim.nlist.skin).value("length_x", st.geometry.length_x).value("gap", st.geometry.gap)
        .end_object();
  } else {
    std::cout << "particles " << n << ", steps " << st.shear_step << ", " << seconds << " s\n"
              << "wall shear stress " << r.wall_shear_stress.value << " +- " << r.wall_shear_stress.error << '\n'
              << "wall normal stress " << r.wall_normal_stress.value << " +- " << r.wall_normal_stress.error << '\n'
              << "stress ratio " << r.stress_ratio.value << " +- " << r.stress_ratio.error << '\n'
              << "bed height " << r.bed_height.value << " +- " << r.bed_height.error << '\n'
              << "y nu vx op\n";
    for (std::size_t b = 0; b < r.y.size(); ++b)
      std::cout << r.y[b] << ' ' << r.nu[b] << ' ' << r.vx[b] << ' ' << r.op[b] << '\n';
  }
  std::cout.flush();
  write_outputs(st, out);
}

}  // namespace

int main(int argc, char** argv) {
  cli::parser args(argc, argv,
                   "usage: couette_slice [--nu0 NU in (0,0.66)] [--mu MU >= 0] [--mu-wall MW >= 0] [--e E in (0,1]]\n"
                   "         [--shear-rate G >= 0] [--vz VZ] [--box L >= 5] [--time T > 0] [--warmup W >= 0]\n"
                   "         [--seed N] [--kn K > 0] [--kstar K > 0] [--dt-fraction N >= 2] [--threads N >= 1] [--json]\n"
                   "         [--closed] [--lammps-data FILE] [--series-interval DT > 0]\n"
                   "         [--checkpoint FILE [--checkpoint-every STEPS]] [--resume FILE]\n"
                   "         [--vtk FILE.vtk|FILE.vtp [--vtk-every STEPS >= 1]] [--contacts FILE.vtp]\n"
                   "Walled Couette slice under gravity (thesis section 3.2, Fig. 3.2), gravity scaling d = m = g = 1.\n"
                   "  --nu0        initial solid fraction of the L x L x L fill (default 0.64)\n"
                   "  --mu         particle friction (0.19)     --mu-wall  wall and floor friction (1.0)\n"
                   "  --e          restitution (0.9; gamma_n of particles and walls from it)\n"
                   "  --kn         particle and wall k_n in m g/d (2e5)\n"
                   "  --kstar      k* = k_n/(rho d^3 G^2): sets k_n = k* (6/pi) G^2 instead of --kn\n"
                   "  --closed     closed gap without gravity (thesis Fig. 4.1): z periodic (L_z = L), nu0 fixed,\n"
                   "               compressed frictionless to nu0 before the shear; time in units of 1/G if G = 1\n"
                   "  --lammps-data FILE  write the settled configuration (LAMMPS data file) before the walls start\n"
                   "  --vtk FILE   the final configuration for ParaView: legacy VTK, or VTK XML if FILE ends in .vtp\n"
                   "  --vtk-every STEPS  with --vtk FILE.vtp: also FILE_000000.vtp, ... every STEPS shear steps, and FILE.pvd\n"
                   "  --contacts FILE.vtp  the final contact network (one line per contact; docs/output.md)\n"
                   "  --shear-rate nominal G; the y = 0 wall moves at v_x = G L (0.14, Fig. 3.6c)\n"
                   "  --vz         z-speed of both y-walls; 0 = batch mode (0; the thesis' 0.1 mm/s is 0.0032)\n"
                   "  --box        L_x = gap L = fill height H0, in d (default 8; the thesis uses 14: 3348 particles)\n"
                   "  --time       simulated time after settling, t0 (40; the thesis runs to G t = 500)\n"
                   "  --warmup     first part of --time not averaged (default T/4)\n"
                   "  --series-interval  time per point of the JSON's stress-vs-time series, from the\n"
                   "               start of the shear, warm-up included (0.5 t0)\n"
                   "  --seed       packing seed (1)   --dt-fraction  dt = t_c/N (50: dt = 1e-4, Table 3.2)\n"
                   "  --threads    OpenMP threads (1)  --json  one JSON object on stdout\n"
                   "  --checkpoint FILE --checkpoint-every STEPS  save the run every STEPS shear steps and at the end\n"
                   "  --resume FILE  continue the run given by the other flags from a checkpoint (give --warmup\n"
                   "               explicitly: its default T/4 depends on --time)");
  args.flag("--nu0").flag("--mu").flag("--mu-wall").flag("--e").flag("--shear-rate").flag("--vz").flag("--box")
      .flag("--time").flag("--warmup").flag("--seed").flag("--kn").flag("--dt-fraction").flag("--threads")
      .flag("--checkpoint").flag("--checkpoint-every").flag("--resume").flag("--kstar")
      .flag("--lammps-data").flag("--series-interval").flag("--vtk").flag("--vtk-every").flag("--contacts")
      .option("--json").option("--closed");
  args.parse();
  scenes::couette_slice_params p;
  p.nu0 = args.get_double("--nu0", 0.64, 0.0, 0.66, true, true);
  p.mu = args.get_double("--mu", 0.19, 0.0, 1e3);
  p.mu_wall = args.get_double("--mu-wall", 1.0, 0.0, 1e3);
  p.e = args.get_double("--e", 0.9, 0.0, 1.0, true, false);
  p.kn = args.get_double("--kn", 2e5, 0.0, 1e12, true, false);
  p.shear_rate = args.get_double("--shear-rate", 0.14, 0.0, 1e3);
  if (args.has("--kstar")) {
    if (args.has("--kn")) args.fail("give --kn or --kstar, not both");
    if (!(p.shear_rate > 0)) args.fail("--kstar needs --shear-rate G > 0");
    // k* = k_n/(ρ_s d³ G²) with ρ_s = 6/π (unit diameter and mass)
    p.kn = args.get_double("--kstar", 1e5, 0.0, 1e15, true, false) * (6 / std::numbers::pi) * p.shear_rate * p.shear_rate;
  }
  p.closed = args.has("--closed");
  p.vz = args.get_double("--vz", 0.0, -1e3, 1e3);
  const double box = args.get_double("--box", 8, 5, 200);
  p.length_x = p.gap = p.fill_height = box;
  p.dt_fraction = args.get_double("--dt-fraction", 50, 2, 1e7);
  p.seed = static_cast<std::uint64_t>(args.get_int("--seed", 1, 0, (1LL << 62)));
  run_plan plan;
  plan.time = args.get_double("--time", 40, 0.0, 1e7, true, false);
  plan.warmup = args.get_double("--warmup", plan.time / 4, 0.0, plan.time, false, true);
  plan.series_interval = args.get_double("--series-interval", 0.5, 0.0, 1e7, true, false);
  const int threads = static_cast<int>(args.get_int("--threads", 1, 1, 1024));
  parallel::set_threads(threads);
  const std::string checkpoint_file = args.get_string("--checkpoint", "");
  const auto checkpoint_every = static_cast<std::uint64_t>(args.get_int("--checkpoint-every", 0, 0, 1LL << 40));
  const std::string resume_file = args.get_string("--resume", "");
  const std::string lammps_data = args.get_string("--lammps-data", "");
  if (!lammps_data.empty() && !resume_file.empty()) args.fail("--lammps-data writes the settled bed: not with --resume");
  if (checkpoint_every > 0 && checkpoint_file.empty()) args.fail("--checkpoint-every needs --checkpoint FILE");
  outputs out;
  out.vtk_file = args.get_string("--vtk", "");
  if (args.has("--vtk") && (out.vtk_file.empty() || out.vtk_file == ".vtp"))
    args.fail("--vtk = '" + out.vtk_file + "': needs a file name");
  out.vtk_every = static_cast<std::uint64_t>(args.get_int("--vtk-every", 0, 1, 1LL << 40));
  if (out.vtk_every > 0 && !out.vtk_file.ends_with(".vtp")) args.fail("--vtk-every needs --vtk FILE.vtp");
  out.contacts_file = args.get_string("--contacts", "");
  if (args.has("--contacts") && (out.contacts_file.size() <= 4 || !out.contacts_file.ends_with(".vtp")))
    args.fail("--contacts = '" + out.contacts_file + "': must be a FILE.vtp");

  try {
    if (p.closed) run<closed_system_t>(p, plan, checkpoint_file, checkpoint_every, resume_file, lammps_data, args.has("--json"), out);
    else run<system_t>(p, plan, checkpoint_file, checkpoint_every, resume_file, lammps_data, args.has("--json"), out);
  } catch (const rheodem::error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }
}
