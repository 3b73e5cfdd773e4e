// Built against the installed package by scripts/test.sh where it has the MPI component
// (find_package(rheodem COMPONENTS mpi)), and run under mpirun: the consumer's own law
// (sticky_linear.hpp, a cohesion that reaches beyond contact) over MPI ranks, against the same
// law on one process in the same program. The library never saw this law; the decomposition must
// carry its reach (ghost shell), its records (the touching flag of a contact held at negative
// overlap) and its forces. Exits non-zero on any difference beyond round-off.
#include <cmath>
#include <cstdio>

#include <rheodem/dem.hpp>
#include <rheodem/parallel/slab_domain.hpp>  // and <mpi.h>

#include "sticky_linear.hpp"

using namespace rheodem;
using box_t = boundary::periodic_box;
using one_t = simulation<user::sticky_linear, box_t>;
using many_t = simulation<user::sticky_linear, box_t, integrate::velocity_verlet, features<>, parallel::slab_domain>;

template <class Sim>
void build(Sim& s) {
  s.box = box_t({0, 0, 0}, {8, 8, 8});
  s.contact = {1e5, 20, 0.5, 0.05};
  s.nlist.skin = 0.2;
  const counter_rng rng(3, 1);
  auto cur = rng.make_cursor();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k)
        s.parts.add({0.6 + 1.04 * i + 0.02 * cur.uniform(), 0.6 + 1.04 * j + 0.02 * cur.uniform(), 0.6 + 1.04 * k},
                    0.5, 1.0, {cur.uniform() - 0.5, cur.uniform() - 0.5, cur.uniform() - 0.5});
  s.dt = s.collision_time() / 50;
}

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, failures = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  {
    one_t one;
    many_t many;
    build(one);
    build(many);
    one.initialize();
    many.initialize();
    std::size_t held = 0;  // contacts held at negative overlap (inside the cohesive range), summed over steps
    for (int k = 0; k < 3000; ++k) {
      one.advance();
      many.advance();
      contact::for_each_contact(one, [&](std::size_t, std::size_t, std::size_t, const contact::geometry& g) {
        held += g.delta < 0;
      });
    }
    const particles all = parallel::gather_particles(many.parts, MPI_COMM_WORLD, 0);
    if (rank == 0) {
      double worst = 0;
      for (std::size_t i = 0; i < one.parts.size(); ++i) {
        vec3 d = all.position[one.parts.id[i]] - one.parts.position[i];
        for (int a = 0; a < 3; ++a) d[a] -= 8 * std::round(d[a] / 8);
        worst = std::max(worst, norm(d));
      }
      // round-off of force sums in another order, amplified by the collisions (see
      // tests/mpi/slab_domain_test.cpp); a lost cohesive contact moves its pair by ~1e-3 at once
      const bool ok = all.size() == one.parts.size() && worst < 1e-8 && held > 100;
      std::printf("%s user's law over %d ranks: largest position difference %.3g (bound 1e-8), %zu contact-steps "
                  "held beyond touching\n", ok ? "ok  " : "FAIL", many.domain.ranks(), worst, held);
      failures += ok ? 0 : 1;
    }
  }
  MPI_Bcast(&failures, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Finalize();
  return failures == 0 ? 0 : 1;
}
