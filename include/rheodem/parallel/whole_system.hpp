// rheodem/parallel/whole_system.hpp — run a piece of output code on the whole system, whatever
// the process layout:
//
//   parallel::with_whole_system(sim, [&](auto& whole) { io::write_vtp("final.vtp", whole); });
//
// On one process (or one rank) `whole` is `sim` itself. Over several ranks it is a single-process
// copy of the system gathered on rank 0 by particle id (slab_domain::gather_simulation: owned
// particles, contact records, wall records, integrator state, a list built afresh), and the
// function runs on rank 0 only; every rank returns when it has finished (a barrier: a file written
// by it is complete on return). Collective over the ranks: every rank must call it. The files
// any writer makes from the copy are those of one process with the same state (its particles in
// its own sorted order, which the files carry as ids). Needs no MPI for single_domain.
#pragma once

namespace rheodem::parallel {

template <class Sim, class F>
void with_whole_system(Sim& sim, F&& f) {
  if constexpr (Sim::domain_type::distributed) {
    if (sim.domain.ranks() > 1) {
      auto whole = sim.domain.template gather_simulation<typename Sim::single_process>(sim);
      if (sim.domain.rank() == 0) f(whole);
      sim.domain.barrier();
      return;
    }
  }
  f(sim);
}

}  // namespace rheodem::parallel
