// examples/mpi_support.hpp — what the example programs need to run under mpirun.
//
// Built with -DRHEODEM_MPI=ON, a program runs its scene over the ranks of MPI_COMM_WORLD in a grid
// of sub-domains chosen for its box (parallel/grid_domain.hpp), or, with nothing to decompose, on rank 0 alone; without it the same
// names give one process and need no MPI.
#pragma once

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "rheodem/core/domain.hpp"
#ifdef RHEODEM_MPI
#include "rheodem/parallel/grid_domain.hpp"
#endif

namespace examples_mpi {

#ifdef RHEODEM_MPI
using domain_t = rheodem::parallel::grid_domain;
/// MPI for the whole program: started first, finalized at exit (also after a usage error).
/// Returns this process's rank.
inline int start_mpi(int& argc, char**& argv) {
  MPI_Init(&argc, &argv);
  std::atexit([] {
    int done = 0;
    MPI_Finalized(&done);
    if (!done) MPI_Finalize();
  });
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
inline int world_ranks() {
  int p = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &p);
  return p;
}
/// The ranks of MPI_COMM_WORLD in `grid` (0 entries: chosen for the fewest ghosts).
inline domain_t make_domain(const std::array<int, 3>& grid) { return domain_t(MPI_COMM_WORLD, grid); }
constexpr bool mpi_build = true;
/// After an error on one rank: a rank that stops alone would leave the others waiting in a collective.
[[noreturn]] inline void abort_all() {
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::exit(1);
}
#else
using domain_t = rheodem::single_domain;
inline int start_mpi(int&, char**&) { return 0; }
inline int world_ranks() { return 1; }
inline domain_t make_domain(const std::array<int, 3>&) { return {}; }
constexpr bool mpi_build = false;
[[noreturn]] inline void abort_all() { std::exit(1); }
#endif

/// --rank-grid DXxDYxDZ: the grid of sub-domains the ranks form (0 entries: chosen for the fewest
/// ghosts). Refused in a build without MPI and when malformed; a grid that does not fit the rank
/// count is refused by the domain, with the reason.
template <class Args>
std::array<int, 3> rank_grid_flag(Args& args) {
  std::array<int, 3> d{0, 0, 0};
  if (!args.has("--rank-grid")) return d;
  if (!mpi_build) args.fail("--rank-grid needs a build with -DRHEODEM_MPI=ON");
  const std::string g = args.get_string("--rank-grid", "");
  char tail = 0;
  if (std::sscanf(g.c_str(), "%dx%dx%d%c", &d[0], &d[1], &d[2], &tail) != 3 || d[0] < 0 || d[1] < 0 || d[2] < 0)
    args.fail("--rank-grid = '" + g + "': must be DXxDYxDZ with entries >= 0 (0: chosen), e.g. 1x2x0");
  return d;
}

/// For the programs with nothing to decompose (two particles, the closures): under mpirun rank 0
/// runs and prints, the other ranks stop at once. True on the rank that runs (always without MPI).
inline bool run_on_rank_zero_only(int& argc, char**& argv) { return start_mpi(argc, argv) == 0; }

}  // namespace examples_mpi
