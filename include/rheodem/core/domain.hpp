// rheodem/core/domain.hpp — the process layout a simulation runs on.
//
// A simulation's fifth policy says which particles this process owns and how it learns about the
// others. single_domain (the default) is one process that owns everything: its reductions are the
// identity and its hooks compile away. parallel/grid_domain.hpp is the MPI decomposition; it
// provides the same reductions over ranks plus the hooks the simulation calls at a rebuild
// (drop ghosts, migrate, make ghosts) and every other step (refresh ghosts).
#pragma once

#include <concepts>
#include <cstddef>

namespace rheodem {

struct single_domain {
  static constexpr bool distributed = false;
  static constexpr bool any(bool b) noexcept { return b; }
  static constexpr double max(double x) noexcept { return x; }
  static constexpr double sum(double x) noexcept { return x; }
  /// Element-wise sums over processes, in place: nothing to add for one.
  static constexpr void sum_in_place(double*, std::size_t) noexcept {}
};

/// What every domain provides (a distributed one also provides the hooks named in
/// parallel/grid_domain.hpp, checked where the simulation calls them).
template <class D>
concept domain = requires(const D& d, bool b, double x) {
  { D::distributed } -> std::convertible_to<bool>;
  { d.any(b) } -> std::convertible_to<bool>;
  { d.max(x) } -> std::convertible_to<double>;
  { d.sum(x) } -> std::convertible_to<double>;
};

}  // namespace rheodem
