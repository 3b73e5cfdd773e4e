// couette_slice — the walled Couette slice with gravity (thesis §3.2, Fig. 3.2):
//   couette_slice --nu0 NU --mu MU --mu-wall MW --e E --shear-rate G --vz VZ --box L --time T
//                 --seed N [--warmup W] [--json] [--threads N] [--closed] [--kstar K]
//                 [--lammps-data FILE] [--series-interval DT]
//                 [--vtk FILE.vtk|FILE.vtp|FILE.pvtp [--vtk-every STEPS]] [--contacts FILE.vtp]
//                 [--rank-grid DXxDYxDZ]
// Prints wall_shear_stress, wall_normal_stress, stress_ratio, bed_height (each with _err),
// profiles {y, nu, vx, order_parameter}, series {t, wall_shear_stress, wall_normal_stress} (block
// means every DT from the start of the shear, warm-up included: Fig. 3.3), n_particles, steps,
// wall_seconds. Gravity scaling.
// --closed: the closed gap without gravity (thesis Fig. 4.1/B.1: z periodic, ν0 fixed; shear-rate
// scaling, time in 1/G), a two-wall simulation type. --lammps-data writes the settled (or
// compressed) configuration before the walls start, for scripts/lammps_couette.sh.
// --vtk FILE writes the final configuration (legacy VTK, or VTK XML PolyData when FILE ends in
// .vtp); --vtk-every STEPS (with --vtk FILE.vtp) also writes FILE_<shear step / STEPS>.vtp every
// STEPS shear steps from the start of the shear, and FILE.pvd; FILE.pvtp gives the same as
// parallel files, one piece per MPI rank written by that rank (io::write_pvtp); --contacts
// FILE.vtp writes the final particle–particle contact network. Files never change the run (docs/output.md).
//
// The run itself is the library's scenes::couette_run (the Python module runs the same object);
// this program parses the flags and adds its observers: progress, checkpoints and files.
//
// MPI (built with -DRHEODEM_MPI=ON): `mpirun -np N couette_slice ...` runs the same scene over N
// ranks in a grid of sub-domains across x and y (parallel/grid_domain.hpp; --rank-grid DXxDYxDZ gives the
// grid, its 0 entries chosen with z kept whole; the walls act on every rank's particles and
// their forces are summed over the ranks) and prints the same report, with "ranks": N, from rank
// 0. A checkpoint is one file (rank 0 writes it) that resumes on any number of ranks. Rank 0
// writes the per-particle files (--vtk, --contacts, --lammps-data) from a copy of the whole system
// gathered by particle id: the files one process writes for the same state (a .pvtp's pieces
// are written by every rank).
#include <array>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "mpi_support.hpp"
#include "rheodem/core/parallel.hpp"
#include "rheodem/io/contacts_vtp.hpp"
#include "rheodem/io/json.hpp"
#include "rheodem/io/lammps_data.hpp"
#include "rheodem/io/vtk.hpp"
#include "rheodem/io/vtp.hpp"
#include "rheodem/parallel/whole_system.hpp"
#include "rheodem/scenes/couette_run.hpp"

namespace {

using namespace rheodem;
using examples_mpi::domain_t, examples_mpi::world_ranks;
int rank = 0;  // this process's rank (0 without MPI): the one that prints

/// The particle and contact files of a run (none changes the trajectory).
struct outputs {
  std::string vtk_file;       // final configuration: .vtp (XML) or legacy VTK
  std::uint64_t vtk_every = 0;  // > 0: FILE_<shear_step / N>.vtp every N shear steps, and FILE.pvd
  std::string contacts_file;  // final contact network (.vtp)
};

/// The library's run (scenes::couette_run) with this program's observers: progress on stderr,
/// periodic checkpoints, the .vtp series; a checkpoint always at the end.
template <class Run>
void advance(Run& r, const scenes::couette_run_plan& plan, const std::string& checkpoint_file,
             std::uint64_t checkpoint_every, std::optional<io::vtp_series>& frames, std::uint64_t frame_every) {
  const std::uint64_t report_every = std::max<std::uint64_t>(1, r.shear_steps / 20);
  // (over ranks each frame is gathered on rank 0, which writes it: parallel/whole_system.hpp)
  // (a .vtp frame gathered on rank 0, which writes it; a .pvtp frame written by every rank)
  auto frame = [&](std::uint64_t k) {
    if (frames->parallel()) frames->write(r.sim, k);
    else parallel::with_whole_system(r.sim, [&](const auto& s) { frames->write(s, k); });
  };
  if (frames && r.shear_step < r.shear_steps && r.shear_step % frame_every == 0) frame(r.shear_step / frame_every);
  r.advance([&](const Run& s) {
    if (rank == 0 && s.shear_step % report_every == 0)
      std::cerr << "t = " << static_cast<double>(s.shear_step) * s.sim.dt << " / " << plan.time << "  max overlap "
                << s.sim.max_overlap << '\n';
    if (checkpoint_every > 0 && !checkpoint_file.empty() && s.shear_step % checkpoint_every == 0) s.save(checkpoint_file);
    if (frames && s.shear_step % frame_every == 0) frame(s.shear_step / frame_every);
  });
  if (!checkpoint_file.empty()) r.save(checkpoint_file);
}

/// The final particle and contact files (after the report: the run is over), from the whole
/// system (over several ranks a copy gathered on rank 0, which writes them); a .pvtp is written
/// by every rank, each its own particles.
template <class Run>
void write_outputs(Run& st, const outputs& out) {
  const double t_star = st.sampler.t_star;
  if (out.vtk_file.ends_with(".pvtp")) io::write_pvtp(out.vtk_file, st.sim, {t_star});  // every rank its own particles
  if ((out.vtk_file.empty() || out.vtk_file.ends_with(".pvtp")) && out.contacts_file.empty()) return;
  parallel::with_whole_system(st.sim, [&](auto& sim) {
    if (out.vtk_file.ends_with(".vtp")) {
      io::write_vtp(out.vtk_file, sim, {t_star});
    } else if (!out.vtk_file.empty() && !out.vtk_file.ends_with(".pvtp")) {  // legacy VTK
      std::vector<std::uint32_t> count;
      std::vector<double> fraction;
      io::particle_contact_counts(sim, t_star, count, fraction);
      std::ofstream os(out.vtk_file);
      if (!os) throw io_error("--vtk: cannot open '" + out.vtk_file + "' for writing");
      io::write_vtk(os, sim.parts, sim.box, sim.step, sim.time, {{"enduring_fraction", fraction}});
      os.close();
      if (!os) throw io_error("--vtk: writing '" + out.vtk_file + "' failed");
    }
    if (!out.contacts_file.empty()) io::write_contacts_vtp(out.contacts_file, sim, {t_star, true});
  });
}

/// One run of either system type (open-top slice or closed gap): build or resume, shear, report.
template <class System>
void run(const scenes::couette_slice_params& p, const scenes::couette_run_plan& plan, const std::string& checkpoint_file,
         std::uint64_t checkpoint_every, const std::string& resume_file, const std::string& lammps_data, bool json,
         const outputs& out, const std::array<int, 3>& rank_grid) {
  using run_t = scenes::couette_run<System>;
  std::optional<run_t> r;
  if (resume_file.empty()) {
    r.emplace(p, plan, rank == 0 ? &std::cerr : nullptr, [&](const System& settled) {
      if (lammps_data.empty()) return;
      parallel::with_whole_system(settled, [&](const auto& whole) {  // every rank calls it
        std::ofstream os(lammps_data);
        if (!os) throw io_error("--lammps-data: cannot open " + lammps_data);
        io::write_lammps_data(os, whole.parts, whole.box, "rheodem couette_slice, settled, walls at rest");
      });
    }, examples_mpi::make_domain(rank_grid));
  } else {
    r.emplace(p, plan, resume_file, [](const char* name, double saved, double given) {
      cli::require_resumed_flag(cli::flag_of(name).c_str(), saved, given);
    }, examples_mpi::make_domain(rank_grid));
  }
  std::optional<io::vtp_series> frames;
  if (out.vtk_every > 0) frames.emplace(out.vtk_file, io::vtp_options{r->sampler.t_star});
  advance(*r, plan, checkpoint_file, checkpoint_every, frames, out.vtk_every);
  // Every rank writes the report (it holds reductions over them); rank 0 prints it.
  std::ostringstream report;
  if (json) {
    io::json_writer j(report);
    r->write_json(j);
  } else {
    const auto res = r->sampler.results();
    report << "particles " << r->particle_count() << ", steps " << r->shear_step << ", " << r->stepping_seconds << " s\n"
              << "wall shear stress " << res.wall_shear_stress.value << " +- " << res.wall_shear_stress.error << '\n'
              << "wall normal stress " << res.wall_normal_stress.value << " +- " << res.wall_normal_stress.error << '\n'
              << "stress ratio " << res.stress_ratio.value << " +- " << res.stress_ratio.error << '\n'
              << "bed height " << res.bed_height.value << " +- " << res.bed_height.error << '\n'
              << "y nu vx op\n";
    for (std::size_t b = 0; b < res.y.size(); ++b)
      report << res.y[b] << ' ' << res.nu[b] << ' ' << res.vx[b] << ' ' << res.op[b] << '\n';
  }
  if (rank == 0) std::cout << report.str();
  std::cout.flush();
  write_outputs(*r, out);
}

}  // namespace

int main(int argc, char** argv) {
  rank = examples_mpi::start_mpi(argc, argv);
  cli::parser args(argc, argv,
                   "usage: couette_slice [--nu0 NU in (0,0.66)] [--mu MU >= 0] [--mu-wall MW >= 0] [--e E in (0,1]]\n"
                   "         [--shear-rate G >= 0] [--vz VZ] [--box L >= 5] [--time T > 0] [--warmup W >= 0]\n"
                   "         [--seed N] [--kn K > 0] [--kstar K > 0] [--dt-fraction N >= 2] [--threads N >= 1] [--json]\n"
                   "         [--closed] [--lammps-data FILE] [--series-interval DT > 0]\n"
                   "         [--checkpoint FILE [--checkpoint-every STEPS]] [--resume FILE]\n"
                   "         [--vtk FILE.vtk|FILE.vtp|FILE.pvtp [--vtk-every STEPS >= 1]] [--contacts FILE.vtp]\n"
                   "         [--rank-grid DXxDYxDZ, MPI builds]\n"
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
                   "               (.pvtp: parallel VTK XML, one piece FILE_<rank>.vtp per MPI rank, written by each rank)\n"
                   "  --vtk-every STEPS  with --vtk FILE.vtp: also FILE_000000.vtp, ... every STEPS shear steps, and FILE.pvd\n"
                   "               (with FILE.pvtp: FILE_000000.pvtp, ...)\n"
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
                   "               explicitly: its default T/4 depends on --time)\n"
                   "  --rank-grid DXxDYxDZ  under mpirun (MPI builds): the grid of sub-domains; 0 entries are\n"
                   "               chosen, with z kept whole (default 0x0x0: across x and y)");
  args.flag("--nu0").flag("--mu").flag("--mu-wall").flag("--e").flag("--shear-rate").flag("--vz").flag("--box")
      .flag("--time").flag("--warmup").flag("--seed").flag("--kn").flag("--dt-fraction").flag("--threads")
      .flag("--checkpoint").flag("--checkpoint-every").flag("--resume").flag("--kstar")
      .flag("--lammps-data").flag("--series-interval").flag("--vtk").flag("--vtk-every").flag("--contacts")
      .flag("--rank-grid").option("--json").option("--closed");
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
    p.kn = scenes::couette_kn_of_kstar(args.get_double("--kstar", 1e5, 0.0, 1e15, true, false), p.shear_rate);
  }
  p.closed = args.has("--closed");
  p.vz = args.get_double("--vz", 0.0, -1e3, 1e3);
  const double box = args.get_double("--box", 8, 5, 200);
  p.length_x = p.gap = p.fill_height = box;
  p.dt_fraction = args.get_double("--dt-fraction", 50, 2, 1e7);
  p.seed = static_cast<std::uint64_t>(args.get_int("--seed", 1, 0, (1LL << 62)));
  scenes::couette_run_plan plan;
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
  if (args.has("--vtk") && (out.vtk_file.empty() || out.vtk_file == ".vtp" || out.vtk_file == ".pvtp"))
    args.fail("--vtk = '" + out.vtk_file + "': needs a file name");
  out.vtk_every = static_cast<std::uint64_t>(args.get_int("--vtk-every", 0, 1, 1LL << 40));
  if (out.vtk_every > 0 && !out.vtk_file.ends_with(".vtp") && !out.vtk_file.ends_with(".pvtp"))
    args.fail("--vtk-every needs --vtk FILE.vtp or FILE.pvtp");
  out.contacts_file = args.get_string("--contacts", "");
  if (args.has("--contacts") && (out.contacts_file.size() <= 4 || !out.contacts_file.ends_with(".vtp")))
    args.fail("--contacts = '" + out.contacts_file + "': must be a FILE.vtp");

  const std::array<int, 3> rank_grid = examples_mpi::rank_grid_flag(args);

  try {
    const bool json = args.has("--json");
    if (p.closed)
      run<scenes::closed_gap_system_on<domain_t>>(p, plan, checkpoint_file, checkpoint_every, resume_file, lammps_data,
                                                  json, out, rank_grid);
    else
      run<scenes::couette_system_on<domain_t>>(p, plan, checkpoint_file, checkpoint_every, resume_file, lammps_data, json,
                                               out, rank_grid);
  } catch (const rheodem::error& e) {
    if (world_ranks() == 1) {
      std::cerr << "error: " << e.what() << '\n';
      return 2;
    }
    std::cerr << "error (rank " << rank << "): " << e.what() << '\n';
    examples_mpi::abort_all();
  }
}
