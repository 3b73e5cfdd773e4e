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
// Threads: each thread takes a block of rows with about equal numbers of listed pairs and owns the
// forces of the particles in its block; a reaction on another block's particle is deferred and
// added by that block's thread after the loop (detail/reaction_sink.hpp). A run is
// bit-reproducible for a given thread count and differs between thread counts only by the order
// of those sums.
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
#include "rheodem/contact/detail/reaction_sink.hpp"
#include "rheodem/contact/lanes.hpp"
#include "rheodem/contact/law.hpp"
#include "rheodem/core/parallel.hpp"
#include "rheodem/core/particles.hpp"
#include "rheodem/neighbor/pair_history.hpp"
#include "rheodem/neighbor/verlet_list.hpp"

namespace rheodem::contact {

/// Per-thread scratch reused between steps: each thread's block of rows and its room for deferred
/// reactions (detail/reaction_sink.hpp). Both follow from the neighbour list alone, so they are
/// laid out again only when the list (its build count), the particle count or the thread count
/// changes: once per rebuild. The room only grows, so steps between rebuilds do not allocate.
struct force_scratch {
  std::vector<std::size_t> block;  // thread t owns rows and particles [block[t], block[t + 1])
  std::vector<std::vector<loop_detail::deferred_reaction>> later;
  std::vector<std::size_t> deferred;  // how many of later[t] the last evaluation filled
  std::vector<double> max_overlap;
  bool recount = false;  // the blocks changed: each thread sizes its room in the loop

  /// Blocks of about equal numbers of listed pairs (the work), the last one ending at n (the
  /// ghost rows of a distributed run, which hold no pairs, fall to it).
  void size_for(int threads, const neighbor::verlet_list& nl, std::size_t n) {
    recount = false;
    // (the arrays' addresses too: a list whose arrays were replaced, as a checkpoint restore does,
    // is another list even with the same build count)
    const key now{&nl, nl.offsets.data(), nl.partner.data(), nl.builds, nl.partner.size(), n, threads};
    if (now == key_) return;
    key_ = now;
    recount = true;
    later.resize(threads);
    deferred.assign(threads, 0);
    max_overlap.assign(threads, 0.0);
    block.assign(threads + 1, 0);
    const std::size_t rows = std::min(n, nl.offsets.empty() ? std::size_t{0} : nl.offsets.size() - 1);
    const std::uint64_t total = rows ? nl.offsets[rows] : 0;
    for (int t = 1; t < threads; ++t) {
      const std::uint64_t target = total * static_cast<std::uint64_t>(t) / static_cast<std::uint64_t>(threads);
      block[t] = static_cast<std::size_t>(
          std::lower_bound(nl.offsets.begin(), nl.offsets.begin() + static_cast<std::ptrdiff_t>(rows) + 1, target) -
          nl.offsets.begin());
      block[t] = std::max(block[t], block[t - 1]);
    }
    block[threads] = n;
  }
  /// Thread t's room: one slot per listed pair of its block with a partner beyond the block.
  void size_room(int t, const neighbor::verlet_list& nl) {
    if (t + 1 == static_cast<int>(later.size())) return;  // the last block has no later one
    const std::size_t b = block[t], e = block[t + 1];
    std::size_t cross = 0;
    for (std::uint32_t k = nl.offsets[b]; k < nl.offsets[e]; ++k) cross += nl.partner[k] >= e;
    if (later[t].size() < cross) later[t].resize(cross);
  }

private:
  struct key {
    const void *list = nullptr, *offsets = nullptr, *partner = nullptr;
    std::size_t builds = 0, pairs = 0, n = 0;
    int threads = 0;
    bool operator==(const key&) const = default;
  } key_;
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
  if (nt > 1) scratch.size_for(nt, nl, n);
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
  auto body = [&](auto i_begin, std::size_t i_end, reaction_sink& out) {
    vec3* const F = out.F;
    [[maybe_unused]] vec3* const T = out.T;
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
        [[maybe_unused]] vec3 tqi{}, tqj{};
        if constexpr (tangential) {
          tqi = fp.total_torque_i(g.n, extra), tqj = fp.total_torque_j(g.n, extra);
          ti += tqi;
        }
        out.react<tangential>(j, f, tqj);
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
  auto run = [&](std::size_t b, std::size_t e, reaction_sink& out) {
#if RHEODEM_HAS_LANES
    if constexpr (law_detail::vectorizable<Law>())
      if (commit) {
#if RHEODEM_LANES_DISPATCH
        if (kernel == lanes_kernel::avx2)
          return batched_pairs_avx2<true, SeparateStep, Law>(p, nl, records, samples, prm, box, dt, step,
                                                             shift.data(), b, e, out);
#else
        return batched_pairs_native<true, SeparateStep, Law>(p, nl, records, samples, prm, box, dt, step,
                                                             shift.data(), b, e, out);
#endif
      }
#endif
    return body(std::size_t{b}, e, out);
  };
  // Each thread zeroes its own block's forces: a serial zeroing would leave every cache line of the
  // other blocks to be fetched back from the master's core (measured: 1.43× instead of ≈ 1.7× on
  // two threads).
  if (nt == 1) {
    std::fill_n(force_out, n, vec3{});
    std::fill_n(torque_out, n, vec3{});
    reaction_sink out{force_out, torque_out, n, nullptr};
    max_ov = run(0, n, out);
  } else {
    // One block per thread; a team smaller than asked for (a call from inside a parallel region,
    // OMP_DYNAMIC) takes several blocks per thread, with the same results.
#pragma omp parallel num_threads(nt)
    {
      const int got = parallel::num_threads();
      for (int t = parallel::thread_id(); t < nt; t += got) {
        const std::size_t b = scratch.block[t], e = scratch.block[t + 1];
        if (scratch.recount) scratch.size_room(t, nl);
        std::fill(force_out + b, force_out + e, vec3{});
        std::fill(torque_out + b, torque_out + e, vec3{});
        reaction_sink out{force_out, torque_out, e, scratch.later[t].data()};
        scratch.max_overlap[t] = run(b, e, out);
        scratch.deferred[t] = out.deferred;
      }
#pragma omp barrier
      // The reactions the earlier blocks left on this block's particles, in block order.
      for (int t = parallel::thread_id(); t < nt; t += got) {
        const std::size_t b = scratch.block[t], e = scratch.block[t + 1];
        for (int s = 0; s < t; ++s) {
          const deferred_reaction* const r = scratch.later[s].data();
          for (std::size_t q = 0; q < scratch.deferred[s]; ++q)
            if (r[q].j >= b && r[q].j < e) {
              force_out[r[q].j] += r[q].force;
              if constexpr (tangential) torque_out[r[q].j] += r[q].torque;
            }
        }
      }
    }
    for (int t = 0; t < nt; ++t) max_ov = std::max(max_ov, scratch.max_overlap[t]);
  }
  return max_ov;
}
}  // namespace loop_detail

/// Particle–particle forces, written to force_out / torque_out (arrays of p.size(); they are
/// overwritten, each thread zeroing the block it owns). Sample: each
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