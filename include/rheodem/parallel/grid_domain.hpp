// rheodem/parallel/grid_domain.hpp — MPI domain decomposition into a 3-d grid of sub-domains.
//
//   using sim_t = simulation<Law, boundary::lees_edwards, integrate::velocity_verlet, features<>,
//                            parallel::grid_domain>;
//   sim_t s;  s.domain = parallel::grid_domain(MPI_COMM_WORLD);         // the grid chosen for the box
//   (or parallel::grid_domain(MPI_COMM_WORLD, {1, 2, 2}): given; a 0 entry is chosen)
//   setup as on one process (every rank identically: scenes are seeded);  s.initialize();
//
// Scheme (docs/scaling.md):
//  * The ranks form a d_x × d_y × d_z grid (fixed at the first rebuild: the entries given, the
//    free ones for the fewest ghosts, see lay_out); rank r
//    owns the particles whose wrapped position lies in the r-th of the equal sub-boxes. At the
//    first rebuild every rank holds the same full set (a replicated set-up) and keeps its own;
//    from then on, at each neighbour rebuild, a particle that has left its sub-box migrates to
//    its new owner. parallel::slab_domain is the grid with one axis cut.
//  * Ghosts: at each rebuild every rank receives, from every other rank, the particles one of
//    whose periodic images (the boundary's image_shift, so the sliding Lees-Edwards images too)
//    lies within one list cutoff (2 a_max + reach + skin) of its sub-box, appended after its owned
//    ones (particles::ghosts). Ghosts keep their real positions in the one global box: the
//    neighbour list finds each owned-ghost pair through the same periodic image a single process
//    would, so no image is remapped; its cell grid covers only the sub-box and its shell
//    (list_window), each particle binned at its image there. The list is complete at the rebuild (every partner within a
//    cutoff of an owned particle is here), and stays valid until the next one by the single
//    process's skin argument, however far the particles stream out of their sub-box meanwhile
//    (they migrate at the next rebuild). Between rebuilds the ghosts' positions and velocities are
//    refreshed from their owners every step, after the integrator's drift.
//  * Pairs: the list holds pairs with at least one owned particle. A pair across two ranks is
//    evaluated on both ("newton off"): each applies the force to its own particle and discards the
//    ghost's. Both hold the pair's record (tangential spring, age) and advance it from the same
//    state and inputs (the two evaluations are mirror images: r_ij = −r_ji and v_ij = −v_ji
//    exactly in floating point), so the copies agree without a reverse communication. This costs
//    the cross pairs twice, which for sub-domains a few cutoffs wide is a few per cent.
//  * Contact history travels: a migrating particle takes the records of all its contacts (the
//    id-keyed table of the rebuild), and its new owner adds those it does not hold already.
//  * Reductions (the rebuild decision, the overlap and blow-up guards, the stability check, the law's reach)
//    make every rank take the same decision.
//
// Communication: one all-to-all per rebuild (migration, ghosts), simple and exact for any rank
// count and sub-domain size (one thinner than a cutoff receives ghosts from beyond its
// neighbours); per step, the ghost refresh goes point to point between the ranks that exchange
// ghosts only (the counts are fixed at the rebuild).
//  * Walls (the Couette slice): every rank applies every wall to its owned particles; a particle's
//    wall records are rows of its own arrays and migrate with it; the wall forces are summed over
//    the ranks each step, so every rank holds the total force on each wall.
//  * Integrators with per-particle state (Gear's derivatives, leapfrog's half-step velocities)
//    migrate it with their particles, as rows like the wall records; where the forces see other
//    velocities than the drift (Gear, leapfrog), the step velocities of the owners travel with
//    every ghost refresh (and once more after a rebuild, which falls between the predictor that
//    writes them and the force evaluation that reads them).
// Not yet supported (refused with an error): periodic axes narrower than two cutoffs.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "rheodem/core/error.hpp"
#include "rheodem/boundary/image.hpp"
#include "rheodem/core/particles.hpp"
#include "rheodem/integrate/integrator.hpp"
#include "rheodem/neighbor/pair_history.hpp"
#include "rheodem/parallel/mpi_exchange.hpp"  // <mpi.h>, C interface only

namespace rheodem::parallel {

/// All owned particles of every rank, sorted by id, on `root` (empty elsewhere): output,
/// comparisons with a single process, checkpoints. Collective.
inline particles gather_particles(const particles& p, MPI_Comm comm, int root = 0);

/// Communication counters of a grid domain (docs/scaling.md reports them).
struct domain_statistics {
  std::uint64_t migrations = 0;       // particles that left this rank
  std::uint64_t corner_migrations = 0;  // of which to a rank across an edge or corner of the grid
  std::uint64_t records_sent = 0;     // contact records sent with them
  std::uint64_t refresh_bytes = 0;    // bytes sent by ghost refreshes
  std::uint64_t rebuild_bytes = 0;    // bytes sent by migrations and ghost builds
  std::uint64_t refreshes = 0;
  double comm_seconds = 0;            // in the exchanges, waiting for the slowest rank included
};

class grid_domain {
public:
  static constexpr bool distributed = true;

  grid_domain() = default;
  /// The ranks of `comm` in a dims[0] × dims[1] × dims[2] grid. An entry 0 is free: the free
  /// entries are chosen at the first rebuild, for the fewest ghosts (lay_out). Default: all free.
  explicit grid_domain(MPI_Comm comm, std::array<int, 3> dims = {0, 0, 0}) : comm_(comm), requested_(dims) {
    for (int a = 0; a < 3; ++a)
      if (dims[a] < 0) throw domain_error("grid_domain dims", dims[a], ">= 0 (0: chosen for the fewest ghosts)");
  }

  /// The rank grid: after the first rebuild the one in use, before it the one asked for (0: free).
  std::array<int, 3> dims() const noexcept { return laid_out_ ? dims_ : requested_; }
  /// Leave `axis` uncut if the layout left it free (the Couette slice's z: the ranks above the bed
  /// would own nothing). Before the first rebuild.
  void keep_whole(int axis) {
    if (axis < 0 || axis > 2) throw domain_error("grid_domain keep_whole axis", axis, "0, 1 or 2");
    if (requested_[axis] == 0) requested_[axis] = 1;
  }
  /// This rank's place in the grid: (i, j, k) with rank = (i d_y + j) d_z + k.
  std::array<int, 3> coordinates() const { return coordinates_of(rank()); }
  MPI_Comm communicator() const noexcept { return comm_; }
  int rank() const {
    int r = 0;
    MPI_Comm_rank(comm_, &r);
    return r;
  }
  int ranks() const {
    int p = 1;
    MPI_Comm_size(comm_, &p);
    return p;
  }
  const domain_statistics& statistics() const noexcept { return stats_; }

  // ---- reductions (every rank gets the result) ----
  bool any(bool b) const {
    int v = b ? 1 : 0, r = 0;
    detail::mpi_check(MPI_Allreduce(&v, &r, 1, MPI_INT, MPI_LOR, comm_), "MPI_Allreduce");
    return r != 0;
  }
  double max(double x) const {
    double r = 0;
    detail::mpi_check(MPI_Allreduce(&x, &r, 1, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce");
    return r;
  }
  double sum(double x) const {
    double r = 0;
    detail::mpi_check(MPI_Allreduce(&x, &r, 1, MPI_DOUBLE, MPI_SUM, comm_), "MPI_Allreduce");
    return r;
  }
  /// The lowest rank for which `b` holds, or -1 if none (every rank gets the answer).
  int first_rank_with(bool b) const {
    const int P = ranks();
    int v = b ? rank() : P, r = P;
    detail::mpi_check(MPI_Allreduce(&v, &r, 1, MPI_INT, MPI_MIN, comm_), "MPI_Allreduce");
    return r < P ? r : -1;
  }
  /// `text` as held by rank `root`, on every rank.
  std::string broadcast(std::string text, int root) const {
    unsigned long long n = text.size();
    detail::mpi_check(MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, root, comm_), "MPI_Bcast");
    text.resize(n);
    if (n > 0) detail::mpi_check(MPI_Bcast(text.data(), static_cast<int>(n), MPI_CHAR, root, comm_), "MPI_Bcast");
    return text;
  }
  /// Element-wise sums over ranks, in place (the measurements' partial sums).
  void sum_in_place(double* x, std::size_t n) const {
    if (n > 0)
      detail::mpi_check(MPI_Allreduce(MPI_IN_PLACE, x, static_cast<int>(n), MPI_DOUBLE, MPI_SUM, comm_), "MPI_Allreduce");
  }

  /// The rank owning a (wrapped) position: the sub-box it lies in (the outer ones extend beyond
  /// the box along a non-periodic axis). The grid must be laid out (lay_out).
  template <class Box>
  int owner(const Box& box, const vec3& x) const {
    int k[3];
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(x[a])) return 0;  // a blown-up particle: rank 0's guard names it
      k[a] = std::clamp(static_cast<int>(std::floor((x[a] - box.lo[a]) / (box.hi[a] - box.lo[a]) * dims_[a])), 0,
                        dims_[a] - 1);
    }
    return rank_of(k[0], k[1], k[2]);
  }

  /// Fix the grid for `box` and the neighbour list's `cutoff` (the free entries of dims), once:
  /// the first rebuild calls it. Of all the grids with the given entries whose product is the
  /// rank count, the one whose sub-domains hold the fewest ghosts: the smallest shell volume
  /// Π (s_a + 2 w [d_a > 1]) − Π s_a, s_a = L_a / d_a the sub-domain's sides and w the cutoff (an
  /// uncut axis needs no ghosts: the list's periodic images serve). This is LAMMPS' choice (the
  /// least sub-domain surface) with the edges and corners counted too: MPI_Dims_create knows
  /// neither the box nor the cutoff, and on 4 ranks of a cube its 2 x 2 x 1 has the face area of
  /// four slabs plus its edges. Ties go to the grid cutting z, then y, before x (a cut across the
  /// flow direction x of a sheared box migrates the streaming particles at every rebuild).
  template <class Box>
  void lay_out(const Box& box, double cutoff = 0) {
    if (laid_out_) return;
    const int P = ranks();
    const vec3 L = box.length();
    double best = std::numeric_limits<double>::infinity();
    std::array<int, 3> chosen{0, 0, 0};
    for (int dx = 1; dx <= P; ++dx)  // (in this order, the first of equal cost cuts x least)
      for (int dy = 1; dx * dy <= P; ++dy) {
        if (P % (dx * dy) != 0) continue;
        const std::array<int, 3> d{dx, dy, P / (dx * dy)};
        bool fits = true;
        for (int a = 0; a < 3; ++a) fits = fits && (requested_[a] == 0 || requested_[a] == d[a]);
        if (!fits) continue;
        double inner = 1, outer = 1;
        for (int a = 0; a < 3; ++a) {
          const double side = L[a] / d[a];
          inner *= side;
          outer *= side + (d[a] > 1 ? 2 * cutoff : 0.0);
        }
        // shell volume, then the face area (the tie-break when the cutoff is not known)
        const double face = (d[0] > 1) * inner / (L[0] / d[0]) + (d[1] > 1) * inner / (L[1] / d[1]) +
                            (d[2] > 1) * inner / (L[2] / d[2]);
        const double cost = cutoff > 0 ? outer - inner : face;
        if (cost < best * (1 - 1e-12)) {
          best = cost;
          chosen = d;
        }
      }
    if (chosen[0] == 0)
      throw configuration_error("grid_domain: the grid " + grid_text(requested_) + " does not fit the " +
                                std::to_string(P) + " ranks (the given entries must multiply to a divisor of the "
                                "rank count, to the rank count itself if none is free)");
    dims_ = chosen;
    laid_out_ = true;
  }

  /// The part of the box this rank's neighbour grid must cover (neighbor::list_window): along
  /// each cut axis its sub-box grown by the ghost `cutoff` on both sides (the outer ends of a
  /// non-periodic axis: the box's, the particles beyond it fall into the end cells as on one
  /// process), so the grid's cells, and each build's work on them, scale with the rank's share.
  /// An uncut axis, or a periodic one whose grown sub-box would be wider than the box, keeps the
  /// whole box; so does x in a Lees-Edwards box whose y is uncut (a sliding row's offset would
  /// carry images out of the window). Laid out first (lay_out).
  template <class Box>
  neighbor::list_window list_window(const Box& box, double cutoff) const {
    neighbor::list_window win;
    const std::array<int, 3> k = coordinates();
    const vec3 L = box.length();
    for (int a = 0; a < 3; ++a) {
      if (dims_[a] == 1) continue;
      const double side = L[a] / dims_[a];
      double lo = box.lo[a] + side * k[a] - cutoff, hi = box.lo[a] + side * (k[a] + 1) + cutoff;
      if (!Box::periodic[a]) {
        if (k[a] == 0) lo = box.lo[a];
        if (k[a] == dims_[a] - 1) hi = box.hi[a];
      } else if (hi - lo > L[a]) {
        continue;
      }
      win.active[a] = true, win.lo[a] = lo, win.hi[a] = hi;
    }
    if constexpr (Box::tilted_images)
      if (!win.active[1]) win.active[0] = false;
    return win;
  }

  /// The grid as text, "2x2x1".
  static std::string grid_text(const std::array<int, 3>& d) {
    return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
  }

  // ---- checkpoints: one single-process file, whatever the rank count ----

  /// A single-process copy of the distributed simulation `s` on rank `root` (default-constructed
  /// elsewhere), for io::save_checkpoint: every rank's owned particles (by id, with the forces of
  /// the last step), the box, the parameters and clocks, a neighbour list built afresh and the
  /// records of every touching contact (each once, from the rank owning its smaller id).
  /// Collective. `Serial` is the same simulation with the single_domain. The copy's list is its
  /// own (rebuilt now: positions wrapped, a Lees–Edwards offset folded), so a run resumed from it
  /// continues the distributed one to round-off, not bit for bit.
  template <class Serial, class Sim>
  Serial gather_simulation(const Sim& s, int root = 0) const {
    static_assert(std::is_same_v<typename Serial::record, typename Sim::record>, "the same law and features");
    std::vector<std::uint32_t> owned(s.parts.id.begin(), s.parts.id.begin() + static_cast<long>(s.parts.n_owned()));
    std::sort(owned.begin(), owned.end());
    const int P = ranks();
    std::vector<std::vector<char>> out(P);
    const auto table = s.history_table();
    for (const auto& e : table.entries())
      if (e.record.touching && std::binary_search(owned.begin(), owned.end(), e.id_a)) put(out[root], e);
    const std::vector<char> in = all_to_all(comm_, out);
    particles all = gather_particles(s.parts, comm_, root);
    // The wall records and the integrator's state, by id (the gathered particles are sorted by id).
    std::vector<typename decltype(s.wall_records)::value_type> wall_rows;
    if constexpr (Sim::n_walls > 0) wall_rows = gather_rows(s.parts, s.wall_records, root);
    Serial one;
    one.integrator = s.integrator;
    one.integrator.for_each_array([&](auto& a) { a = gather_rows(s.parts, a, root); });
    integrate::for_each_step_array(one.integrator, [](auto& a) { a.clear(); });  // the next predictor's
    if (rank() != root) return Serial{};
    one.parts = std::move(all);
    one.wall_records = std::move(wall_rows);
    one.walls = s.walls;
    one.wall_force = s.wall_force;
    one.box = s.box;
    one.contact = s.contact;
    one.gravity = s.gravity;
    one.damping = s.damping;
    one.nlist.skin = s.nlist.skin;
    one.dt = s.dt;
    one.time = s.time;
    one.step = s.step;
    one.max_overlap = s.max_overlap;
    one.overlap_limit = s.overlap_limit;
    one.guard_every = s.guard_every;
    one.displacement_limit = s.displacement_limit;
    one.force_dt = s.force_dt;
    one.rebuild();
    std::vector<neighbor::keyed_record<typename Sim::record>> entries;
    for (std::size_t at = 0; at < in.size();) entries.push_back(take<neighbor::keyed_record<typename Sim::record>>(in.data(), at));
    std::sort(entries.begin(), entries.end(),
              [](const auto& x, const auto& y) { return x.id_a != y.id_a ? x.id_a < y.id_a : x.id_b < y.id_b; });
    neighbor::pair_history_table<typename Sim::record> t;
    t.assign(std::move(entries));
    one.restore_history(t);
    if (s.initialized()) one.mark_initialized();
    return one;
  }

  /// Rows of a per-particle array (one per owned particle, ghosts' rows ignored; or none) of
  /// every rank on `root`, sorted by particle id; empty if no rank has rows. Collective.
  template <class T>
  std::vector<T> gather_rows(const particles& p, const std::vector<T>& a, int root) const {
    const std::size_t n = p.n_owned();
    const bool has = n > 0 && a.size() >= n;
    const double with_rows = sum(has ? static_cast<double>(n) : 0.0);
    if (with_rows > 0 && with_rows != sum(static_cast<double>(n)))  // every rank decides alike
      throw configuration_error("grid_domain: a per-particle array (integrator state or wall records) has rows on "
                                "some ranks only");
    std::vector<std::vector<char>> out(ranks());
    if (has)
      for (std::size_t i = 0; i < n; ++i) {
        put(out[root], p.id[i]);
        put(out[root], a[i]);
      }
    const std::vector<char> in = all_to_all(comm_, out);
    std::vector<std::pair<std::uint32_t, T>> rows;
    for (std::size_t at = 0; at < in.size();) {
      const auto id = take<std::uint32_t>(in.data(), at);
      rows.emplace_back(id, take<T>(in.data(), at));
    }
    std::sort(rows.begin(), rows.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<T> sorted;
    sorted.reserve(rows.size());
    for (auto& r : rows) sorted.push_back(std::move(r.second));
    return sorted;
  }

  /// After io::load_checkpoint into a distributed simulation on every rank (each then holds the
  /// whole system, as after a replicated set-up): over several ranks, distribute it now (a
  /// rebuild: each rank keeps its sub-box's particles, with the contact records, and makes its ghosts). On one
  /// rank nothing changes, so the run continues bit for bit as without MPI.
  template <class Sim>
  void distribute_loaded(Sim& s) {
    replicated_ = true;
    if (ranks() > 1) s.rebuild();
  }

  void barrier() const { detail::mpi_check(MPI_Barrier(comm_), "MPI_Barrier"); }

  // ---- the simulation's hooks (simulation.hpp) ----

  /// Before a rebuild: forget the ghosts (they are rebuilt from their owners).
  void drop_ghosts(particles& p) const {
    const std::size_t n = p.n_owned();
    p.for_each_array([n](auto& a) { a.resize(n); });
    p.ghosts = 0;
  }

  /// Send the particles that left this rank's sub-box, each with its contacts' records, its rows
  /// of `extra` (per-particle arrays parallel to the particles, e.g. the wall records) and its
  /// rows of the integrator's arrays (integrate::for_each_row_array: its state and the step's
  /// chord velocities, since a rebuild falls between the predictor and the force evaluation),
  /// and take in those that arrive. The first call only keeps this rank's share of a replicated
  /// set-up.
  template <class Box, class Record, class Integrator, class... Extra>
  void migrate(particles& p, const Box& box, neighbor::pair_history_table<Record>& table, Integrator& integ,
               std::vector<Extra>&... extra) {
    lay_out(box);
    const int P = ranks(), me = rank();
    const std::size_t n = p.size();
    std::vector<int> dest(n);
    for (std::size_t i = 0; i < n; ++i) dest[i] = owner(box, p.position[i]);
    // An integrator array holds a row per particle, or none before the first step ("absent";
    // a rank owning nothing cannot tell, and adopts what arrives). Which arrays are present goes
    // with every message as a bit mask, so a rank that owned nothing does not start its
    // arrivals afresh (a second half kick of leapfrog, a new Gear history).
    std::uint32_t present = 0;
    int arrays = 0;
    integrate::for_each_row_array(integ, [&](auto& a) {
      if (arrays >= 32) throw configuration_error("grid_domain: an integrator with more than 32 per-particle arrays");
      if (a.size() == n && n > 0) present |= 1u << arrays;
      else a.clear();  // absent (or stale: e.g. Gear's higher derivatives before its first step)
      ++arrays;
    });
    auto keep_mine = [&] {
      auto mine = [&](std::size_t i) { return dest[i] == me; };
      keep_if(p, mine);
      (keep_rows(extra, mine), ...);
      integrate::for_each_row_array(integ, [&](auto& a) { if (!a.empty()) keep_rows(a, mine); });
    };
    if (replicated_) {  // every rank holds everything: keep mine, nothing to send
      keep_mine();
      replicated_ = false;
      return;
    }
    std::vector<std::vector<char>> out(P);
    std::vector<std::pair<std::uint32_t, int>> moving;  // (id, destination), sorted by id
    const std::array<int, 3> here = coordinates_of(me);
    for (std::size_t i = 0; i < n; ++i)
      if (dest[i] != me) {
        moving.push_back({p.id[i], dest[i]});
        const std::array<int, 3> there = coordinates_of(dest[i]);
        stats_.corner_migrations += (here[0] != there[0]) + (here[1] != there[1]) + (here[2] != there[2]) > 1;
      }
    std::sort(moving.begin(), moving.end());
    auto dest_of = [&](std::uint32_t id) {
      auto it = std::lower_bound(moving.begin(), moving.end(), std::pair<std::uint32_t, int>{id, -1});
      return it != moving.end() && it->first == id ? it->second : -1;
    };
    // Per destination: particle count, integrator mask, particles (each: its arrays, its extra
    // rows, its integrator rows), record count, records.
    std::vector<std::vector<char>> parts_out(P), recs_out(P);
    std::vector<std::uint32_t> n_parts(P, 0), n_recs(P, 0);
    for (std::size_t i = 0; i < n; ++i)
      if (dest[i] != me) {
        std::vector<char>& o = parts_out[dest[i]];
        p.for_each_array([&](const auto& a) { put(o, a[i]); });
        (put(o, extra[i]), ...);
        integrate::for_each_row_array(integ, [&](const auto& a) { if (!a.empty()) put(o, a[i]); });
        ++n_parts[dest[i]];
      }
    for (const auto& e : table.entries()) {
      const int da = dest_of(e.id_a), db = dest_of(e.id_b);
      if (da >= 0) { put(recs_out[da], e); ++n_recs[da]; }
      if (db >= 0 && db != da) { put(recs_out[db], e); ++n_recs[db]; }
    }
    for (int r = 0; r < P; ++r) {
      put(out[r], n_parts[r]);
      put(out[r], present);
      out[r].insert(out[r].end(), parts_out[r].begin(), parts_out[r].end());
      put(out[r], n_recs[r]);
      out[r].insert(out[r].end(), recs_out[r].begin(), recs_out[r].end());
      stats_.rebuild_bytes += r == me ? 0 : out[r].size();
      stats_.records_sent += n_recs[r];
    }
    stats_.migrations += moving.size();
    std::vector<int> from;
    const std::vector<char> in = exchange(out, &from);
    keep_mine();
    std::vector<neighbor::keyed_record<Record>> arrived;
    for (int r = 0; r < P; ++r) {
      std::size_t at = static_cast<std::size_t>(from[r]);
      const auto np = take<std::uint32_t>(in.data(), at);
      const auto mask = take<std::uint32_t>(in.data(), at);
      for (std::uint32_t k = 0; k < np; ++k) {
        p.for_each_array([&](auto& a) {
          using T = typename std::decay_t<decltype(a)>::value_type;
          a.push_back(take<T>(in.data(), at));
        });
        (extra.push_back(take<Extra>(in.data(), at)), ...);
        int j = 0;
        integrate::for_each_row_array(integ, [&](auto& a) {
          using T = typename std::decay_t<decltype(a)>::value_type;
          if (mask & (1u << j++)) a.push_back(take<T>(in.data(), at));
        });
      }
      const auto nr = take<std::uint32_t>(in.data(), at);
      for (std::uint32_t k = 0; k < nr; ++k) arrived.push_back(take<neighbor::keyed_record<Record>>(in.data(), at));
    }
    // The records this rank does not hold yet (a pair whose two particles were both ghosts here).
    std::sort(arrived.begin(), arrived.end(),
              [](const auto& x, const auto& y) { return x.id_a != y.id_a ? x.id_a < y.id_a : x.id_b < y.id_b; });
    std::vector<neighbor::keyed_record<Record>> merged = table.entries();
    const std::size_t held = merged.size();
    for (std::size_t k = 0; k < arrived.size(); ++k) {
      const auto& e = arrived[k];
      if (k > 0 && arrived[k - 1].id_a == e.id_a && arrived[k - 1].id_b == e.id_b) continue;
      if (!table.find(e.id_a, e.id_b)) merged.push_back(e);
    }
    if (merged.size() > held) table.assign(std::move(merged));
    bool mixed = false;
    integrate::for_each_row_array(integ, [&](const auto& a) { mixed = mixed || (!a.empty() && a.size() != p.size()); });
    if (any(mixed))  // every rank throws, none waits in the next exchange
      throw configuration_error("grid_domain: the ranks disagree on whether the integrator has started "
                                "(reset or stepped on some ranks only)");
  }

  /// After the spatial sort: append, as ghosts, the other ranks' particles one of whose periodic
  /// images lies within `cutoff` of this rank's sub-box, and remember what to send for the
  /// refreshes.
  template <class Box>
  void make_ghosts(particles& p, const Box& box, double cutoff) {
    lay_out(box, cutoff);
    const int P = ranks(), me = rank();
    const vec3 L = box.length();
    for (int a = 0; a < 3; ++a)
      if (Box::periodic[a] && L[a] < 2 * cutoff)
        throw configuration_error("grid_domain: a periodic axis is narrower than two neighbour cutoffs "
                                  "(several images of a partner); not supported across ranks yet");
    // The images a partner can be seen through: the box's own shifts (a sliding Lees-Edwards row
    // included, folded by on_rebuild into |shift_x| <= L_x/2, so |s_x| <= 1 reaches every image
    // within a cutoff of the box).
    std::vector<vec3> shifts;
    for (int sx = -1; sx <= 1; ++sx)
      for (int sy = -1; sy <= 1; ++sy)
        for (int sz = -1; sz <= 1; ++sz)
          if ((sx == 0 || Box::periodic[0]) && (sy == 0 || Box::periodic[1]) && (sz == 0 || Box::periodic[2]))
            shifts.push_back(box.image_shift(pair_image{static_cast<std::int8_t>(sx), static_cast<std::int8_t>(sy),
                                                        static_cast<std::int8_t>(sz)}));
    const vec3 w{L.x / dims_[0], L.y / dims_[1], L.z / dims_[2]};
    // The distance along axis a from c to sub-box k (the outer ones unbounded on a non-periodic axis).
    auto gap = [&](int a, double c, int k) {
      const bool open = !Box::periodic[a];
      const double s0 = box.lo[a] + w[a] * k, s1 = box.lo[a] + w[a] * (k + 1);
      if (c < s0 && !(open && k == 0)) return s0 - c;
      if (c >= s1 && !(open && k == dims_[a] - 1)) return c - s1;
      return 0.0;
    };
    send_.assign(P, {});
    std::vector<std::vector<char>> out(P);
    std::vector<std::size_t> last(P, static_cast<std::size_t>(-1));  // the particle last sent to each rank
    const std::size_t n = p.n_owned();
    for (std::size_t i = 0; i < n; ++i)
      for (const vec3& shift : shifts) {
        const vec3 x = p.position[i] + shift;
        int k0[3], k1[3];  // the sub-boxes along each axis that a cutoff around x can reach
        bool none = false;
        for (int a = 0; a < 3 && !none; ++a) {
          if (!std::isfinite(x[a])) { none = true; break; }  // the blow-up guard names it
          const auto index = [&](double c) {  // the sub-box index of c, within [-1, d]
            return static_cast<int>(std::floor(std::clamp((c - box.lo[a]) / w[a], -1.0, static_cast<double>(dims_[a]))));
          };
          k0[a] = std::max(0, index(x[a] - cutoff));
          k1[a] = std::min(dims_[a] - 1, index(x[a] + cutoff));
          if (!Box::periodic[a]) k0[a] = std::min(k0[a], dims_[a] - 1), k1[a] = std::max(k1[a], 0);  // unbounded ends
          none = k0[a] > k1[a];
        }
        if (none) continue;
        for (int kx = k0[0]; kx <= k1[0]; ++kx)
          for (int ky = k0[1]; ky <= k1[1]; ++ky)
            for (int kz = k0[2]; kz <= k1[2]; ++kz) {
              const int r = rank_of(kx, ky, kz);
              if (r == me || last[r] == i) continue;
              const double gx = gap(0, x.x, kx), gy = gap(1, x.y, ky), gz = gap(2, x.z, kz);
              if (gx * gx + gy * gy + gz * gz >= cutoff * cutoff) continue;
              last[r] = i;
              send_[r].push_back(static_cast<std::uint32_t>(i));
              p.for_each_array([&](const auto& a) { put(out[r], a[i]); });
            }
      }
    for (int r = 0; r < P; ++r) stats_.rebuild_bytes += out[r].size();
    std::vector<int> from;
    const std::vector<char> in = exchange(out, &from);
    // How many ghosts each rank will refresh here until the next rebuild.
    ghosts_from_.assign(P, 0);
    for (int r = 0; r < P; ++r) ghosts_from_[r] = (from[r + 1] - from[r]) / static_cast<int>(particle_bytes(p));
    std::size_t at = 0, added = 0;
    while (at < in.size()) {
      p.for_each_array([&](auto& a) {
        using T = typename std::decay_t<decltype(a)>::value_type;
        a.push_back(take<T>(in.data(), at));
      });
      ++added;
    }
    p.ghosts = added;
  }

  /// Every step without a rebuild: the owners' current positions, velocities and spins, and the
  /// rows of `rows` (arrays of p.size() rows whose owned rows the caller has filled: the
  /// integrator's step velocities), into the ghosts' rows.
  template <class... Rows>
  void refresh_ghosts(particles& p, std::vector<Rows>&... rows) {
    const int P = ranks();
    // No ghosts made yet: a one-rank run resumed from a checkpoint steps on its restored list
    if (send_.size() != static_cast<std::size_t>(P)) {
      send_.assign(P, {});
      ghosts_from_.assign(P, 0);
    }
    constexpr std::size_t record_bytes = 3 * sizeof(vec3) + (sizeof(Rows) + ... + 0);
    std::vector<std::vector<char>>& out = refresh_out_;
    out.resize(P);
    refresh_in_.resize(P);
    for (int r = 0; r < P; ++r) {
      out[r].clear();
      for (std::uint32_t i : send_[r]) {
        put(out[r], p.position[i]);
        put(out[r], p.velocity[i]);
        put(out[r], p.omega[i]);
        (put(out[r], rows[i]), ...);
      }
      stats_.refresh_bytes += out[r].size();
      refresh_in_[r] = ghosts_from_[r] * static_cast<int>(record_bytes);
    }
    // the counts are known: messages to and from the ranks with ghosts only
    const double t0 = MPI_Wtime();
    neighbour_exchange(comm_, out, refresh_in_, refresh_recv_, requests_);
    stats_.comm_seconds += MPI_Wtime() - t0;
    const std::vector<char>& in = refresh_recv_;
    std::size_t at = 0;
    for (std::size_t g = p.n_owned(); g < p.size(); ++g) {
      p.position[g] = take<vec3>(in.data(), at);
      p.velocity[g] = take<vec3>(in.data(), at);
      p.omega[g] = take<vec3>(in.data(), at);
      ((rows[g] = take<Rows>(in.data(), at)), ...);
    }
    ++stats_.refreshes;
  }

private:
  int rank_of(int i, int j, int k) const noexcept { return (i * dims_[1] + j) * dims_[2] + k; }
  std::array<int, 3> coordinates_of(int r) const noexcept {
    return {r / (dims_[1] * dims_[2]), (r / dims_[2]) % dims_[1], r % dims_[2]};
  }
  /// Bytes of one particle's arrays in a ghost or migration message.
  static std::size_t particle_bytes(const particles& p) {
    std::size_t b = 0;
    p.for_each_array([&](const auto& a) { b += sizeof(typename std::decay_t<decltype(a)>::value_type); });
    return b;
  }
  /// A rebuild's exchange (migration, ghosts): messages only between the ranks with something to
  /// send (sparse_exchange), under tags that alternate from one exchange to the next.
  std::vector<char> exchange(const std::vector<std::vector<char>>& out, std::vector<int>* from = nullptr) {
    const double t0 = MPI_Wtime();
    exchanges_ ^= 1;
    std::vector<char> in = sparse_exchange(comm_, out, 0x5230 + exchanges_, from);  // (tags below 32767: any MPI's bound)
    stats_.comm_seconds += MPI_Wtime() - t0;
    return in;
  }
  template <class T, class Keep>
  static void keep_rows(std::vector<T>& a, Keep&& keep) {
    std::size_t w = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (keep(i)) a[w++] = a[i];
    a.resize(w);
  }
  template <class Keep>
  static void keep_if(particles& p, Keep&& keep) {
    const std::size_t n = p.size();
    std::vector<char> k(n);
    for (std::size_t i = 0; i < n; ++i) k[i] = keep(i) ? 1 : 0;
    p.for_each_array([&](auto& a) {
      std::size_t w = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (k[i]) a[w++] = a[i];
      a.resize(w);
    });
  }

  MPI_Comm comm_ = MPI_COMM_WORLD;
  std::array<int, 3> requested_{0, 0, 0};  // 0: free
  std::array<int, 3> dims_{1, 1, 1};       // the grid in use, once laid_out_
  bool laid_out_ = false;
  bool replicated_ = true;
  std::vector<std::vector<std::uint32_t>> send_;  // per rank: local indices sent as ghosts
  std::vector<int> ghosts_from_;                  // per rank: the ghosts its refreshes bring here
  std::vector<int> refresh_in_;                   // per rank: their bytes (scratch)
  std::vector<std::vector<char>> refresh_out_;
  std::vector<char> refresh_recv_;
  std::vector<MPI_Request> requests_;
  int exchanges_ = 0;  // the parity of the rebuild exchanges so far: their alternating tag
  domain_statistics stats_;
};

inline particles gather_particles(const particles& p, MPI_Comm comm, int root) {
  int P = 1, me = 0;
  MPI_Comm_size(comm, &P);
  MPI_Comm_rank(comm, &me);
  std::vector<std::vector<char>> out(P);
  for (std::size_t i = 0; i < p.n_owned(); ++i) p.for_each_array([&](const auto& a) { put(out[root], a[i]); });
  const std::vector<char> in = all_to_all(comm, out);
  particles all;
  std::size_t at = 0;
  while (at < in.size())
    all.for_each_array([&](auto& a) {
      using T = typename std::decay_t<decltype(a)>::value_type;
      a.push_back(take<T>(in.data(), at));
    });
  std::vector<std::uint32_t> order(all.size());
  for (std::uint32_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return all.id[a] < all.id[b]; });
  all.permute(order);
  return all;
}

}  // namespace rheodem::parallel
