// rheodem/contact/for_each_contact.hpp — visiting the contacts of a simulation outside the force
// loop (measurements, the energy audit, output, initialisation, diagnostics, the history table).
// The kernel is the caller's; the iteration (the neighbour list's CSR arrays, image shifts, the
// records, the samples) is here, once, in the manner of Cabana's neighbour helpers. There are
// three kinds of visit, each with one definition of "interacting":
//
//   for_each_contact(sim, [&](std::size_t i, std::size_t j, std::size_t k, const geometry& g) {…});
//   for_each_wall_contact(sim, [&](std::size_t i, std::size_t w, const geometry& g) {…});
//       the current state, with the force loop's own touching predicate (contact/touching.hpp): a
//       listed pair interacts when it overlaps (δ > 0) or, for a law that reaches beyond contact,
//       when its record says it was interacting and it has not separated by more than the law's
//       range (contact/law.hpp);
//   for_each_sampled_contact(sim, [&](std::size_t i, std::size_t j, std::size_t k, const auto& smp) {…});
//   for_each_sampled_wall_contact(sim, [&](std::size_t i, std::size_t w, const auto& smp) {…});
//       the contacts of the last sampling evaluation (sim.samples, sim.wall_samples:
//       advance<true>() or refresh_samples()), as the force loop marked them (sample_interacts);
//   for_each_touching_record(sim, [&](std::size_t i, std::size_t j, std::size_t k, const auto& rec) {…});
//       the contacts whose record is touching: those of the last committed step (advance()), with
//       their history, age and stuck flag.
//
// k is the pair's index in sim.nlist (and sim.records, sim.samples); geometry holds n, δ, d, a_i,
// a_j and m_eff (no velocities: the callers that need them read the particles). Serial, in the
// list's order, so sums over contacts are reproducible (and equal to the loops they replaced).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "rheodem/contact/law.hpp"
#include "rheodem/contact/touching.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/core/vec3.hpp"
#include "rheodem/neighbor/pair_history.hpp"

namespace rheodem::contact {

template <class Sim, class F>
void for_each_contact(const Sim& s, F&& f) {
  using Law = typename Sim::law_type;
  const auto& p = s.parts;
  const std::size_t n = p.size();
  if (s.nlist.particle_count() != n) return;  // no list yet (before initialize)
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = s.nlist.offsets[i]; k < s.nlist.offsets[i + 1]; ++k) {
      const std::uint32_t j = s.nlist.partner[k];
      const vec3 r = p.position[i] - (p.position[j] + s.box.image_shift(s.nlist.image[k]));
      const double rsum = p.radius[i] + p.radius[j], r2 = norm2(r);
      if (!pair_interacts<Law>(r2, rsum, s.contact, p.radius[i], p.radius[j],
                               [&] { return k < s.records.size() && s.records[k].touching; }))
        continue;
      const double dist = std::sqrt(r2);
      geometry g{};
      g.n = (1.0 / dist) * r;
      g.delta = rsum - dist;
      g.d = rsum;
      g.ai = p.radius[i];
      g.aj = p.radius[j];
      g.meff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
      f(i, static_cast<std::size_t>(j), static_cast<std::size_t>(k), static_cast<const geometry&>(g));
    }
}

template <class Sim, class F>
void for_each_wall_contact(const Sim& s, F&& f) {
  using Law = typename Sim::law_type;
  if constexpr (Sim::n_walls > 0) {
    const auto& p = s.parts;
    for (std::size_t i = 0; i < p.n_owned(); ++i)  // ghosts meet the walls on their own ranks
      for (std::size_t w = 0; w < Sim::n_walls; ++w) {
        const auto& wall = s.walls[w];
        const double ai = p.radius[i], delta = ai - wall.gap(p.position[i]);
        if (!wall_interacts<Law>(delta, wall.params, ai,
                                 [&] { return i < s.wall_records.size() && s.wall_records[i][w].touching; }))
          continue;
        const geometry g = wall_geometry(wall, ai, p.mass[i], delta);
        f(i, w, g);
      }
  }
}

/// Whether a sample written by the force loop (contact_sample, contact/force_loop.hpp) is an
/// interacting contact. The loops zero the sample of every pair (and wall contact) not interacting
/// and store r_ij (a wall contact: gap × normal) for every interacting one, so r ≠ 0 is the test.
/// Not the forces: they can vanish on an interacting contact (JKR at its force zero, a linear
/// spring cancelled by its dashpot).
template <class Sample>
[[gnu::always_inline]] inline bool sample_interacts(const Sample& smp) noexcept {
  return norm2(smp.r) != 0;
}

/// The contacts of the last sampling evaluation: f(i, j, k, sample) for every listed pair whose
/// sample interacts. The samples must belong to the current list (configuration_error if not: run
/// advance<true>() or refresh_samples() after the last rebuild).
template <class Sim, class F>
void for_each_sampled_contact(const Sim& s, F&& f) {
  const auto& nl = s.nlist;
  if (s.samples.size() != nl.size())
    throw configuration_error("contact samples do not match the neighbour list: sample with advance<true>() or refresh_samples()");
  for (std::size_t i = 0; i < nl.particle_count(); ++i)
    for (std::uint32_t k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      const auto& smp = s.samples[k];
      if (!sample_interacts(smp)) continue;
      f(i, static_cast<std::size_t>(nl.partner[k]), static_cast<std::size_t>(k), smp);
    }
}

/// The particle–wall contacts of the last sampling evaluation: f(i, w, sample), by particle, then
/// wall (the order of the wall loop).
template <class Sim, class F>
void for_each_sampled_wall_contact(const Sim& s, F&& f) {
  if constexpr (Sim::n_walls > 0) {
    if (s.wall_samples.size() != s.parts.size())
      throw configuration_error("wall contact samples do not match the particles: sample with advance<true>() or refresh_samples()");
    for (std::size_t i = 0; i < s.parts.n_owned(); ++i)  // a ghost's row is its owner's to fill
      for (std::size_t w = 0; w < Sim::n_walls; ++w) {
        const auto& smp = s.wall_samples[i][w];
        if (sample_interacts(smp)) f(i, w, smp);
      }
  }
}

/// The contacts of the last committed step (their records say touching): f(i, j, k, record).
template <class Sim, class F>
void for_each_touching_record(const Sim& s, F&& f) {
  neighbor::for_each_touching_record(s.nlist, s.records, static_cast<F&&>(f));
}

}  // namespace rheodem::contact
