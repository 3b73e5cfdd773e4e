// rheodem/neighbor/pair_history.hpp — persistent per-contact state, keyed by the unordered pair
// of particle ids.
//
// In the hot loop the state of a contact lives in an array parallel to the Verlet list (entry k
// of the list ↔ record k): no hashing per contact. When the list is rebuilt (particles re-sorted,
// images changed), the touching records are first gathered into a table keyed by the pair's
// smaller id (CSR over ids, a short linear scan for the larger id) and then scattered into the
// new list. So the history survives rebuilds, re-sorting and image changes, and can be written to
// and read from a checkpoint as (id_a, id_b, record) triples. Records are stored as seen from the
// particle with the smaller id (u_t of id_a relative to id_b): a list entry (i, j) whose i has
// the larger id gets the reversed record, because a re-sort can swap which of the two is "i".
#pragma once

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "rheodem/core/particles.hpp"
#include "rheodem/neighbor/verlet_list.hpp"

namespace rheodem::neighbor {

/// Age and stuck flag, kept only when the order parameter is tracked.
template <bool TrackAge>
struct age_state {
  static constexpr bool tracked = false;
};
template <>
struct age_state<true> {
  static constexpr bool tracked = true;
  double age = 0;      // time since the contact started
  bool stuck = false;  // the last evaluation was below the Coulomb limit
};

/// One contact's state: the law's history (empty for frictionless laws), its age (if tracked),
/// and whether the pair is touching.
template <class History, bool TrackAge>
struct contact_record : History, age_state<TrackAge> {
  /// Whether anything needs storing per contact (a frictionless law without OP tracking: no).
  static constexpr bool stores = TrackAge || !std::is_empty_v<History>;
  bool touching = false;
  History& history() noexcept { return *this; }
  const History& history() const noexcept { return *this; }
  /// The same contact seen from the other particle (age and stuck flag are symmetric).
  contact_record reversed() const noexcept {
    contact_record r = *this;
    r.History::reverse();
    return r;
  }
};

template <class Record>
struct keyed_record {
  std::uint32_t id_a, id_b;  // id_a < id_b
  Record record;
};

/// The touching records of a neighbour list (CSR offsets/partner) and its parallel records:
/// f(i, j, k, record). Records not stored (a frictionless law without age tracking keeps none, or
/// the list has none yet) are visited as none touching.
template <class List, class Record, class F>
void for_each_touching_record(const List& nl, const std::vector<Record>& records, F&& f) {
  if (records.size() != nl.size()) return;
  for (std::size_t i = 0; i < nl.particle_count(); ++i)
    for (std::uint32_t k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      const Record& rec = records[k];
      if (!rec.touching) continue;
      f(i, static_cast<std::size_t>(nl.partner[k]), static_cast<std::size_t>(k), rec);
    }
}

/// The id-keyed table used across rebuilds (and by checkpoints).
///
/// A pair listed through two images (a periodic axis narrower than two cutoffs,
/// neighbor/verlet_list.hpp) has one contact per image under the same ids. Its entries are kept
/// for every listed image (a default record for one not touching) in the list's order, and told
/// apart on the way back: after a rebuild by the branch vector each image had (the same physical
/// vector before and after wrapping), in a checkpoint restart, where the list is restored as it
/// was, by their order. Pairs listed once take neither path, so their tables are as before.
template <class Record>
class pair_history_table {
public:
  /// Gather the touching records of `list` (whose local indices map to ids via p.id).
  void gather(const particles& p, const verlet_list& list, const std::vector<Record>& records) {
    gather_impl(p, list, records, no_branch, false);
  }
  /// The same, keeping each entry's branch vector for the rebuild's matching of multi-image pairs
  /// (only where the list can hold several images of a partner).
  template <class Boundary>
  void gather(const particles& p, const Boundary& box, const verlet_list& list, const std::vector<Record>& records) {
    gather_impl(p, list, records, branch_vector(p, box, list), list.lists_several_images());
  }

  /// Replace the table by explicit entries (checkpoint restart).
  void assign(std::vector<keyed_record<Record>> entries) {
    entries_ = std::move(entries);
    branch_.clear();
    index();
  }
  const std::vector<keyed_record<Record>>& entries() const noexcept { return entries_; }

  /// Fill records for a freshly built `list`: the stored state where the pair had one, else empty.
  /// Images of a multi-image pair are matched by their order (a restored list).
  void scatter(const particles& p, const verlet_list& list, std::vector<Record>& records) const {
    scatter_impl(p, list, records, no_branch, false, 0.0);
  }
  /// The same after a rebuild: images of a multi-image pair are matched by their branch vectors.
  template <class Boundary>
  void scatter(const particles& p, const Boundary& box, const verlet_list& list, std::vector<Record>& records) const {
    // Two images of one partner are a box length apart: half the shortest one tells them apart.
    const vec3 L = box.length();
    const double tol = 0.5 * std::min({L.x, L.y, L.z});
    scatter_impl(p, list, records, branch_vector(p, box, list), !branch_.empty(), tol * tol);
  }

  const Record* find(std::uint32_t a, std::uint32_t b) const noexcept {
    const std::size_t q = first(a, b);
    return q < entries_.size() ? &entries_[q].record : nullptr;
  }

private:
  /// Whether entry k of i's list shares its partner with a neighbouring entry (partners are
  /// sorted, so the images of one partner are adjacent).
  static bool multi_image(const verlet_list& list, std::size_t i, std::uint32_t k) noexcept {
    const std::uint32_t j = list.partner[k];
    return (k > list.offsets[i] && list.partner[k - 1] == j) || (k + 1 < list.offsets[i + 1] && list.partner[k + 1] == j);
  }

  /// The branch vector r_i − (r_j + image shift) of list entry k = (i, j), as the force loop forms it.
  template <class Boundary>
  static auto branch_vector(const particles& p, const Boundary& box, const verlet_list& list) {
    return [&p, &box, &list](std::size_t i, std::size_t j, std::size_t k) {
      return p.position[i] - (p.position[j] + box.image_shift(list.image[k]));
    };
  }
  /// No branch vectors (a table gathered or scattered without a box).
  static vec3 no_branch(std::size_t, std::size_t, std::size_t) noexcept { return {}; }

  template <class Branch>
  void gather_impl(const particles& p, const verlet_list& list, const std::vector<Record>& records, Branch&& branch,
                   bool keep_branch) {
    entries_.clear();
    branch_.clear();
    if (records.size() == list.size())
      for (std::size_t i = 0; i < list.particle_count(); ++i)
        for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
          const Record& rec = records[k];
          if (!rec.touching && !multi_image(list, i, k)) continue;
          const std::size_t j = list.partner[k];
          const bool flip = p.id[i] > p.id[j];
          const auto a = std::min(p.id[i], p.id[j]), b = std::max(p.id[i], p.id[j]);
          entries_.push_back({a, b, flip ? rec.reversed() : rec});
          if (keep_branch) branch_.push_back(flip ? -1.0 * branch(i, j, k) : branch(i, j, k));
        }
    index();
  }

  template <class Branch>
  void scatter_impl(const particles& p, const verlet_list& list, std::vector<Record>& records, Branch&& branch,
                    bool by_branch, double tol2) const {
    records.assign(list.size(), Record{});
    if (entries_.empty()) return;
    const std::size_t n = list.particle_count();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
        const std::size_t j = list.partner[k];
        const bool flip = p.id[i] > p.id[j];
        const auto a = std::min(p.id[i], p.id[j]), b = std::max(p.id[i], p.id[j]);
        std::size_t q = first(a, b);
        if (q >= entries_.size()) continue;
        std::size_t q_end = q + 1;
        while (q_end < entries_.size() && entries_[q_end].id_a == a && entries_[q_end].id_b == b) ++q_end;
        if (q_end - q > 1 || multi_image(list, i, k)) {
          if (by_branch) {
            // the entry whose branch vector is this image's (they differ by a box length otherwise)
            const vec3 r = flip ? -1.0 * branch(i, j, k) : branch(i, j, k);
            std::size_t best = q_end;
            double best_d2 = tol2;
            for (std::size_t m = q; m < q_end; ++m) {
              const double d2 = norm2(branch_[m] - r);
              if (d2 < best_d2) best = m, best_d2 = d2;
            }
            if (best == q_end) continue;
            q = best;
          } else {
            // the m-th image of this partner in i's list takes the pair's m-th entry
            std::size_t m = 0;
            for (std::uint32_t k2 = list.offsets[i]; k2 < k; ++k2) m += list.partner[k2] == j;
            if (q + m >= q_end) continue;
            q += m;
          }
        }
        records[k] = flip ? entries_[q].record.reversed() : entries_[q].record;
      }
  }

  /// Index of the first entry of (a, b), or entries_.size().
  std::size_t first(std::uint32_t a, std::uint32_t b) const noexcept {
    if (a + 1 >= start_.size()) return entries_.size();
    for (std::uint32_t q = start_[a]; q < start_[a + 1]; ++q)
      if (entries_[q].id_b == b) return q;
    return entries_.size();
  }

  void index() {
    // Sorted by (id_a, id_b), stable (the images of a multi-image pair keep the list's order): a
    // stable counting sort by id_a into the CSR start_, then a stable insertion sort by id_b within
    // each id_a (a few entries each). The same order as a stable sort by (id_a, id_b), in O(n), in
    // buffers kept from the last call.
    const std::size_t m = entries_.size();
    std::uint32_t max_id = 0;
    for (const auto& e : entries_) max_id = std::max(max_id, e.id_a);
    start_.assign(m == 0 ? 0 : max_id + 2, 0);
    for (const auto& e : entries_) ++start_[e.id_a + 1];
    for (std::size_t a = 1; a < start_.size(); ++a) start_[a] += start_[a - 1];
    if (m == 0) return;
    const bool with_branch = !branch_.empty();
    next_.assign(start_.begin(), start_.end() - 1);
    sorted_.resize(m);
    if (with_branch) sorted_branch_.resize(m);
    for (std::size_t q = 0; q < m; ++q) {
      const std::uint32_t to = next_[entries_[q].id_a]++;
      sorted_[to] = entries_[q];
      if (with_branch) sorted_branch_[to] = branch_[q];
    }
    for (std::size_t a = 0; a + 1 < start_.size(); ++a)
      for (std::uint32_t q = start_[a] + 1; q < start_[a + 1]; ++q) {
        if (sorted_[q - 1].id_b <= sorted_[q].id_b) continue;
        const auto e = sorted_[q];
        const vec3 br = with_branch ? sorted_branch_[q] : vec3{};
        std::uint32_t t = q;
        for (; t > start_[a] && sorted_[t - 1].id_b > e.id_b; --t) {
          sorted_[t] = sorted_[t - 1];
          if (with_branch) sorted_branch_[t] = sorted_branch_[t - 1];
        }
        sorted_[t] = e;
        if (with_branch) sorted_branch_[t] = br;
      }
    entries_.swap(sorted_);
    if (with_branch) branch_.swap(sorted_branch_);
  }
  std::vector<keyed_record<Record>> entries_;
  std::vector<vec3> branch_;  // per entry, where gathered with a box (rebuilds)
  std::vector<std::uint32_t> start_;
  // index()'s buffers, kept so that a table reused across rebuilds allocates nothing
  std::vector<keyed_record<Record>> sorted_;
  std::vector<vec3> sorted_branch_;
  std::vector<std::uint32_t> next_;
};

}  // namespace rheodem::neighbor
