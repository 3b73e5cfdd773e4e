// homogeneous_shear — the thesis' homogeneous-shear scene (§4.3): a Lees–Edwards box at
// solid fraction ν sheared at γ̇ = 1 (shear scaling, d = m = 1: stresses are in m γ̇²/d).
//
//   homogeneous_shear --nu NU --mu MU --e E --kstar K --box L --strain S --warmup W --seed N
//       [--contact linear|hertz] [--integrator NAME] [--threads N] [--dt-fraction N]
//       [--sample-every N] [--slabs N] [--profile FILE] [--series FILE] [--vtk FILE] [--dump FILE] [--json]
//       [--vtk-every STEPS] [--contacts FILE.vtp]   (--vtk FILE.vtk|FILE.vtp|FILE.pvtp)
//       [--checkpoint FILE --checkpoint-every STEPS] [--resume FILE]
//       [--pressure P [--pressure-relaxation T]] [--oscillate AMPLITUDE:FREQUENCY] [--rank-grid DXxDYxDZ]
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
// FILE.pvtp gives the same as parallel files (FILE.pvtp and one piece FILE_<rank>.vtp per MPI
// rank, written by each rank: io::write_pvtp); --contacts FILE.vtp writes the final contact network. Writing files never changes the run
// (the JSON is the same with and without them, wall-clock keys aside). docs/output.md.
//
// W strain units are run first (not averaged), then S strain units with a sample every N steps.
// Progress (strain, ETA) goes to stderr at most every 2 s; results to stdout.
//
// MPI (built with -DRHEODEM_MPI=ON): `mpirun -np N homogeneous_shear ...` runs the same scene over
// N ranks in a grid of sub-domains chosen for the box (parallel/grid_domain.hpp; --rank-grid 1x2x0
// gives it, 0 entries still chosen) and prints the same report, with
// "ranks": N, from rank 0; one rank, with or without mpirun, gives the digits of the build without
// MPI. A checkpoint is one file (rank 0 writes it) that resumes on any number of ranks. Rank 0
// writes every file: the per-particle ones (--vtk, --dump, --contacts) from a copy of the whole
// system gathered by particle id, the same files as one process writes for the same state; only
// the pieces of a .pvtp are written by every rank.
//
// Structure: all the run's state lives in shear_run<Law, Integrator> (simulation + sampler +
// averages + the step counters of both phases), and main() is parse → set up → advance the
// phases → report. A checkpoint then only has to save and restore that object.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "cli.hpp"
#include "integrator_dispatch.hpp"
#include "rheodem/core/parallel.hpp"
#include "rheodem/io/contacts_vtp.hpp"
#include "rheodem/io/csv.hpp"
#include "rheodem/io/json.hpp"
#include "rheodem/io/lammps_dump.hpp"
#include "rheodem/io/vtk.hpp"
#include "rheodem/io/vtp.hpp"
#include "rheodem/parallel/whole_system.hpp"
#include "mpi_support.hpp"
#include "rheodem/scenes/shear_run.hpp"

namespace {

using namespace rheodem;

using examples_mpi::domain_t, examples_mpi::world_ranks;
int rank = 0;  // this process's rank (0 without MPI): the one that prints

/// The command line: the run (scenes::shear_run_options) plus names and files.
struct options {
  scenes::shear_run_options run;
  std::string contact = "linear", integrator = "velocity_verlet";
  std::string profile_file, series_file, vtk_file, dump_file, contacts_file;
  std::uint64_t vtk_every = 0;  // > 0: a .vtp series every that many steps (with --vtk FILE.vtp)
  std::string checkpoint_file, resume_file;
  std::uint64_t checkpoint_every = 0;
  std::array<int, 3> rank_grid{0, 0, 0};  // over MPI ranks; 0: chosen
  bool json = false;
};

/// The library's run (scenes::shear_run) with this program's observers: progress on stderr,
/// periodic checkpoints, the .vtp series.
template <class Run>
void advance(Run& r, const options& o, std::optional<io::vtp_series>& frames) {
  using sim_t = typename Run::sim_t;
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t first = r.sim.step;
  auto progress = every_seconds(rank == 0 ? 2.0 : 1e300, [&](const sim_t& s) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double done = static_cast<double>(s.step - first), left = static_cast<double>(r.total_steps() - s.step);
    std::fprintf(stderr, "strain %.3f of %.3f (%s), ETA %.0f s\n", s.box.strain,
                 s.dt * static_cast<double>(r.total_steps()), r.in_production() ? "averaging" : "warmup",
                 done > 0 ? el * left / done : 0.0);
  });
  // periodic checkpoints (observers run after the step's samples have been taken)
  auto checkpoint = every(o.checkpoint_file.empty() ? 0 : o.checkpoint_every, [&](const sim_t&) { r.save(o.checkpoint_file); });
  // the .vtp series: state only (no samples), so the trajectory is the one without it
  // (over ranks each .vtp frame is gathered on rank 0, which writes it: parallel/whole_system.hpp;
  // a .pvtp frame is written by every rank, its own particles)
  auto frame = [&] {
    if (frames->parallel()) frames->write(r.sim, r.sim.step / o.vtk_every);
    else parallel::with_whole_system(r.sim, [&](const auto& s) { frames->write(s, s.step / o.vtk_every); });
  };
  auto snapshots = every(frames ? o.vtk_every : 0, [&](const sim_t&) { frame(); });
  if (frames && r.sim.step < r.total_steps() && r.sim.step % o.vtk_every == 0) frame();  // the first frame
  r.advance(progress, checkpoint, snapshots);
  if (!o.checkpoint_file.empty()) r.save(o.checkpoint_file);  // and always at the end
}

template <class Run>
void report(const Run& r, const options& o) {
  const auto& s = r.sim;
  const auto& a = r.averages;
  const std::size_t n = r.particle_count();  // every rank: a reduction over them
  if (o.json) {
    std::ostringstream out;
    io::json_writer j(out);
    r.write_json(j, {o.contact, o.integrator});
    if (rank == 0) std::cout << out.str();
  } else if (rank == 0) {
    const double pss = static_cast<double>(n) * static_cast<double>(r.total_steps()) / r.stepping_seconds;
    const auto t = a.stress(measure::part::total);
    std::printf("N = %zu, steps = %llu, dt = %.4g, samples = %zu\n", n,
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
  if (rank == 0 && !o.profile_file.empty()) {  // averages: every rank holds them, rank 0 writes
    auto f = open(o.profile_file);
    io::write_profile_csv(f, measure::slabs_of(r.sim.box, 1, o.run.slabs), r.averages.profile());
  }
  if (rank == 0 && !o.series_file.empty()) {
    auto f = open(o.series_file);
    io::write_time_series_csv(f, r.averages);
  }
  const bool legacy_vtk = !o.vtk_file.empty() && !o.vtk_file.ends_with(".vtp") && !o.vtk_file.ends_with(".pvtp");
  const double t_star = r.sampler.t_star();
  if (o.vtk_file.ends_with(".pvtp")) io::write_pvtp(o.vtk_file, r.sim, {t_star});  // every rank its own particles
  if ((o.vtk_file.empty() || o.vtk_file.ends_with(".pvtp")) && o.dump_file.empty() && o.contacts_file.empty()) return;
  // Per-particle files: from the whole system (over several ranks a copy gathered on rank 0).
  parallel::with_whole_system(r.sim, [&](auto& s) {
    if (o.vtk_file.ends_with(".vtp")) io::write_vtp(o.vtk_file, s, {t_star});  // XML PolyData
    if (!o.contacts_file.empty()) io::write_contacts_vtp(o.contacts_file, s, {t_star, true});
    if (!legacy_vtk && o.dump_file.empty()) return;
    s.refresh_samples();  // current samples for the enduring fractions (the state is untouched)
    auto so = r.sampler.options();
    so.t_star = t_star;
    measure::sampler<std::decay_t<decltype(s)>> sampler(so);
    sampler(s);
    const auto& fr = sampler.enduring_fraction();
    if (legacy_vtk) {
      auto f = open(o.vtk_file);
      io::write_vtk(f, s.parts, s.box, s.step, s.time, {{"enduring_fraction", fr}});
    }
    if (!o.dump_file.empty()) {
      auto f = open(o.dump_file);
      io::write_lammps_dump(f, s.parts, s.box, s.step, s.time, {{"enduring_fraction", fr}});
    }
  });
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rheodem;
  rank = examples_mpi::start_mpi(argc, argv);
  cli::parser args(argc, argv,
                   "usage: homogeneous_shear [--nu NU in (0,0.66), default 0.6] [--mu MU >= 0, 0.5] [--e E in (0,1], 0.7] "
                   "[--kstar K > 0, 1e5] [--box L >= 2.6, 14] [--strain S > 0, 5] [--warmup W >= 0, 2] [--seed N, 1] "
                   "[--contact linear|hertz] [--integrator velocity_verlet|leapfrog|gear|symplectic_euler] "
                   "[--threads N, 1] [--dt-fraction N in [2,1e7], 50] [--sample-every N >= 1, 10] [--slabs N, 1] "
                   "[--profile FILE.csv] [--series FILE.csv] [--vtk FILE.vtk|FILE.vtp|FILE.pvtp [--vtk-every STEPS >= 1]] "
                   "[--contacts FILE.vtp] [--dump FILE.dump] [--json] "
                   "[--checkpoint FILE --checkpoint-every STEPS] [--resume FILE] "
                   "[--pressure P > 0 [--pressure-relaxation T > 0, 1]] [--oscillate AMPLITUDE:FREQUENCY] "
                   "[--rank-grid DXxDYxDZ, MPI builds]\n"
                   "Lees-Edwards homogeneous shear at shear rate 1 (stresses in m gdot^2/d). Runs W strain units\n"
                   "of warm-up, then averages over S strain units, sampling every N steps. The defaults (the\n"
                   "thesis scene: 3100 particles, k* = 1e5, dt = t_c/50, at nu = 0.6, 7 strain units) take\n"
                   "about a minute on one core. --profile writes slab profiles along y, --series the sampled\n"
                   "time series, --vtk / --dump the final configuration (ParaView / LAMMPS; --vtk FILE.vtp: VTK XML,\n"
                   "with --vtk-every STEPS also FILE_000000.vtp, ... every STEPS steps and FILE.pvd; FILE.pvtp:\n"
                   "the same as parallel files, one piece per MPI rank, written by each rank), --contacts\n"
                   "the final contact network (.vtp). Files never change the run (docs/output.md). --checkpoint\n"
                   "saves the whole run every STEPS steps and at the end; --resume FILE continues the run given\n"
                   "by the other flags from that checkpoint (resuming a run to S/2 with --strain S gives the\n"
                   "JSON of an uninterrupted run to S). --pressure P: the box height follows the target normal\n"
                   "stress sigma_yy = P over the relaxation time T (in 1/gdot); --nu is then the initial packing.\n"
                   "--oscillate G0:W: oscillatory shear strain G0 sin(W t), W the angular frequency; --warmup and\n"
                   "--strain are then times. Every run reports solid_fraction and inertial_number.\n"
                   "Under mpirun the ranks form a grid of sub-domains chosen for the fewest ghosts; --rank-grid\n"
                   "DXxDYxDZ gives it (a 0 entry is still chosen), e.g. 1x2x0.");
  args.flag("--nu").flag("--mu").flag("--e").flag("--kstar").flag("--box").flag("--strain").flag("--warmup")
      .flag("--seed").flag("--contact").flag("--integrator").flag("--threads").flag("--dt-fraction")
      .flag("--sample-every").flag("--slabs").flag("--profile").flag("--series").flag("--vtk").flag("--dump")
      .flag("--vtk-every").flag("--contacts")
      .flag("--checkpoint").flag("--checkpoint-every").flag("--resume").flag("--pressure").flag("--pressure-relaxation")
      .flag("--oscillate").flag("--rank-grid").option("--json");
  args.parse();
  options o;
  o.run.scene.nu = args.get_double("--nu", 0.6, 0.0, 0.66, true, true);
  o.run.scene.mu = args.get_double("--mu", 0.5, 0.0, 1e3);
  o.run.scene.e = args.get_double("--e", 0.7, 0.0, 1.0, true, false);
  o.run.scene.kstar = args.get_double("--kstar", 1e5, 0.0, 1e12, true, false);
  o.run.scene.box = args.get_double("--box", 14, 2.6, 1e4);
  o.run.scene.dt_fraction = args.get_double("--dt-fraction", 50, 2.0, 1e7);
  o.run.scene.seed = static_cast<std::uint64_t>(args.get_int("--seed", 1, 0, 1ll << 62));
  o.run.strain = args.get_double("--strain", 5, 0.0, 1e6, true, false);
  o.run.warmup = args.get_double("--warmup", 2, 0.0, 1e6);
  o.run.sample_every = static_cast<std::uint64_t>(args.get_int("--sample-every", 10, 1, 1ll << 40));
  o.run.slabs = static_cast<std::size_t>(args.get_int("--slabs", 1, 1, 1 << 16));
  o.contact = args.get_string("--contact", "linear", cli::contact_names);
  o.integrator = args.get_string("--integrator", "velocity_verlet", cli::integrator_names);
  o.profile_file = args.get_string("--profile", "");
  o.series_file = args.get_string("--series", "");
  o.vtk_file = args.get_string("--vtk", "");
  o.dump_file = args.get_string("--dump", "");
  o.vtk_every = static_cast<std::uint64_t>(args.get_int("--vtk-every", 0, 1, 1ll << 40));
  if (o.vtk_every > 0 && !o.vtk_file.ends_with(".vtp") && !o.vtk_file.ends_with(".pvtp"))
    args.fail("--vtk-every needs --vtk FILE.vtp or FILE.pvtp");
  o.contacts_file = args.get_string("--contacts", "");
  if (args.has("--contacts") && (o.contacts_file.size() <= 4 || !o.contacts_file.ends_with(".vtp")))
    args.fail("--contacts = '" + o.contacts_file + "': must be a FILE.vtp");
  if (args.has("--vtk") && ((o.vtk_file.size() <= 4 && o.vtk_file.ends_with(".vtp")) || o.vtk_file == ".pvtp"))
    args.fail("--vtk = '" + o.vtk_file + "': needs a file name before the extension");
  o.json = args.has("--json");
  o.checkpoint_file = args.get_string("--checkpoint", "");
  o.checkpoint_every = static_cast<std::uint64_t>(args.get_int("--checkpoint-every", 0, 0, 1ll << 40));
  o.resume_file = args.get_string("--resume", "");
  if (o.checkpoint_every > 0 && o.checkpoint_file.empty()) args.fail("--checkpoint-every needs --checkpoint FILE");
  o.run.protocol.pressure = args.get_double("--pressure", 0.0, 0.0, 1e15, true, false);
  if (args.has("--pressure-relaxation") && o.run.protocol.pressure == 0) args.fail("--pressure-relaxation needs --pressure P");
  o.run.protocol.pressure_relaxation = args.get_double("--pressure-relaxation", 1.0, 0.0, 1e9, true, false);
  if (const auto osc = args.get_string("--oscillate", ""); !osc.empty()) {
    const auto colon = osc.find(':');
    double a = -1, w = -1;
    try {
      if (colon != std::string::npos) a = std::stod(osc.substr(0, colon)), w = std::stod(osc.substr(colon + 1));
    } catch (...) {
    }
    if (!(a > 0 && a < 1e6 && w > 0 && w < 1e9))
      args.fail("--oscillate = '" + osc + "': must be AMPLITUDE:FREQUENCY with AMPLITUDE in (0, 1e6) and FREQUENCY in (0, 1e9)");
    if (o.run.protocol.pressure > 0) args.fail("--oscillate and --pressure: choose one protocol");
    o.run.protocol.amplitude = a, o.run.protocol.omega = w;
  }
  o.rank_grid = examples_mpi::rank_grid_flag(args);
  // Default one thread: the force loop scales, but on a shared or small machine OpenMP barriers in
  // the per-step particle loops can cost far more than they save (measured: 80x slower with 2
  // threads on a loaded 2-core machine at N = 393). Ask for threads explicitly.
  parallel::set_threads(static_cast<int>(args.get_int("--threads", 1, 1, 4096)));
  try {
    cli::dispatch(o.contact, o.integrator, [&]<class Law, class Integrator>() {
      using run_t = scenes::shear_run<Law, Integrator, domain_t>;
      auto check = [](const char* name, double saved, double given) {
        cli::require_resumed_flag(cli::flag_of(name).c_str(), saved, given);
      };
      std::optional<run_t> r;
      if (o.resume_file.empty()) r.emplace(o.run, examples_mpi::make_domain(o.rank_grid));
      else r.emplace(o.run, o.resume_file, check, examples_mpi::make_domain(o.rank_grid));
      std::optional<io::vtp_series> frames;
      if (o.vtk_every > 0) frames.emplace(o.vtk_file, io::vtp_options{r->sampler.t_star()});
      advance(*r, o, frames);
      report(*r, o);
      write_files(*r, o);
    });
  } catch (const rheodem::error& e) {
    if (world_ranks() == 1) {
      std::cerr << "error: " << e.what() << '\n';
      return 1;
    }
    std::cerr << "error (rank " << rank << "): " << e.what() << '\n';
    examples_mpi::abort_all();
  }
}
