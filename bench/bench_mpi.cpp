// bench/bench_mpi.cpp — bench_shear's dense sheared scene over MPI ranks (parallel::grid_domain),
// for docs/scaling.md: `mpirun -np N bench_mpi --box 14 --tile 2 --steps 4000 --warmup 10000`.
// The scene, the law (linear spring–dashpot with friction, OP ages tracked), the integrator
// (velocity Verlet) and the skin are bench_shear's, so `bench_shear` on one process is the
// baseline and `scripts/lammps_benchmark.sh`'s LAMMPS deck the peer. Rank 0 prints one JSON line:
// rates (wall and CPU), rebuilds, the per-pass breakdown of the slowest rank (its `neighbour`
// includes the ghost refreshes), the time in exchanges, the ghost fraction, bytes per step and
// the mean stress of the samples (the sampler reduces over ranks).
#include <array>
#include <cstdio>
#include <ctime>
#include <string>

#include "bench_common.hpp"
#include "cli.hpp"
#include "rheodem/core/parallel.hpp"
#include "rheodem/measure/sampler.hpp"
#include "rheodem/parallel/grid_domain.hpp"

using namespace rheodem;

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  cli::parser cl(argc, argv, "bench_mpi [--box L] [--tile k] [--skin s] [--steps n] [--warmup n] [--sample-every n] [--axis 0|1|2 | --grid DXxDYxDZ] [--threads t]");
  for (const char* f : {"--box", "--tile", "--skin", "--steps", "--warmup", "--sample-every", "--axis", "--grid", "--threads"}) cl.flag(f);
  cl.parse();
  scenes::homogeneous_shear_params p;
  p.nu = 0.62;
  p.box = cl.get_double("--box", 14, 3, 1e4);
  p.skin = cl.get_double("--skin", 0.3, 0.01, 2);
  const int tile = static_cast<int>(cl.get_int("--tile", 1, 1, 64));
  const long long steps = cl.get_int("--steps", 2000, 1, 1ll << 40), warmup = cl.get_int("--warmup", 0, 0, 1ll << 40);
  const long long every = cl.get_int("--sample-every", 100, 1, 1ll << 40);
  // the rank grid: slabs along --axis (default z), or --grid (0 entries chosen by MPI_Dims_create)
  std::array<int, 3> grid{1, 1, 1};
  grid[static_cast<int>(cl.get_int("--axis", 2, 0, 2))] = 0;
  const std::string grid_flag = cl.get_string("--grid", "");
  if (!grid_flag.empty() && std::sscanf(grid_flag.c_str(), "%dx%dx%d", &grid[0], &grid[1], &grid[2]) != 3) {
    std::fprintf(stderr, "bench_mpi: --grid = '%s': expected DXxDYxDZ, e.g. 2x2x0\n", grid_flag.c_str());
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  parallel::set_threads(static_cast<int>(cl.get_int("--threads", 1, 1, 1024)));
  using sim_t = simulation<contact::linear_spring_dashpot, boundary::lees_edwards, integrate::velocity_verlet,
                           features<scene_features{.track_age = true, .timing = true}>, parallel::grid_domain>;
  int rc = 0;
  try {
    sim_t s;
    s.domain = parallel::grid_domain(MPI_COMM_WORLD, grid);
    bench::setup_shear(s, p, tile);
    s.initialize();
    for (long long k = 0; k < warmup; ++k) s.advance();
    s.timers.clear();
    const auto stats0 = s.domain.statistics();
    const std::size_t builds0 = s.nlist.builds;
    measure::sampler<sim_t> sample;
    mat3 sum;
    long long n_samples = 0;
    MPI_Barrier(MPI_COMM_WORLD);
    const double t0 = bench::now(), c0 = double(std::clock()) / CLOCKS_PER_SEC;
    for (long long k = 1; k <= steps; ++k) {
      if (k % every == 0) {
        s.advance<true>();
        sum += sample(s).box.stress.total();
        ++n_samples;
      } else {
        s.advance();
      }
    }
    MPI_Barrier(MPI_COMM_WORLD);
    const double wall = bench::now() - t0, cpu = s.domain.sum(double(std::clock()) / CLOCKS_PER_SEC - c0);
    const auto& st = s.domain.statistics();
    const double n = s.domain.sum(static_cast<double>(s.parts.n_owned()));
    const double ghosts = s.domain.sum(static_cast<double>(s.parts.ghosts));
    const double bytes = s.domain.sum(static_cast<double>(st.refresh_bytes + st.rebuild_bytes - stats0.refresh_bytes - stats0.rebuild_bytes));
    const double comm = s.domain.max(st.comm_seconds - stats0.comm_seconds);
    const auto& tm = s.timers;
    const double force = s.domain.max(tm.force), neighbour = s.domain.max(tm.neighbour),
                 integrate = s.domain.max(tm.integrate), check = s.domain.max(tm.rebuild_check), guard = s.domain.max(tm.guard);
    // the largest rank's neighbour grid (cells), and the grid one process would lay over the whole box
    const double cells = s.domain.max(static_cast<double>(s.nlist.grid.count()));
    auto whole = s.nlist;
    whole.window = {};
    whole.bin(s.parts, s.box);
    const double box_cells = static_cast<double>(whole.grid.count());
    if (n_samples > 0) sum *= 1.0 / static_cast<double>(n_samples);
    if (rank == 0)
      std::printf("{\"n\": %.0f, \"ranks\": %d, \"threads\": %d, \"steps\": %lld, \"skin\": %g, \"rank_grid\": \"%s\", "
                  "\"wall_s\": %.6g, \"particle_steps_per_s\": %.6g, \"cpu_s\": %.6g, \"rebuilds\": %zu, "
                  "\"ghost_fraction\": %.4g, \"comm_s\": %.6g, \"bytes_per_step\": %.6g, \"grid_cells_per_rank\": %.0f, "
                  "\"grid_cells_whole_box\": %.0f, "
                  "\"time_breakdown_s\": {\"force\": %.6g, \"neighbour\": %.6g, \"rebuild_check\": %.6g, \"integrate\": %.6g, "
                  "\"guard\": %.6g}, \"samples\": %lld, \"stress\": {\"xx\": %.8g, \"yy\": %.8g, \"zz\": %.8g, \"xy\": %.8g}}\n",
                  n, s.domain.ranks(), parallel::max_threads(), steps, p.skin, parallel::grid_domain::grid_text(s.domain.dims()).c_str(), wall, n * double(steps) / wall, cpu,
                  s.nlist.builds - builds0, ghosts / n, comm, bytes / double(steps), cells, box_cells, force, neighbour, check, integrate,
                  guard, n_samples, sum(0, 0), sum(1, 1), sum(2, 2), sum(0, 1));
  } catch (const rheodem::error& e) {
    std::fprintf(stderr, "bench_mpi (rank %d): %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return rc;
}
