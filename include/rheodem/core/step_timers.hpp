// rheodem/core/step_timers.hpp — where a step's time goes, per pass, as LAMMPS' "MPI task timing
// breakdown" reports it: a scene compiled with features<scene_features{.timing = true}> adds the
// seconds of each pass of simulation::advance() to sim.timers (docs/performance.md uses it to set
// rheodem's breakdown beside LAMMPS' Pair / Neigh / Modify rows). Without the feature the member
// is an empty type and advance() reads no clock.
//
// The clock is POSIX CLOCK_MONOTONIC (std::timespec_get's wall clock elsewhere), not <chrono>:
// that header alone costs about 0.7 s of every translation unit (measured with g++ 12), for five
// reads per step. A read costs ≈ 20 ns, i.e. < 0.1 % of a step above ≈ 100 particles.
#pragma once

#include <cstdint>
#include <ctime>

namespace rheodem {

namespace detail {
inline double monotonic_seconds() noexcept {
  timespec ts{};
#if defined(CLOCK_MONOTONIC)
  clock_gettime(CLOCK_MONOTONIC, &ts);
#else
  std::timespec_get(&ts, TIME_UTC);
#endif
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace detail

/// Seconds spent in each pass of simulation::advance() since the last clear().
struct step_timers {
  double integrate = 0;      // the integrator's passes before and after the forces, the box's and walls' motion
  double rebuild_check = 0;  // the neighbour list's displacement test
  double neighbour = 0;      // rebuilds: wrap, spatial sort, list build, contact-history carry-over
  double force = 0;          // the contact force loop (particle pairs and walls), samples included
  double guard = 0;          // the blow-up guards (check_step, check_finite)
  std::uint64_t steps = 0;
  std::uint64_t rebuilds = 0;

  double total() const noexcept { return integrate + rebuild_check + neighbour + force + guard; }
  void clear() noexcept { *this = step_timers{}; }
};

namespace detail {
// The simulation's member: step_timers with the feature, nothing without (no clock is read).
template <bool On> struct maybe_step_timers {
  static constexpr bool enabled = false;
};
template <> struct maybe_step_timers<true> : step_timers {
  static constexpr bool enabled = true;
};
}  // namespace detail

}  // namespace rheodem
