// rheodem/parallel/slab_domain.hpp — the MPI decomposition into P slabs along one axis: the
// grid_domain (parallel/grid_domain.hpp) with one axis cut and the others whole.
//
//   sim_t s;  s.domain = parallel::slab_domain(MPI_COMM_WORLD, 2);  // slabs along z
#pragma once

#include "rheodem/parallel/grid_domain.hpp"

namespace rheodem::parallel {

class slab_domain : public grid_domain {
public:
  slab_domain() : grid_domain(MPI_COMM_WORLD, along(2)) {}
  /// Slabs of `comm`'s ranks along `axis` (0, 1 or 2).
  explicit slab_domain(MPI_Comm comm, int axis = 2) : grid_domain(comm, along(axis)), axis_(axis) {}

  int axis() const noexcept { return axis_; }
  /// Leave `axis` uncut, as grid_domain::keep_whole does for a free entry (the Couette slice's z:
  /// the ranks above the bed would own nothing): slabs along it are turned to x (to y if it is x),
  /// where every rank then holds an equal share; slabs along another axis are kept. Before the
  /// first rebuild.
  void keep_whole(int axis) {
    if (axis < 0 || axis > 2) throw domain_error("slab_domain keep_whole axis", axis, "0, 1 or 2");
    if (axis_ == axis) *this = slab_domain(communicator(), axis == 0 ? 1 : 0);
  }

private:
  static std::array<int, 3> along(int axis) {
    if (axis < 0 || axis > 2) throw domain_error("slab_domain axis", axis, "0, 1 or 2");
    std::array<int, 3> d{1, 1, 1};
    d[axis] = 0;  // all the ranks
    return d;
  }
  int axis_ = 2;
};

}  // namespace rheodem::parallel
