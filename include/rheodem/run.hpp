// rheodem/run.hpp — the run loop and its observers (in the manner of Boost.Odeint's observers).
//
//   measure::sampler<Sim> sample;  measure::time_average avg;
//   rheodem::run(sim, n_steps,
//                rheodem::sample_every(10, [&](const Sim& s) { avg.add(sample(s)); }),
//                rheodem::every_seconds(2.0, [&](const Sim& s) { report_progress(s); }));
//
// An observer is a plain callable f(const Sim&) with a trigger. `every(n, f)` and
// `every_seconds(t, f)` only look at the state; `sample_every(n, f)` also needs the per-contact
// forces and branch vectors of that step, so on the steps where it fires — and only there — the
// loop calls sim.advance<true>(), which fills sim.samples; every other step runs advance<false>()
// and pays nothing for measurements. With no observers (or only null_observer) the loop is the
// bare advance<false>() loop. Observers are called after the step, with sim.step already counted.
#pragma once

#include <array>
#include <cstdint>
#include <ctime>
#include <type_traits>
#include <utility>

namespace rheodem {

namespace detail {
/// Seconds of wall time from an arbitrary origin (std::timespec_get: <chrono> would cost every
/// user TU half a second of compile time for this one clock).
inline double wall_seconds() noexcept {
  std::timespec t{};
  std::timespec_get(&t, TIME_UTC);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
}  // namespace detail

/// The observer that never fires (selects the fast path at compile time).
struct null_observer {
  static constexpr bool needs_samples = false;
  static constexpr bool due(std::uint64_t) noexcept { return false; }
  template <class Sim>
  void operator()(const Sim&) const noexcept {}
};

/// Fires when the step count is a multiple of n (n = 0: never).
template <class F, bool NeedsSamples>
struct every_n_steps {
  static constexpr bool needs_samples = NeedsSamples;
  std::uint64_t n;
  F f;
  bool due(std::uint64_t step) const noexcept { return n != 0 && step % n == 0; }
  template <class Sim>
  void operator()(const Sim& s) { f(s); }
};

/// An observer of the state every n steps (no per-contact samples).
template <class F>
every_n_steps<std::decay_t<F>, false> every(std::uint64_t n, F&& f) { return {n, std::forward<F>(f)}; }

/// An observer that needs this step's per-contact samples (stress, order parameter), every n steps.
template <class F>
every_n_steps<std::decay_t<F>, true> sample_every(std::uint64_t n, F&& f) { return {n, std::forward<F>(f)}; }

/// Fires at most once per `seconds` of wall time (the clock is read every `check_every` steps),
/// e.g. for progress reports. The first call comes `seconds` after construction.
template <class F>
struct every_seconds_observer {
  static constexpr bool needs_samples = false;
  double seconds;
  std::uint64_t check_every;
  F f;
  double last = detail::wall_seconds();
  bool due(std::uint64_t step) {
    if (check_every == 0 || step % check_every != 0) return false;
    const double now = detail::wall_seconds();
    if (now - last < seconds) return false;
    last = now;
    return true;
  }
  template <class Sim>
  void operator()(const Sim& s) { f(s); }
};
template <class F>
every_seconds_observer<std::decay_t<F>> every_seconds(double seconds, F&& f, std::uint64_t check_every = 256) {
  return {seconds, check_every, std::forward<F>(f)};
}

struct run_report {
  std::uint64_t steps = 0;
  double wall_seconds = 0;     // of the stepping loop, observers included
  std::uint64_t sampled_steps = 0;  // steps run with per-contact sampling
};

/// Advance sim by n_steps, calling the observers when they are due. Observers are taken by
/// reference (lvalues) or moved in (temporaries); their state persists across calls only for
/// lvalues.
template <class Sim, class... Observers>
run_report run(Sim& sim, std::uint64_t n_steps, Observers&&... obs) {
  run_report rep;
  const double t0 = detail::wall_seconds();
  constexpr bool bare = (std::is_same_v<std::decay_t<Observers>, null_observer> && ...);
  if constexpr (bare) {
    for (std::uint64_t k = 0; k < n_steps; ++k) sim.template advance<false>();
  } else {
    for (std::uint64_t k = 0; k < n_steps; ++k) {
      const std::uint64_t next = sim.step + 1;
      const std::array<bool, sizeof...(Observers)> fire{obs.due(next)...};
      bool sample = false;
      {
        std::size_t q = 0;
        ((sample = sample || (std::decay_t<Observers>::needs_samples && fire[q]), ++q), ...);
      }
      if (sample) {
        sim.template advance<true>();
        ++rep.sampled_steps;
      } else {
        sim.template advance<false>();
      }
      std::size_t q = 0;
      ((fire[q++] ? obs(std::as_const(sim)) : void()), ...);
    }
  }
  rep.steps = n_steps;
  rep.wall_seconds = detail::wall_seconds() - t0;
  return rep;
}

}  // namespace rheodem
