// rheodem/contact/force_loop.hpp — the particle–particle force loop: neighbour iteration, images,
// the pair geometry, Newton's third law, history bookkeeping and (on sampling steps only) the
// per-contact record the stress measurements need. The physics is the law's (contact/law.hpp);
// this file only computes what the law asks for (its flags: tangential velocities, spins) and
// compiles out the rest: no history array for frictionless laws without OP tracking, no torque
// for laws without a tangential force, no sample writes unless `Sample`.
//
// Two kinds of evaluation (the template bool Commit of pair_forces):
//  * a time step's (Commit = true): each interacting contact's history advances by dt × its
//    contact-point velocity over the step, its age by dt, its stuck flag is set, and the record of
//    a contact that has ended is cleared;
//  * evaluate-only (Commit = false; initialisation and re-sampling): the forces of the current
//    state with the stored history, and no contact record is written — so any number of such
//    evaluations leave the state as it was (LAMMPS' setup evaluation does not advance the
//    history either).
//
// Two iteration strategies over the same law: the scalar body (here), and the batched loop
// (contact/detail/batched_pairs.hpp), which evaluates W contacts at once in SIMD lanes for laws
// that are `vectorizable` (the law's one evaluate template instantiated for lanes::basic_real<W>;
// the instruction set is chosen in contact/detail/isa.hpp). The pair kinematics both use is
// contact/detail/pair_kinematics.hpp, the wall loop contact/wall_loop.hpp. Both give the same bits.
//
// Threads: each thread accumulates over a static block of i, thread 0 into the output arrays,
// the others into their own force/torque buffers, which are then added in thread order: a run is
// bit-reproducible for a given thread count and differs between thread counts only by the
// round-off of that final sum.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "rheodem/contact/contact_sample.hpp"
#include "rheodem/contact/detail/batched_pairs.hpp"
#include "rheodem/contact/detail/isa.hpp"
#include "rheodem/contact/detail/pair_kinematics.hpp"
#include "rheodem/contact/lanes.hpp"
#include "rheodem/contact/law.hpp"
#include "rheodem/core/parallel.hpp"
#include "rheodem/core/particles.hpp"
#include "rheodem/neighbor/pair_history.hpp"
#include "rheodem/neighbor/verlet_list.hpp"

namespace rheodem::contact {

/// Per-thread scratch reused between steps (no allocation per step once sized). Thread 0 adds
/// into the output arrays directly; threads 1.. each have a buffer, which the thread zeroes
/// itself at the start of the parallel region (not the master, serially, for all of them).
struct force_scratch {
  std::vector<std::vector<vec3>> force, torque;
  std::vector<double> max_overlap;
  void size_for(int threads, std::size_t n) {
    force.resize(threads);
    torque.resize(threads);
    max_overlap.assign(threads, 0.0);
    for (int t = 1; t < threads; ++t) {
      force[t].resize(n);
      torque[t].resize(n);
    }
  }
};

/// The same law with its lanes form hidden: the force loop then takes its scalar path. The
/// reference the batched path is tested and benchmarked against.
template <class Law>
struct scalar_path : Law {
  static constexpr bool vectorizable = false;
};

namespace loop_detail {

/// pair_forces with sampling as a run-time switch (samples == nullptr: none written), so that a
/// user TU compiles each copy of the loop once rather than once with and once without samples.
/// The kind of evaluation, `commit` (a time step's), is std::true_type or std::false_type where
/// the scalar body is the law's hot path (a law without lanes: two instantiations, no test per
/// contact), and a run-time bool where the batched loop runs the time steps (the scalar body
/// then serves the rare evaluate-only passes and a CPU without AVX2, compiled once, not twice).
template <bool SeparateStep, class Law, class Commit, class Boundary, class Record>
double pair_forces_run(const Commit commit, particles& p, const neighbor::verlet_list& nl, std::vector<Record>& records,
                       std::vector<contact_sample>* const samples, const typename Law::params& prm,
                       const Boundary& box, double dt, step_motion step, vec3* force_out, vec3* torque_out,
                       force_scratch& scratch) {
  static_assert(contact_law<Law>, "the contact law does not satisfy the contract of contact/law.hpp");
  using loop_detail::branch;
  using loop_detail::listed_pair;
  constexpr bool keep_records = Record::stores;
  // A time step with records writes them (ages, stuck flags, ended contacts); `commit` is tested
  // only where the records exist (if constexpr (keep_records)), and is a constant but for a law
  // with lanes (see above).
  constexpr bool tangential = Law::has_tangential;
  constexpr bool spin = law_detail::uses_spin<Law>();
  [[maybe_unused]] constexpr bool extra = law_detail::extra_torques<Law>();
  static_assert(!law_detail::reaches_beyond_contact<Law>() || keep_records,
                "a law that reaches beyond contact needs contact records (their touching flag)");
  const double dt_history = commit ? dt : 0.0;  // evaluate-only: the stored history as it is
  [[maybe_unused]] const vec3* const vs = step.velocity;
  [[maybe_unused]] const vec3* const ws = step.omega;
  const std::size_t n = p.size();
  const int nt = std::min<int>(parallel::max_threads(), static_cast<int>(std::max<std::size_t>(n / 256, 1)));
  if (nt > 1) scratch.size_for(nt, n);
  double max_ov = 0;

  const auto shift = loop_detail::image_shifts(box);
  const vec3* const x = p.position.data();
  const vec3* const v = p.velocity.data();
  [[maybe_unused]] const vec3* const w = p.omega.data();
  const double* const radius = p.radius.data();
  const double* const mass = p.mass.data();
  const std::uint32_t* const partner = nl.partner.data();
  const pair_image* const image = nl.image.data();
  contact_sample* const smp_out = samples ? samples->data() : nullptr;
  const auto flow = box.streaming();

  // (a generic lambda: compiled only where the scalar path is taken)
  auto body = [&](auto i_begin, std::size_t i_end, vec3* F, vec3* T) {
    double mo = 0;
    for (std::size_t i = i_begin; i < i_end; ++i) {
      const vec3 xi = x[i], vi = v[i];
      const double ai = radius[i], mi = mass[i];
      [[maybe_unused]] const vec3 wi = w[i];
      vec3 fi{}, ti{};
      for (std::uint32_t k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
        const std::uint32_t j = partner[k];
        const listed_pair pair = branch(xi, ai, x, radius, shift.data(), image, j, k);
        const vec3& r = pair.r;
        const double rsum = pair.rsum;
        bool active;
        if constexpr (keep_records) active = loop_detail::interacting<Law>(pair, records[k], prm, ai, radius[j]);
        else active = pair.touching();
        if (!active) {
          // A record not interacting is the default record (scatter and this reset keep it so):
          // only a contact that has just ended needs clearing.
          if constexpr (keep_records)
            if (commit && records[k].touching) records[k] = Record{};
          if (smp_out) smp_out[k] = {};
          continue;
        }
        const vec3 vij = vi - v[j] + flow.relative_velocity(r);
        geometry g = loop_detail::normal_geometry(pair, ai, radius[j], mi, mass[j], vij);
        if constexpr (tangential) {
          g.vt = vij - g.vn * g.n - cross(ai * wi + radius[j] * w[j], g.n);
          if constexpr (SeparateStep)
            g.vt_step = loop_detail::step_tangential<true>(flow, r, g.n, dt, vs[i] - vs[j], ai * ws[i] + radius[j] * ws[j],
                                                           g.vt, vi - v[j]);
          else
            g.vt_step = loop_detail::step_tangential<false>(flow, r, g.n, dt, {}, {}, g.vt, vi - v[j]);
        }
        if constexpr (spin) {
          g.wrel = wi - w[j];
          if constexpr (SeparateStep) g.wrel_step = ws[i] - ws[j];
          else g.wrel_step = g.wrel;
        }
        typename Law::template history<double> scratch_history{};
        auto& h = [&]() -> typename Law::template history<double>& {
          if constexpr (keep_records) {
            if (commit) return records[k].history();
            return scratch_history = records[k].history();
          } else {
            return scratch_history;
          }
        }();
        const force_pair fp = Law::evaluate(prm, g, h, dt_history);
        if constexpr (keep_records)
          if (commit) {
            records[k].touching = true;
            if constexpr (Record::tracked) {
              records[k].age += dt;
              records[k].stuck = fp.stuck;
            }
          }
        const vec3 f = fp.fn + fp.ft;
        fi += f;
        F[j] -= f;
        [[maybe_unused]] vec3 tqi{}, tqj{};
        if constexpr (tangential) {
          tqi = fp.total_torque_i(g.n, extra), tqj = fp.total_torque_j(g.n, extra);
          ti += tqi;
          T[j] += tqj;
        }
        if (smp_out) smp_out[k] = {r, fp.fn, fp.ft, tqi, tqj};
        mo = std::max(mo, g.delta / rsum);
      }
      F[i] += fi;
      if constexpr (tangential) T[i] += ti;
    }
    return mo;
  };

  // The batched path (lanes.hpp) where the law is vectorizable; else the scalar body.
  [[maybe_unused]] const lanes_kernel kernel = batched_kernel();
  // Evaluate-only passes (initialisation, re-sampling: rare) take the scalar body, which gives the
  // batched loop's bits without FMA (and round-off-close ones with it), so each user TU compiles
  // the batched loop once (about a second each, docs/performance.md): at its native width, or in
  // a baseline x86-64 build for AVX2 only, the scalar body standing in on a CPU without AVX2.
  auto run = [&](std::size_t b, std::size_t e, vec3* F, vec3* T) {
#if RHEODEM_HAS_LANES
    if constexpr (law_detail::vectorizable<Law>())
      if (commit) {
#if RHEODEM_LANES_DISPATCH
        if (kernel == lanes_kernel::avx2)
          return batched_pairs_avx2<true, SeparateStep, Law>(p, nl, records, samples, prm, box, dt, step,
                                                             shift.data(), b, e, F, T);
#else
        return batched_pairs_native<true, SeparateStep, Law>(p, nl, records, samples, prm, box, dt, step,
                                                             shift.data(), b, e, F, T);
#endif
      }
#endif
    return body(std::size_t{b}, e, F, T);
  };
  if (nt == 1) {
    max_ov = run(0, n, force_out, torque_out);
  } else {
#pragma omp parallel num_threads(nt)
    {
      const int t = parallel::thread_id();
      const std::size_t b = n * t / nt, e = n * (t + 1) / nt;
      vec3* F = force_out;
      vec3* T = torque_out;
      if (t > 0) {
        F = scratch.force[t].data(), T = scratch.torque[t].data();
        std::fill_n(F, n, vec3{});
        std::fill_n(T, n, vec3{});
      }
      scratch.max_overlap[t] = run(b, e, F, T);
    }
    // Thread order, so a run is bit-reproducible for a given thread count.
#pragma omp parallel for schedule(static) num_threads(nt)
    for (std::size_t i = 0; i < n; ++i)
      for (int t = 1; t < nt; ++t) {
        force_out[i] += scratch.force[t][i];
        torque_out[i] += scratch.torque[t][i];
      }
    for (int t = 0; t < nt; ++t) max_ov = std::max(max_ov, scratch.max_overlap[t]);
  }
  return max_ov;
}
}  // namespace loop_detail

/// Particle–particle forces, added to force_out / torque_out (arrays of p.size()). Sample: each
/// listed pair's contact_sample is written too (zero for a pair not touching). Commit: a time
/// step's evaluation, or evaluate-only (see the header comment). SeparateStep: the history
/// advances with step.velocity/omega (the drift velocities) rather than p.velocity/omega.
/// Returns the largest δ/d seen.
template <bool Sample, bool Commit, bool SeparateStep, class Law, class Boundary, class Record>
double pair_forces(particles& p, const neighbor::verlet_list& nl, std::vector<Record>& records,
                   std::vector<contact_sample>& samples, const typename Law::params& prm,
                   const Boundary& box, double dt, step_motion step, vec3* force_out, vec3* torque_out,
                   force_scratch& scratch) {
  std::vector<contact_sample>* const out = Sample ? &samples : nullptr;
  if constexpr (RHEODEM_HAS_LANES && law_detail::vectorizable<Law>())
    return loop_detail::pair_forces_run<SeparateStep, Law>(Commit, p, nl, records, out, prm, box, dt, step, force_out,
                                                           torque_out, scratch);
  else
    return loop_detail::pair_forces_run<SeparateStep, Law>(std::bool_constant<Commit>{}, p, nl, records, out, prm, box,
                                                           dt, step, force_out, torque_out, scratch);
}

}  // namespace rheodem::contact