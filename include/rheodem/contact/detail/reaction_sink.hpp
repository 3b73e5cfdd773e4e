// rheodem/contact/detail/reaction_sink.hpp — where one thread of the force loop puts a pair's
// reaction (−F and the torque on j, Newton's third law). The half list visits each pair once, from
// its row i, and lists only partners j > i; the rows are split into one block per thread, and a
// thread owns the force and torque of the particles of its block. A reaction on a particle of the
// thread's own block is added in place; one on a particle of a later block (pairs across the block
// boundaries, and across the periodic boundary that the spatial order puts at the two ends) is
// kept, in the order the pairs came, and added by that block's thread once all threads are
// through. So no thread writes another's particles during the loop, no buffer of size N is zeroed
// or reduced, and the sums are in an order fixed by the thread count: a run is bit-reproducible
// for a given thread count.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rheodem/core/vec3.hpp"

namespace rheodem::contact::loop_detail {

/// A reaction on a particle of a later block: added to F[j] and T[j] by j's thread.
struct deferred_reaction {
  vec3 force, torque;
  std::uint32_t j;
};

/// The output of one thread: F and T (the whole arrays), the end of the thread's block (a
/// partner j > i is in the block exactly when j < own_end), and room for the deferred reactions:
/// at least one slot per listed pair of the block whose partner lies beyond it (force_scratch
/// counts them once per list), so a deferral is a plain store. One thread: own_end is the
/// particle count, and nothing is deferred.
struct reaction_sink {
  vec3* F;
  vec3* T;
  std::size_t own_end;
  deferred_reaction* later;
  std::size_t deferred = 0;

  /// F_j −= f and (Tangential) T_j += t, now or deferred. F_j + (−f) is F_j − f exactly, so the
  /// deferred and the direct form give the same bits.
  template <bool Tangential>
  [[gnu::always_inline]] void react(std::uint32_t j, const vec3& f, [[maybe_unused]] const vec3& t) {
    if (j < own_end) [[likely]] {
      F[j] -= f;
      if constexpr (Tangential) T[j] += t;
    } else {
      later[deferred++] = {-f, Tangential ? t : vec3{}, j};
    }
  }
};

}  // namespace rheodem::contact::loop_detail
