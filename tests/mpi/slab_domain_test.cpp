// tests/mpi/slab_domain_test.cpp — the MPI slab decomposition against one process, run by
// ctest under `mpirun -np N` for N = 1, 2, 3, 4, 8 (tests/CMakeLists.txt). Every rank also runs
// the single-process simulation of the same scene (the boxes are small), so each comparison is
// made where both trajectories are at hand.
//
// Tolerances. On one rank the decomposition must change nothing: bit-for-bit. On several ranks
// an owned particle's force is summed in another order (its partners' local indices differ), so
// forces differ from the single process by round-off, ~1e-16 relative; dense sheared granular
// matter is chaotic and amplifies such differences exponentially with the number of collisions.
// Over the 300 steps (6 binary collision times) compared here the largest position difference
// measured was below 1e-11 diameters (2 to 8 ranks); the bound 1e-8 leaves three decades for
// other machines and thread counts and is still seven decades below what a lost or wrong
// contact force produces within one step (a missing contact moves its particles by
// ~F dt²/m ~ 1e-3 d per step here).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <map>
#include <type_traits>
#include <utility>
#include <vector>

#include "rheodem/contact/jkr.hpp"
#include "rheodem/contact/spring_dashpot.hpp"
#include "rheodem/integrate/gear.hpp"
#include "rheodem/integrate/leapfrog.hpp"
#include "rheodem/io/checkpoint.hpp"
#include "rheodem/io/vtp.hpp"
#include "rheodem/measure/sampler.hpp"
#include "rheodem/parallel/grid_domain.hpp"
#include "rheodem/parallel/slab_domain.hpp"
#include "rheodem/scenes/couette_run.hpp"
#include "rheodem/scenes/homogeneous_shear.hpp"
#include "rheodem/scenes/shear_run.hpp"

using namespace rheodem;

namespace {

int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int world_size() {
  int p = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &p);
  return p;
}

using law = contact::linear_spring_dashpot;
using feats = features<scene_features{.track_age = true}>;
using serial_sim = simulation<law, boundary::lees_edwards, integrate::velocity_verlet, feats>;
using mpi_sim = simulation<law, boundary::lees_edwards, integrate::velocity_verlet, feats, parallel::grid_domain>;

/// The rank grids the cases run on: slabs along one axis, and the most balanced 3-d grid
/// (MPI_Dims_create's, largest factor on z: 2 x 2 x 2 on 8 ranks, 1 x 2 x 2 on 4). The grid a
/// domain chooses itself for these small boxes is slabs (the fewest ghosts; tested separately).
std::array<int, 3> slabs_along(int axis) {
  std::array<int, 3> d{1, 1, 1};
  d[axis] = 0;
  return d;
}
std::array<int, 3> balanced() {
  std::array<int, 3> d{0, 0, 0};
  MPI_Dims_create(world_size(), 3, d.data());  // non-increasing
  return {d[2], d[1], d[0]};
}
std::string layout_name(const std::array<int, 3>& d) {
  if (d == slabs_along(0) || d == slabs_along(1) || d == slabs_along(2))
    return std::string("slabs along ") + "xyz"[d[0] == 0 ? 0 : d[1] == 0 ? 1 : 2];
  return "balanced grid";
}

template <class Sim>
void set_up(Sim& s, double box, double skin) {
  scenes::homogeneous_shear_params p;
  p.nu = 0.6;
  p.box = box;
  p.skin = skin;
  p.initial_temperature = 0.5;  // a lively start: many contacts form and break in the window
  scenes::setup_homogeneous_shear(s, p);
}

/// Continue the single process `one` on the ranks from its current state: `many` takes its
/// particles (with the forces of its last step), box, walls and their records, parameters and
/// clocks, and, by id, the contacts' records and the integrator's state.
template <class Serial, class Many>
void continue_on_ranks(const Serial& one, Many& many) {
  many.parts = one.parts;
  many.box = one.box;
  many.walls = one.walls;
  many.wall_records = one.wall_records;
  many.gravity = one.gravity;
  many.contact = one.contact;
  many.nlist.skin = one.nlist.skin;
  many.dt = one.dt;
  many.time = one.time;
  many.step = one.step;
  many.initialize();  // distributes the particles and their wall records; forces replaced below
  many.restore_history(one.history_table());
  std::vector<std::size_t> at(one.parts.size());
  for (std::size_t i = 0; i < one.parts.size(); ++i) at[one.parts.id[i]] = i;
  const std::size_t n = many.parts.n_owned();
  for (std::size_t i = 0; i < n; ++i) {
    many.parts.force[i] = one.parts.force[at[many.parts.id[i]]];
    many.parts.torque[i] = one.parts.torque[at[many.parts.id[i]]];
  }
  // initialize() reset the integrator; its state rows, by id (none before the first step)
  std::vector<const void*> from;
  one.integrator.for_each_array([&](const auto& a) { from.push_back(&a); });
  std::size_t k = 0;
  many.integrator.for_each_array([&](auto& a) {
    const auto& src = *static_cast<const std::decay_t<decltype(a)>*>(from[k++]);
    a.clear();
    if (!src.empty())
      for (std::size_t i = 0; i < n; ++i) a.push_back(src[at[many.parts.id[i]]]);
  });
}

/// Shear the single process up to `strain`, then continue it on the ranks.
template <class Serial, class Many>
void start_from(Serial& one, Many& many, double strain) {
  one.initialize();
  while (one.box.strain < strain) one.advance();
  continue_on_ranks(one, many);
}

/// The drifting box of the migration cases: sheared to strain 0.1 with a skin of 0.015 d (a
/// rebuild every second step once drifting), then the whole box boosted by `drift` — a Galilean
/// boost, so no force changes; leapfrog's half-step velocities are boosted with the particles'
/// (Gear's state holds derivatives of order 2 and up only: boost-free).
template <class Serial, class Many>
void start_drifting(Serial& one, Many& many, vec3 drift) {
  set_up(one, 7, 0.015);
  set_up(many, 7, 0.015);
  start_from(one, many, 0.1);
  auto boost = [&](auto& s, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) s.parts.velocity[i] += drift;
    if constexpr (std::is_same_v<typename Serial::integrator_type, integrate::leapfrog>) {
      int k = 0;  // its first array: the half-step velocities
      s.integrator.for_each_array([&](auto& a) {
        if (k++ == 0)
          for (std::size_t i = 0; i < std::min(n, a.size()); ++i) a[i] += drift;
      });
    }
  };
  boost(one, one.parts.size());
  boost(many, many.parts.n_owned());
}

/// A dilute cluster of 50 particles, two layers across the middle of a tall periodic box (6 x 6
/// x 24 d): with 4 or 8 ranks along z the upper ranks own nothing. Velocities of order 0.5
/// (seeded) when `stirred`, at rest otherwise.
template <class Sim>
void dilute_cluster(Sim& s, bool stirred) {
  s.box = boundary::periodic_box({0, 0, 0}, {6, 6, 24});
  s.contact = scenes::homogeneous_shear_contact<law>(scenes::homogeneous_shear_params{});
  s.nlist.skin = 0.3;
  const counter_rng rng(7, 1);
  auto cur = rng.make_cursor();
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 2; ++k) {
        const vec3 v{cur.uniform() - 0.5, cur.uniform() - 0.5, 0.2 * (cur.uniform() - 0.5)};
        s.parts.add({0.6 + 1.05 * i, 0.6 + 1.05 * j, 11.5 + 1.02 * k}, 0.5, 1.0, stirred ? v : vec3{});
      }
  s.dt = s.collision_time() / 50;
}

/// A checkpoint of the distributed run (the single-process image gathered on rank 0), on every
/// rank.
template <class Serial, class Many>
std::vector<std::byte> checkpoint_image(const Many& many) {
  const Serial gathered = many.domain.template gather_simulation<Serial>(many);
  std::vector<std::byte> image;
  if (world_rank() == 0) image = io::encode_checkpoint(gathered);
  unsigned long long size = image.size();
  MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  image.resize(size);
  MPI_Bcast(image.data(), static_cast<int>(size), MPI_BYTE, 0, MPI_COMM_WORLD);
  return image;
}

/// The pair vector of two copies of a particle, folded through the Lees–Edwards images (a
/// particle wrapped on one side and not on the other differs by an image, not by physics).
vec3 image_difference(const boundary::lees_edwards& b, vec3 d) {
  const vec3 L = b.length();
  const double sy = std::round(d.y / L.y);
  d.y -= sy * L.y;
  d.x -= sy * b.offset;
  d.x -= L.x * std::round(d.x / L.x);
  d.z -= L.z * std::round(d.z / L.z);
  return d;
}
/// An orthogonal box (fully periodic, the Couette slice's, open along some axes): along its
/// periodic axes.
template <bool PX, bool PY, bool PZ>
vec3 image_difference(const boundary::orthogonal_box<PX, PY, PZ>& b, vec3 d) {
  for (int a = 0; a < 3; ++a)
    if (b.periodic[a]) d[a] -= b.length()[a] * std::round(d[a] / b.length()[a]);
  return d;
}

struct keyed_history {
  vec3 ut;
  double age;
  bool stuck;
};

/// The touching contacts of the distributed simulation, each once (from the rank owning the
/// smaller id), gathered on every rank, keyed by the id pair.
template <class Sim>
std::map<std::pair<std::uint32_t, std::uint32_t>, keyed_history> gather_contacts(const Sim& s) {
  std::vector<std::uint32_t> owned(s.parts.id.begin(), s.parts.id.begin() + static_cast<long>(s.parts.n_owned()));
  std::sort(owned.begin(), owned.end());
  std::vector<char> mine;
  const auto table = s.history_table();
  for (const auto& e : table.entries())
    if (e.record.touching && std::binary_search(owned.begin(), owned.end(), e.id_a)) {
      parallel::put(mine, e.id_a);
      parallel::put(mine, e.id_b);
      parallel::put(mine, keyed_history{e.record.ut, e.record.age, e.record.stuck});
    }
  std::vector<std::vector<char>> out(world_size(), mine);
  const std::vector<char> in = parallel::all_to_all(MPI_COMM_WORLD, out);
  std::map<std::pair<std::uint32_t, std::uint32_t>, keyed_history> all;
  std::size_t at = 0;
  while (at < in.size()) {
    const auto a = parallel::take<std::uint32_t>(in.data(), at);
    const auto b = parallel::take<std::uint32_t>(in.data(), at);
    const auto h = parallel::take<keyed_history>(in.data(), at);
    CHECK_MESSAGE(all.count({a, b}) == 0, "contact (" << a << ", " << b << ") reported by two ranks");
    all[{a, b}] = h;
  }
  return all;
}

template <class Sim>
std::map<std::pair<std::uint32_t, std::uint32_t>, keyed_history> contacts_of(const Sim& s) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, keyed_history> all;
  const auto table = s.history_table();
  for (const auto& e : table.entries())
    if (e.record.touching) all[{e.id_a, e.id_b}] = {e.record.ut, e.record.age, e.record.stuck};
  return all;
}

struct comparison {
  double position = 0, velocity = 0, omega = 0, ut = 0, age = 0;
  std::size_t missing_contacts = 0, extra_contacts = 0;
};

/// Compare the distributed state with the single process's, particle by particle and contact by
/// contact (every rank gets the same result).
template <class Serial, class Many>
comparison compare(const Serial& one, const Many& many) {
  comparison c;
  const particles all = parallel::gather_particles(many.parts, MPI_COMM_WORLD, 0);
  if (world_rank() == 0) {
    REQUIRE(all.size() == one.parts.size());
    std::vector<std::size_t> at(one.parts.size());
    for (std::size_t i = 0; i < one.parts.size(); ++i) at[one.parts.id[i]] = i;
    for (std::size_t k = 0; k < all.size(); ++k) {
      REQUIRE(all.id[k] == k);  // every id once
      const std::size_t i = at[k];
      c.position = std::max(c.position, norm(image_difference(one.box, all.position[k] - one.parts.position[i])));
      c.velocity = std::max(c.velocity, norm(all.velocity[k] - one.parts.velocity[i]));
      c.omega = std::max(c.omega, norm(all.omega[k] - one.parts.omega[i]));
    }
  }
  const auto mc = gather_contacts(many);
  const auto sc = contacts_of(one);
  for (const auto& [key, h] : sc) {
    auto it = mc.find(key);
    if (it == mc.end()) { ++c.missing_contacts; continue; }
    c.ut = std::max(c.ut, norm(it->second.ut - h.ut));
    c.age = std::max(c.age, std::abs(it->second.age - h.age));
  }
  for (const auto& [key, h] : mc) c.extra_contacts += sc.count(key) == 0;
  double v[5] = {c.position, c.velocity, c.omega, c.ut, c.age};
  MPI_Bcast(v, 5, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  c.position = v[0], c.velocity = v[1], c.omega = v[2];
  return c;
}

/// The tolerances of the header comment: positions, velocities and spins within 1e-8, the same
/// touching contacts, their springs within 1e-8 and ages within 1e-12.
void check_same_state(const comparison& c) {
  CHECK(c.position < 1e-8);
  CHECK(c.velocity < 1e-8);
  CHECK(c.omega < 1e-8);
  CHECK(c.missing_contacts == 0);
  CHECK(c.extra_contacts == 0);
  CHECK(c.ut < 1e-8);
  CHECK(c.age < 1e-12);
}

}  // namespace

TEST_CASE("slab domain: owned particles partition the system, every id once") {
  mpi_sim s;
  set_up(s, 7, 0.3);
  s.initialize();
  const double n = s.domain.sum(static_cast<double>(s.parts.n_owned()));
  serial_sim one;
  set_up(one, 7, 0.3);
  CHECK(n == static_cast<double>(one.parts.size()));
  for (std::size_t i = 0; i < s.parts.n_owned(); ++i)
    CHECK(s.domain.owner(s.box, s.parts.position[i]) == s.domain.rank());
  if (world_size() > 1) CHECK(s.domain.sum(static_cast<double>(s.parts.ghosts)) > 0);
}

TEST_CASE_TEMPLATE("slab domain: one rank is the single process bit for bit", I, integrate::velocity_verlet,
                   integrate::leapfrog, integrate::gear) {
  if (world_size() != 1) return;
  simulation<law, boundary::lees_edwards, I, feats> one;
  simulation<law, boundary::lees_edwards, I, feats, parallel::slab_domain> many;
  set_up(one, 7, 0.3);
  set_up(many, 7, 0.3);
  one.initialize();
  many.initialize();
  for (int k = 0; k < 300; ++k) {
    one.advance();
    many.advance();
  }
  REQUIRE(many.parts.size() == one.parts.size());
  for (std::size_t i = 0; i < one.parts.size(); ++i) {
    CHECK(many.parts.id[i] == one.parts.id[i]);
    CHECK(many.parts.position[i].x == one.parts.position[i].x);
    CHECK(many.parts.position[i].y == one.parts.position[i].y);
    CHECK(many.parts.position[i].z == one.parts.position[i].z);
    CHECK(many.parts.velocity[i].x == one.parts.velocity[i].x);
    CHECK(many.parts.omega[i].z == one.parts.omega[i].z);
  }
  CHECK(many.nlist.builds == one.nlist.builds);
}

TEST_CASE("slab domain: sheared across the Lees-Edwards boundary, any rank count, to round-off") {
  // Strain offsets: none, a quarter of the box, and short of the fold at L_x/2, which the window
  // crosses (the offset jumps to -L_x/2 at the next rebuild); slabs along z, along y (the ghosts
  // that cross the sheared boundary carry the x-shift of the sliding image) and along x (cut
  // across the sliding images: a ghost is chosen through the shifted image, and the particles
  // stream out of their slabs between rebuilds), and the 3-d grid (2 x 2 x 2 on 8 ranks).
  for (const auto& layout : {slabs_along(2), slabs_along(1), slabs_along(0), balanced()})
    for (double strain0 : {0.0, 0.25, 0.48}) {
      CAPTURE(layout_name(layout));
      CAPTURE(strain0);
      serial_sim one;
      mpi_sim many;
      many.domain = parallel::grid_domain(MPI_COMM_WORLD, layout);
      set_up(one, 7, 0.3);
      start_from(one, many, strain0);
      for (int k = 0; k < 300; ++k) {
        one.advance();
        many.advance();
      }
      const comparison c = compare(one, many);
      check_same_state(c);
      if (world_rank() == 0)
        MESSAGE("ranks " << world_size() << " " << layout_name(layout) << " "
                << parallel::grid_domain::grid_text(many.domain.dims()) << ": max |dx| " << c.position);
    }
}

TEST_CASE("slab domain: contact history travels with migrating particles") {
  // The whole sheared box drifts along z at 50 γ̇ d (a Galilean boost: no force changes), so the
  // particles cross slab boundaries all the time, and a skin of 0.015 d rebuilds — and migrates —
  // every second step: every contact whose particle changes rank must arrive with its spring and
  // age, or its force differs at once.
  serial_sim one;
  mpi_sim many;
  many.domain = parallel::grid_domain(MPI_COMM_WORLD, slabs_along(2));
  const vec3 drift{0, 0, 50};
  start_drifting(one, many, drift);
  const std::size_t builds0 = one.nlist.builds;
  const double t0 = one.time;
  for (int k = 0; k < 300; ++k) {
    one.advance();
    many.advance();
    const double n = many.domain.sum(static_cast<double>(many.parts.n_owned()));
    REQUIRE(n == static_cast<double>(one.parts.size()));
  }
  CHECK(one.nlist.builds - builds0 >= 140);
  const double migrated = many.domain.sum(static_cast<double>(many.domain.statistics().migrations));
  const double records = many.domain.sum(static_cast<double>(many.domain.statistics().records_sent));
  // Boundary crossings expected from the drift alone: N × (drift distance / slab thickness); the
  // peculiar motion (~0.01 d over the window) changes that by a few per cent.
  const double expected = static_cast<double>(one.parts.size()) * drift.z * (one.time - t0) * world_size() / one.box.length().z;
  if (world_size() > 1) {
    CHECK(migrated > 0.8 * expected);
    CHECK(migrated < 1.2 * expected);
    CHECK(records > 2 * migrated);  // each with its contacts (Z ≈ 4 here)
  }
  const comparison c = compare(one, many);
  check_same_state(c);
  if (world_rank() == 0) MESSAGE("ranks " << world_size() << ": migrations " << migrated << " (drift alone: " << expected << "), records " << records << ", max |dx| " << c.position);
}

TEST_CASE("grid domain: the grid chosen for the box, and particles crossing its edges and corners") {
  // The grid with the fewest ghosts (the least shell volume of a list cutoff, 1.3 d, around
  // each sub-domain; ties cut z, then y, before x). The 7 d test box: slabs along z on every rank
  // count up to 8 (2 x 2 x 2 sub-domains of 3.5 d would hold more ghosts than slabs of 0.9 d). A
  // 28 d cube: slabs up to 4 ranks, 1 x 2 x 4 on 8 (shell volumes 1718 d³ per rank, against 1830
  // for 2 x 2 x 2 and 2038 for slabs); a 56 x 14 x 14 d box: slabs along x.
  {
    mpi_sim s;
    set_up(s, 7, 0.3);
    s.initialize();
    const std::array<int, 3> d = s.domain.dims();
    CHECK(d == std::array<int, 3>{1, 1, world_size()});
    CHECK(s.domain.coordinates()[2] == world_rank());
    auto chosen = [](vec3 hi, std::array<int, 3> given = {0, 0, 0}) {
      parallel::grid_domain g(MPI_COMM_WORLD, given);
      g.lay_out(boundary::periodic_box({0, 0, 0}, hi), 1.3);
      return g.dims();
    };
    const int P = world_size();
    CHECK(chosen({28, 28, 28}) == (P == 8 ? std::array<int, 3>{1, 2, 4} : std::array<int, 3>{1, 1, P}));
    CHECK(chosen({56, 14, 14}) == std::array<int, 3>{P, 1, 1});
    if (P % 2 == 0) CHECK(chosen({28, 28, 28}, {0, 2, 0}) == std::array<int, 3>{1, 2, P / 2});  // given y
  }
  // The sheared box drifting along a diagonal at 30 γ̇ d per axis, on the balanced grid, rebuilding
  // (and migrating) every second step: particles cross the grid's faces, edges and corners, each
  // with its contacts' records. Same state as one process, as in the drift along z.
  serial_sim one;
  mpi_sim many;
  many.domain = parallel::grid_domain(MPI_COMM_WORLD, balanced());
  const vec3 drift{30, 30, 30};
  start_drifting(one, many, drift);
  const double t0 = one.time;
  for (int k = 0; k < 300; ++k) {
    one.advance();
    many.advance();
    REQUIRE(many.domain.sum(static_cast<double>(many.parts.n_owned())) == static_cast<double>(one.parts.size()));
  }
  const auto& st = many.domain.statistics();
  const double migrated = many.domain.sum(static_cast<double>(st.migrations));
  const double corners = many.domain.sum(static_cast<double>(st.corner_migrations));
  // Crossings from the drift alone, N × Σ_a (drift_a t / L_a) d_a, each a migration; a particle
  // crossing two faces between two rebuilds (an edge or a corner) migrates once.
  const std::array<int, 3> d = many.domain.dims();
  double expected = 0;
  for (int a = 0; a < 3; ++a)
    if (d[a] > 1) expected += static_cast<double>(one.parts.size()) * drift[a] * (one.time - t0) * d[a] / one.box.length()[a];
  if (world_size() > 1) {
    CHECK(migrated > 0.8 * expected);
    CHECK(migrated < 1.2 * expected);
  }
  const comparison c = compare(one, many);
  check_same_state(c);
  if (world_rank() == 0)
    MESSAGE("ranks " << world_size() << " grid " << parallel::grid_domain::grid_text(d) << ": migrations " << migrated
            << " (drift alone: " << expected << "), across edges or corners " << corners << ", max |dx| " << c.position);
}

TEST_CASE("grid domain: a chain of touching particles through a corner of the grid") {
  // Three adhesive (JKR) particles bonded in a chain on the diagonal of an 8 d periodic box,
  // spinning (so their tangential springs load and slide) and moving along the diagonal at
  // 5 (1, 1, 1) d/t through the point (4, 4, 4): on 8 ranks (2 x 2 x 2) that is the corner of all
  // eight sub-domains, on 4 (1 x 2 x 2) an edge, on 2 a face. Each particle crosses it once,
  // between two rebuilds, so it migrates once, to the rank diagonally opposite, with the records
  // of its two bonds, which hold all along (a lost record would restart a bond at age 0 with no
  // spring, a duplicated one be two entries for the pair).
  using psim = simulation<contact::jkr, boundary::periodic_box, integrate::velocity_verlet, feats>;
  using pmpi = simulation<contact::jkr, boundary::periodic_box, integrate::velocity_verlet, feats, parallel::grid_domain>;
  auto build = [](auto& s) {
    s.box = boundary::periodic_box({0, 0, 0}, {8, 8, 8});
    contact::jkr_params p;
    p.E_star = 1e5;
    p.w = 0.5;
    p.gamma_n = 20;
    p.kt = 2e4;
    p.gamma_t = 20;
    p.mu = 0.3;
    s.contact = p;
    s.nlist.skin = 0.3;
    const double step = 0.999 / std::sqrt(3.0);  // per axis: centre distance 0.999 d
    for (int k = 0; k < 3; ++k) {
      const double c = 3.9 - step * k;  // the leader just short of the corner
      s.parts.add({c, c, c}, 0.5, 1.0, {5, 5, 5});
      s.parts.omega.back() = {0, 4.0 * (k - 1), 2.0 * k};
    }
    s.dt = s.collision_time() / 50;
  };
  psim one;
  pmpi many;
  many.domain = parallel::grid_domain(MPI_COMM_WORLD, balanced());
  build(one);
  build(many);
  one.initialize();
  many.initialize();
  auto trailing = [&] {
    double x = 8;
    for (const vec3& r : one.parts.position) x = std::min(x, r.x);
    return x;
  };
  while (trailing() < 4.3) {  // until the last one is past the corner
    one.advance();
    many.advance();
  }
  const auto& st = many.domain.statistics();
  const double migrated = many.domain.sum(static_cast<double>(st.migrations));
  const double corners = many.domain.sum(static_cast<double>(st.corner_migrations));
  const std::array<int, 3> d = many.domain.dims();
  const int cut = (d[0] == 2) + (d[1] == 2) + (d[2] == 2);  // axes cut at 4 d (and 0): the chain's crossings
  if (cut == (d[0] > 1) + (d[1] > 1) + (d[2] > 1) && cut > 0) {
    CHECK(migrated == 3);
    CHECK(corners == (cut >= 2 ? 3 : 0));
  }
  const comparison c = compare(one, many);
  check_same_state(c);
  CHECK(contacts_of(one).size() == 2);  // the chain's two contacts were compared, still touching
  if (world_rank() == 0)
    MESSAGE("ranks " << world_size() << " grid " << parallel::grid_domain::grid_text(d) << ": migrations " << migrated
            << ", across edges or corners " << corners << ", max |dx| " << c.position);
}

TEST_CASE("grid domain: sub-domains reach beyond the open ends of a non-periodic axis") {
  // Two particles colliding 2 d above the top of a box open along z (nothing holds them in), across
  // the y = 4 face of the grid (on 4 and 8 ranks): the outer sub-domains along z extend past the
  // box, so each is the other's ghost (measured from the box's top, the gap would exceed a cutoff).
  using obox = boundary::orthogonal_box<true, true, false>;
  using osim = simulation<law, obox, integrate::velocity_verlet, feats>;
  using ompi = simulation<law, obox, integrate::velocity_verlet, feats, parallel::grid_domain>;
  auto build = [](auto& s) {
    s.box = obox({0, 0, 0}, {8, 8, 8});
    s.contact = scenes::homogeneous_shear_contact<law>(scenes::homogeneous_shear_params{});
    s.nlist.skin = 0.3;
    s.parts.add({4.5, 3.3, 10}, 0.5, 1.0, {0, 1, 0});
    s.parts.add({4.5, 4.7, 10}, 0.5, 1.0, {0, -1, 0});
    s.dt = s.collision_time() / 50;
  };
  osim one;
  ompi many;
  many.domain = parallel::grid_domain(MPI_COMM_WORLD, balanced());
  build(one);
  build(many);
  one.initialize();
  many.initialize();
  while (one.time < 0.5) {  // contact at t = 0.2, over within a collision time
    one.advance();
    many.advance();
  }
  REQUIRE(one.parts.velocity[0].y < 0);  // they bounced
  const comparison c = compare(one, many);
  check_same_state(c);
}

TEST_CASE("slab domain: the sampler's measurements reduce over ranks") {
  // Stress (kinetic and contact, solidlike and fluidlike), temperatures, coordination, order
  // parameter and solid fraction of the box and of slabs along y (with the slab mean velocity
  // removed), against the single process at the same step. The states differ by round-off
  // (~1e-14, above), so do the sums; 1e-9 relative is far above that and far below the 1/N
  // change of one particle counted twice or lost (N = 393).
  for (const auto& layout : {slabs_along(2), slabs_along(1), balanced()}) {
    CAPTURE(layout_name(layout));
    serial_sim one;
    mpi_sim many;
    many.domain = parallel::grid_domain(MPI_COMM_WORLD, layout);
    set_up(one, 7, 0.3);
    start_from(one, many, 0.2);
    for (int k = 0; k < 99; ++k) {
      one.advance();
      many.advance();
    }
    one.advance<true>();
    many.advance<true>();
    for (auto mean : {measure::mean_velocity::box, measure::mean_velocity::slab}) {
      measure::sampler_options o;
      o.slabs = mean == measure::mean_velocity::slab ? 4 : 1;
      o.mean = mean;
      measure::sampler<serial_sim> s1(o);
      measure::sampler<mpi_sim> sN(o);
      const measure::snapshot a = s1(one), b = sN(many);
      auto close = [](double x, double y, double scale) { return std::abs(x - y) <= 1e-9 * scale; };
      REQUIRE(b.slab.size() == a.slab.size());
      for (std::size_t r = 0; r <= a.slab.size(); ++r) {
        const auto& x = r == 0 ? a.box : a.slab[r - 1];
        const auto& y = r == 0 ? b.box : b.slab[r - 1];
        CAPTURE(r);
        const double sig = std::abs(measure::pressure(x.stress.total()));
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) {
            CHECK(close(y.stress.kinetic(i, j), x.stress.kinetic(i, j), sig));
            CHECK(close(y.stress.contact(i, j), x.stress.contact(i, j), sig));
            CHECK(close(y.stress.contact_solid(i, j), x.stress.contact_solid(i, j), sig));
            CHECK(close(y.stress.kinetic_fluid(i, j), x.stress.kinetic_fluid(i, j), sig));
          }
        CHECK(y.particles == x.particles);
        CHECK(close(y.contacts, x.contacts, 1));
        CHECK(close(y.enduring, x.enduring, 1));
        CHECK(close(y.temperature(), x.temperature(), x.temperature()));
        CHECK(close(y.rotational_temperature(), x.rotational_temperature(), x.rotational_temperature()));
        CHECK(close(y.solid_fraction(), x.solid_fraction(), 1));
        CHECK(y.volume == x.volume);
      }
      CHECK(a.box.enduring > 0);  // the order parameter is not trivially 0 = 0
    }
  }
}

TEST_CASE("slab domain: the flagship run, volume- and pressure-controlled and oscillatory") {
  // scenes::shear_run over ranks against the single process: the averages after a short window
  // (0.15 strain units after 0.05 of warm-up). The protocols steer the box from the reduced
  // measurements (the height from σ_yy), so every rank must take the same decision at every
  // sample. Round-off grows over the ~1400 steps to ~1e-9 relative in the averages and the
  // height (measured: 1.0e-9 in the height at 3 ranks; the height control feeds the stress back);
  // 1e-7 is far below a difference in what is measured or how the box is driven.
  for (int protocol = 0; protocol < 3; ++protocol) {
    CAPTURE(protocol);
    scenes::shear_run_options o;
    o.scene.box = 7;
    o.warmup = 0.05;
    o.strain = 0.15;
    o.sample_every = 5;
    if (protocol == 1) o.protocol.pressure = 300, o.protocol.pressure_relaxation = 0.05;
    if (protocol == 2) o.protocol.amplitude = 0.1, o.protocol.omega = 20;
    scenes::shear_run<law, integrate::velocity_verlet> one(o);
    scenes::shear_run<law, integrate::velocity_verlet, parallel::slab_domain> many(o);
    one.advance();
    many.advance();
    CHECK(many.ranks() == world_size());
    CHECK(many.particle_count() == one.sim.parts.size());
    CHECK(many.averages.samples() == one.averages.samples());
    auto rel = [](measure::estimate a, measure::estimate b) { return std::abs(a.value - b.value) / std::abs(b.value); };
    CHECK(rel(many.averages.shear_stress(), one.averages.shear_stress()) < 1e-7);
    CHECK(rel(many.averages.pressure(), one.averages.pressure()) < 1e-7);
    CHECK(rel(many.averages.temperature(), one.averages.temperature()) < 1e-7);
    CHECK(rel(many.averages.coordination(), one.averages.coordination()) < 1e-7);
    CHECK(rel(many.averages.order_parameter(), one.averages.order_parameter()) < 1e-7);
    CHECK(rel(many.averages.solid_fraction(), one.averages.solid_fraction()) < 1e-7);
    if (protocol == 1) CHECK(std::abs(many.sim.box.length().y - one.sim.box.length().y) < 1e-7 * one.sim.box.length().y);
    if (protocol == 2) CHECK(std::abs(many.response.storage_modulus() - one.response.storage_modulus()) <
                             1e-7 * std::abs(one.response.storage_modulus()));
    if (protocol == 1) CHECK(std::abs(one.sim.box.length().y - 7) > 1e-3);  // the height did move
  }
}

TEST_CASE("slab domain: a checkpoint of a run over ranks resumes on any rank count") {
  // 300 steps over the ranks, a checkpoint (one single-process image, gathered on rank 0 and
  // sent to all), then 300 more steps resumed on one process and on all the ranks, against the
  // uninterrupted single process: the same to round-off (the checkpoint's list is rebuilt, so
  // the rebuild steps shift; see the tolerance note at the top).
  serial_sim ref;
  mpi_sim many;
  set_up(ref, 7, 0.3);
  start_from(ref, many, 0.1);
  for (int k = 0; k < 300; ++k) {
    ref.advance();
    many.advance();
  }
  const std::vector<std::byte> image = checkpoint_image<serial_sim>(many);
  serial_sim one;
  mpi_sim again;
  io::decode_checkpoint(image, one);
  io::decode_checkpoint(image, again);
  again.domain.distribute_loaded(again);
  CHECK(again.domain.sum(static_cast<double>(again.parts.n_owned())) == static_cast<double>(ref.parts.size()));
  for (int k = 0; k < 300; ++k) {
    ref.advance();
    one.advance();
    again.advance();
  }
  check_same_state(compare(ref, again));  // resumed on the ranks
  double worst = 0;  // resumed on one process
  std::vector<std::size_t> at(ref.parts.size());
  for (std::size_t i = 0; i < ref.parts.size(); ++i) at[ref.parts.id[i]] = i;
  for (std::size_t i = 0; i < one.parts.size(); ++i)
    worst = std::max(worst, norm(image_difference(ref.box, one.parts.position[i] - ref.parts.position[at[one.parts.id[i]]])));
  CHECK(one.parts.size() == ref.parts.size());
  CHECK(worst < 1e-8);
  CHECK(one.history_table().entries().size() > 0);
}

TEST_CASE_TEMPLATE("slab domain: ranks that own no particle", I, integrate::velocity_verlet, integrate::leapfrog,
                   integrate::gear) {
  // A dilute cluster across the middle of a tall periodic box: with 4 or 8 ranks along z, the
  // upper ones own nothing for the whole run (and hold at most ghosts). Then the same cluster
  // rising at 8 d over the window (a Galilean boost): it enters ranks that owned nothing, which
  // must take the integrator's rows of their arrivals as they are (a rank with no particle
  // cannot tell a started integrator from one that has not started).
  using psim = simulation<law, boundary::periodic_box, I, feats>;
  using pmpi = simulation<law, boundary::periodic_box, I, feats, parallel::slab_domain>;
  for (bool rising : {false, true}) {
    CAPTURE(rising);
    auto build = [&](auto& s) {
      dilute_cluster(s, true);
      if (rising)
        for (auto& v : s.parts.velocity) v.z += 8.0 / (300 * s.dt);
    };
    psim one;
    pmpi many;
    build(one);
    build(many);
    one.initialize();
    many.initialize();
    bool was_empty = false, filled_after_empty = false;
    for (int k = 0; k < 300; ++k) {
      one.advance();
      many.advance();
      was_empty = was_empty || many.parts.n_owned() == 0;
      filled_after_empty = filled_after_empty || (was_empty && many.parts.n_owned() > 0);
    }
    if (!rising && world_size() >= 4 && world_rank() == world_size() - 1) CHECK(many.parts.n_owned() == 0);
    if (rising && world_size() >= 4) CHECK(many.domain.any(filled_after_empty));
    const particles all = parallel::gather_particles(many.parts, MPI_COMM_WORLD, 0);
    if (world_rank() == 0) {
      REQUIRE(all.size() == one.parts.size());
      double worst = 0;
      for (std::size_t i = 0; i < one.parts.size(); ++i) {
        const std::size_t k = one.parts.id[i];
        vec3 d = all.position[k] - one.parts.position[i];
        for (int a = 0; a < 3; ++a) d[a] -= one.box.length()[a] * std::round(d[a] / one.box.length()[a]);
        worst = std::max(worst, norm(d));
      }
      CHECK(worst < 1e-8);
    }
  }
}

TEST_CASE("slab domain: a parallel .pvtp, one piece per rank; a piece that cannot be written stops every rank") {
  namespace fs = std::filesystem;
  mpi_sim s;
  set_up(s, 7, 0.3);
  s.initialize();
  for (int k = 0; k < 20; ++k) s.advance();
  const int rank = world_rank(), ranks = world_size();
  // (one folder per rank count: ctest may run the mpi_np cases side by side)
  const fs::path dir = fs::temp_directory_path() / ("rheodem_mpi_pvtp_" + std::to_string(ranks));
  if (rank == 0) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  s.domain.barrier();
  auto slurp = [](const std::string& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string path = (dir / "frame.pvtp").string();
  io::write_pvtp(path, s);
  // this rank's piece is the .vtp of the particles it owns (the partition case above: every id once)
  std::ostringstream own(std::ios::binary);
  io::write_vtp(own, s);
  CHECK(slurp(io::pvtp_piece_file(path, rank)) == own.str());
  CHECK(own.str().find("NumberOfPoints=\"" + std::to_string(s.parts.n_owned()) + "\"") != std::string::npos);
  if (rank == 0) {
    const std::string h = slurp(path);
    std::size_t listed = 0;
    for (auto at = h.find("<Piece Source="); at != std::string::npos; at = h.find("<Piece Source=", at + 1)) ++listed;
    CHECK(listed == static_cast<std::size_t>(ranks));
    for (int r = 0; r < ranks; ++r)
      CHECK(h.find("<Piece Source=\"frame_" + std::to_string(r) + ".vtp\"/>") != std::string::npos);
  }
  // A folder where the last rank's piece should go: that rank cannot write it, and every rank
  // throws (none is left waiting for the header), the last one with the piece's name.
  const std::string blocked = (dir / "blocked.pvtp").string();
  if (rank == 0) fs::create_directory(io::pvtp_piece_file(blocked, ranks - 1));
  s.domain.barrier();
  std::string what;
  try {
    io::write_pvtp(blocked, s);
  } catch (const io_error& e) {
    what = e.what();
  }
  CAPTURE(what);
  CHECK(!what.empty());
  if (rank == ranks - 1) CHECK(what.find(io::pvtp_piece_file(blocked, ranks - 1)) != std::string::npos);
  s.domain.barrier();
  if (rank == 0) CHECK(!fs::exists(blocked));  // no header for an incomplete set
  s.domain.barrier();
  if (rank == 0) fs::remove_all(dir);
}

TEST_CASE("sparse exchange: what all_to_all delivers, in rank order, round after round") {
  // 200 exchanges back to back (the tag alternating as grid_domain does), each rank sending to a
  // random few ranks (itself included, sometimes none at all) buffers of random length and
  // content: every rank must receive exactly all_to_all's bytes and source offsets.
  const int P = world_size(), me = world_rank();
  const counter_rng stream(1234, static_cast<std::uint64_t>(me));
  auto gen = stream.make_cursor();
  std::size_t bytes = 0;
  for (int round = 0; round < 200; ++round) {
    std::vector<std::vector<char>> out(P);
    for (int r = 0; r < P; ++r)
      if (gen.uniform() < 0.3) {
        out[r].resize(static_cast<std::size_t>(gen.uniform() * 40));
        for (auto& c : out[r]) c = static_cast<char>(gen.uniform() * 256);
      }
    std::vector<int> from_sparse, from_all;
    const std::vector<char> sparse = parallel::sparse_exchange(MPI_COMM_WORLD, out, 0x5230 + (round & 1), &from_sparse);
    const std::vector<char> all = parallel::all_to_all(MPI_COMM_WORLD, out, &from_all);
    CHECK(sparse == all);
    CHECK(from_sparse == from_all);
    bytes += all.size();
  }
  CHECK(bytes > 0);
}

TEST_CASE("slab domain: a blow-up on one rank stops every rank, with its message") {
  // The per-step guards look at the particles a rank holds; a rank that stopped alone would leave
  // the others waiting in the next exchange. One particle of the dilute cluster of the case above
  // is sent off into the empty part of the box at 0.6 d per step (the guard's bound is 0.5 d), and
  // then one gets a non-finite velocity: every rank must throw, naming the particle.
  using pmpi = simulation<law, boundary::periodic_box, integrate::velocity_verlet, feats, parallel::slab_domain>;
  for (int kind : {0, 1}) {
    CAPTURE(kind);
    pmpi s;
    dilute_cluster(s, false);
    s.initialize();
    for (int k = 0; k < 10; ++k) s.advance();
    const std::uint32_t victim = 49;  // the top layer's last particle: nothing above it
    for (std::size_t i = 0; i < s.parts.n_owned(); ++i)
      if (s.parts.id[i] == victim) s.parts.velocity[i] = kind == 0 ? vec3{0, 0, 0.6 / s.dt} : vec3{std::nan(""), 0, 0};
    std::string what;
    try {
      s.advance();
    } catch (const instability_error& e) {
      what = e.what();
    }
    CAPTURE(what);
    CHECK(what.find(kind == 0 ? "kinetic energy explosion" : "non-finite position") != std::string::npos);
    CHECK(what.find("particle id 49") != std::string::npos);
    s.domain.barrier();  // every rank got here: none waits for another
  }
}

TEST_CASE_TEMPLATE("slab domain: integrators with their own state (leapfrog, Gear) over ranks", I, integrate::leapfrog,
                   integrate::gear) {
  // Leapfrog keeps half-step velocities, Gear its scaled derivatives; both advance the contacts'
  // springs with step velocities of their own (the drift's), which the pairs with a ghost read
  // from the ghost's owner. Three runs against one process, tolerances as in the header comment:
  // (1) sheared across the fold of the Lees-Edwards boundary with slabs along y; (2) drifting
  // along z at 50 gamma-dot d with a skin of 0.015 d, so that the list is rebuilt, and particles
  // migrate with their integrator rows, every second step (a rebuild falls between the
  // predictor and the force evaluation: the step's chord velocities migrate too); (3) a checkpoint
  // of the ranks' run (gathered by id) resumed on the ranks.
  using serial_t = simulation<law, boundary::lees_edwards, I, feats>;
  using mpi_t = simulation<law, boundary::lees_edwards, I, feats, parallel::slab_domain>;
  {
    serial_t one;
    mpi_t many;
    many.domain = parallel::slab_domain(MPI_COMM_WORLD, 1);
    set_up(one, 7, 0.3);
    start_from(one, many, 0.48);
    for (int k = 0; k < 300; ++k) {
      one.advance();
      many.advance();
    }
    const comparison c = compare(one, many);
    check_same_state(c);
    if (world_rank() == 0) MESSAGE(std::string(I::name) << ", ranks " << world_size() << ", across the fold: max |dx| " << c.position);
  }
  serial_t one;
  mpi_t many;
  const vec3 drift{0, 0, 50};
  start_drifting(one, many, drift);
  const std::size_t builds0 = one.nlist.builds;
  const double t0 = one.time;
  for (int k = 0; k < 300; ++k) {
    one.advance();
    many.advance();
  }
  CHECK(one.nlist.builds - builds0 >= 140);
  const double migrated = many.domain.sum(static_cast<double>(many.domain.statistics().migrations));
  // as in the velocity Verlet case: N x (drift distance / slab thickness), within a few per cent
  const double expected = static_cast<double>(one.parts.size()) * drift.z * (one.time - t0) * world_size() / one.box.length().z;
  if (world_size() > 1) CHECK(migrated > 0.8 * expected);
  comparison c = compare(one, many);
  check_same_state(c);
  if (world_rank() == 0) MESSAGE(std::string(I::name) << ", ranks " << world_size() << ", drifting: migrations " << migrated << ", max |dx| " << c.position);
  // (3) the checkpoint
  const std::vector<std::byte> image = checkpoint_image<serial_t>(many);
  mpi_t again;
  io::decode_checkpoint(image, again);
  again.domain.distribute_loaded(again);
  for (int k = 0; k < 300; ++k) {
    one.advance();
    again.advance();
  }
  c = compare(one, again);
  check_same_state(c);
}

namespace {
using couette_feats = features<scene_features{.walls = 3, .gravity = true, .track_age = true}>;
using couette_serial = simulation<law, boundary::couette_box, integrate::velocity_verlet, couette_feats>;
using couette_mpi = simulation<law, boundary::couette_box, integrate::velocity_verlet, couette_feats, parallel::grid_domain>;

/// A small open-top Couette slice (5 × 5 d, N = 153, k_n = 2e4 m g/d) poured and settled for
/// 1.5 t0 on one process with the walls at rest, then the moving wall starts at 5 sqrt(g d) and
/// the whole scene is boosted by `boost` along x (walls and floor included: the physics is the
/// unboosted scene's, but the particles cross slabs along x all the time). The distributed run
/// starts from that state: particles (forces included), walls, their records and the contacts'.
void start_couette(couette_serial& one, couette_mpi& many, double boost, double skin) {
  scenes::couette_slice_params p;
  p.length_x = 5;
  p.gap = 5;
  p.fill_height = 5;
  p.kn = 2e4;
  p.skin = skin;
  auto g = scenes::setup_couette_slice(one, p);
  one.initialize();
  while (one.time < 1.5) one.advance();
  g.set_motion(one, 5 + boost, 0);
  one.walls[boundary::couette_slice::fixed_wall].velocity.x = boost;
  one.walls[boundary::couette_slice::floor_wall].velocity.x = boost;
  for (auto& v : one.parts.velocity) v.x += boost;
  continue_on_ranks(one, many);
}

/// Largest difference of the wall records (by particle id) between the single process and the
/// distributed run's single-process copy on rank 0 (gather_simulation), and the count of wall
/// contacts touching in one and not the other. Every rank gets the result.
std::array<double, 4> compare_walls(const couette_serial& one, const couette_mpi& many) {
  const couette_serial copy = many.domain.gather_simulation<couette_serial>(many);
  std::array<double, 4> d{};  // ut, age, mismatched touching flags, wall contacts
  if (world_rank() == 0) {
    REQUIRE(copy.wall_records.size() == one.parts.size());
    std::vector<std::size_t> at(one.parts.size());
    for (std::size_t i = 0; i < one.parts.size(); ++i) at[one.parts.id[i]] = i;
    for (std::size_t k = 0; k < copy.parts.size(); ++k)
      for (std::size_t w = 0; w < couette_serial::n_walls; ++w) {
        const auto& a = copy.wall_records[k][w];
        const auto& b = one.wall_records[at[copy.parts.id[k]]][w];
        if (a.touching != b.touching) d[2] += 1;
        if (!a.touching || !b.touching) continue;
        d[0] = std::max(d[0], norm(a.ut - b.ut));
        d[1] = std::max(d[1], std::abs(a.age - b.age));
        d[3] += 1;
      }
  }
  MPI_Bcast(d.data(), 4, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return d;
}
}  // namespace

TEST_CASE("slab domain: the walled Couette slice with gravity, slabs along x, y, z and a grid, to round-off") {
  // The settled bed sheared by the sliding wall: particle-wall contacts on the floor and both side
  // walls form, slide (mu_w = 1, wall gamma_t = 20) and break on every rank. Along x the scene drifts at 20
  // sqrt(g d) with a skin of 0.05 d, so particles touching the walls and the floor migrate
  // (with their wall records) every few steps; along y the walls belong to the end ranks; along z
  // the upper ranks own nothing once the bed has fallen (the top sub-domains reach past the box's
  // open top, the bottom ones below the floor); the 3-d grid does all of it at once (drifting
  // along x where x is cut). Tolerances as in the Lees-Edwards case
  // (the header comment); the wall force is a sum over ~40 contacts of ~10 m g each, summed in
  // another order over ranks: 1e-8 relative to its size.
  for (const auto& layout : {slabs_along(0), slabs_along(1), slabs_along(2), balanced()}) {
    CAPTURE(layout_name(layout));
    couette_serial one;
    couette_mpi many;
    many.domain = parallel::grid_domain(MPI_COMM_WORLD, layout);
    const bool cut_x = layout == slabs_along(0) || layout[0] > 1;
    const double boost = cut_x ? 20.0 : 0.0;
    const double skin = cut_x ? 0.05 : 0.3;
    start_couette(one, many, boost, skin);
    double wall_force = 0, wall_force_scale = 0;
    for (int k = 0; k < 600; ++k) {
      one.advance();
      many.advance();
      for (std::size_t w = 0; w < couette_serial::n_walls; ++w) {
        wall_force = std::max(wall_force, norm(many.wall_force[w] - one.wall_force[w]));
        wall_force_scale = std::max(wall_force_scale, norm(one.wall_force[w]));
      }
    }
    CHECK(many.domain.sum(static_cast<double>(many.parts.n_owned())) == static_cast<double>(one.parts.size()));
    const comparison c = compare(one, many);
    check_same_state(c);
    CHECK(wall_force_scale > 10);  // the floor carries the bed's weight, ~N m g
    CHECK(wall_force < 1e-8 * wall_force_scale);
    const auto w = compare_walls(one, many);
    CHECK(w[3] >= 10);  // wall contacts were there to compare (19 measured)
    CHECK(w[2] == 0);
    CHECK(w[0] < 1e-8);
    CHECK(w[1] < 1e-12);
    const double migrated = many.domain.sum(static_cast<double>(many.domain.statistics().migrations));
    if (many.domain.dims()[0] > 1) CHECK(migrated > static_cast<double>(one.parts.size()));
    if (world_rank() == 0)
      MESSAGE("couette, ranks " << world_size() << " " << layout_name(layout) << " "
              << parallel::grid_domain::grid_text(many.domain.dims()) << ": max |dx| " << c.position << ", wall force "
              << wall_force << " of " << wall_force_scale << ", wall contacts " << w[3] << ", migrations " << migrated);
  }
}

/// The list a rank builds on its windowed grid against the one the whole-box grid gives for the
/// same particles (built afresh, no window): the same pairs, images and order. Where a window is
/// expected (`windows`: a cut axis whose grown sub-box is narrower than the box, and for a sliding
/// x a cut y as well), every rank has one and the ranks' grids hold fewer cells than the whole box's.
template <class Sim>
void check_window_list(Sim& s, bool windows, const std::string& what) {
  CAPTURE(what);
  s.rebuild();  // the list of the present positions, on the rank's window
  auto whole = s.nlist;
  whole.window = {};
  whole.build(s.parts, s.box, s.time);
  CHECK(whole.offsets == s.nlist.offsets);
  CHECK(whole.partner == s.nlist.partner);
  CHECK(whole.image == s.nlist.image);
  CHECK(s.nlist.grid.count() <= whole.grid.count());
  const double with = s.domain.sum(s.nlist.window.any() ? 1.0 : 0.0);
  if (world_size() == 1) CHECK(with == 0);  // nothing cut: the single process's grid
  if (world_size() > 1 && windows) {
    CHECK(with == world_size());
    CHECK(s.domain.sum(static_cast<double>(s.nlist.grid.count())) <
          s.domain.sum(static_cast<double>(whole.grid.count())));
  }
}

TEST_CASE("grid domain: the neighbour grid covers the rank's share, the list is the whole box's") {
  // Sheared boxes at offsets 0, a quarter of the box and short of the fold at L_x/2, every layout
  // (a window along y carries the sliding rows' x-offset into the binned images; along x it needs
  // one along y), 60 steps in (rebuilds, migrations, a fold at 0.48), and the walled Couette slice.
  for (const auto& layout : {slabs_along(2), slabs_along(1), slabs_along(0), balanced()})
    for (double strain0 : {0.0, 0.25, 0.48}) {
      serial_sim one;
      mpi_sim many;
      many.domain = parallel::grid_domain(MPI_COMM_WORLD, layout);
      set_up(one, 7, 0.3);
      start_from(one, many, strain0);
      for (int k = 0; k < 60; ++k) many.advance();
      if (strain0 > 0) CHECK(std::abs(many.box.tilt_xy()) > 1);  // the sliding rows' offset is not small
      // (slabs along x: no window, y is uncut and the sliding rows would carry images out of it)
      check_window_list(many, layout != slabs_along(0), layout_name(layout) + " at strain " + std::to_string(strain0));
    }
  for (const auto& layout : {slabs_along(0), slabs_along(1), balanced()}) {
    couette_serial one;
    couette_mpi many;
    many.domain = parallel::grid_domain(MPI_COMM_WORLD, layout);
    start_couette(one, many, 0, 0.3);
    for (int k = 0; k < 60; ++k) many.advance();
    // (x slabs of the 5 d slice: on 2 ranks the grown sub-box is wider than the box, on 3 as
    // many cells wide as the box; not a case for counting cells)
    check_window_list(many, layout != slabs_along(0) || world_size() > 3, "couette, " + layout_name(layout));
  }
}

TEST_CASE("slab domain: the Couette run's measurements and checkpoints over ranks") {
  // scenes::couette_run over the ranks (slabs along x) against one process. The single process
  // settles the bed (1.5 t0: fallen onto the floor, still compacting) and saves it; the ranks
  // resume that file (a settle is thousands of steps, over which two trajectories part by chaos,
  // not by error). Then 400 shear steps, samples every 20: wall stresses, bed height and top, the
  // profiles of nu, v_x and the order parameter, the stress series. The states differ by round-off
  // (~1e-13, the cases above), so do the sums: 1e-7 relative is far above that and far below one
  // particle or contact counted twice or lost (1/153 of a count). The same run stopped half way,
  // saved on the ranks and resumed on them continues to the same report.
  using couette_run_serial = scenes::couette_run<scenes::couette_system>;
  using couette_run_mpi = scenes::couette_run<scenes::couette_system_on<parallel::slab_domain>>;
  scenes::couette_slice_params p;
  p.length_x = p.gap = p.fill_height = 5;
  p.kn = 2e4;
  p.settle_min_time = 1.5;
  p.settle_kinetic = 1e9;  // settled as soon as the minimum time is up
  scenes::couette_run_plan plan;
  plan.warmup = 0;
  plan.sample_every = 20;
  plan.series_interval = 0.02;
  // the run's dt within 0.1 % (the packing's particle masses): 400 and 200 steps after rounding
  const double dt = law::collision_time(scenes::couette_particle_contact(p), 0.5, 1.0) / p.dt_fraction;
  plan.time = 400 * dt;
  scenes::couette_run_plan half = plan;
  half.time = 200 * dt;
  const std::string tag = std::to_string(world_size()) + "_" + std::to_string(world_rank());
  const std::string settled = "mpi_couette_settled_" + tag + ".bin";  // one per rank: same contents
  const std::string halfway = "mpi_couette_halfway_" + std::to_string(world_size()) + ".bin";
  couette_run_serial one(p, plan);
  REQUIRE(one.shear_steps == 400);
  one.save(settled);
  one.advance();
  auto check_same = [](const scenes::couette_results& a, const scenes::couette_results& b) {
    auto rel = [](double x, double y) { return std::abs(x - y) / std::max(std::abs(y), 1e-12); };
    CHECK(a.samples == b.samples);
    CHECK(rel(a.wall_shear_stress.value, b.wall_shear_stress.value) < 1e-7);
    CHECK(rel(a.wall_normal_stress.value, b.wall_normal_stress.value) < 1e-7);
    CHECK(rel(a.fixed_wall_shear_stress.value, b.fixed_wall_shear_stress.value) < 1e-7);
    CHECK(rel(a.bed_height.value, b.bed_height.value) < 1e-7);
    CHECK(rel(a.bed_top.value, b.bed_top.value) < 1e-7);
    CHECK(rel(a.order_parameter.value, b.order_parameter.value) < 1e-7);
    REQUIRE(a.nu.size() == b.nu.size());
    for (std::size_t k = 0; k < a.nu.size(); ++k) {
      CHECK(rel(a.nu[k], b.nu[k]) < 1e-7);
      // an empty bin has no v_x and one without contacts no order parameter (NaN in both)
      if (std::isnan(b.vx[k])) CHECK(std::isnan(a.vx[k]));
      else CHECK(std::abs(a.vx[k] - b.vx[k]) < 1e-9);  // absolute: a bin's mean v_x can be ~0
      if (std::isnan(b.op[k])) CHECK(std::isnan(a.op[k]));
      else CHECK(rel(a.op[k], b.op[k]) < 1e-7);
    }
  };
  const auto r1 = one.sampler.results();
  CHECK(r1.samples == 20);
  CHECK(r1.order_parameter.value > 0.01);  // enduring contacts were counted
  CHECK(r1.wall_shear_stress.value > 0);
  couette_run_mpi many(p, plan, settled);
  many.advance();
  check_same(many.sampler.results(), r1);
  REQUIRE(many.series.shear.size() == one.series.shear.size());
  for (std::size_t k = 0; k < one.series.shear.size(); ++k)
    CHECK(std::abs(many.series.shear[k] - one.series.shear[k]) <= 1e-7 * std::abs(one.series.shear[k]));
  CHECK(many.particle_count() == one.sim.parts.size());
  CHECK(many.ranks() == world_size());
  {
    couette_run_mpi first(p, half, settled);
    first.advance();
    first.save(halfway);
  }
  couette_run_mpi resumed(p, plan, halfway);
  resumed.advance();
  check_same(resumed.sampler.results(), r1);
  // Slabs given along y (across the gap) are kept, not turned to x as the default z slabs are
  // (on up to 2 ranks: a 5 d gap cut in more is thinner than the ghost cutoff).
  if (world_size() <= 2) {
    couette_run_mpi across(p, plan, settled, scenes::require_same_parameters{}, parallel::slab_domain(MPI_COMM_WORLD, 1));
    CHECK(across.sim.domain.axis() == 1);
    across.advance();
    CHECK(across.sim.domain.dims() == std::array<int, 3>{1, world_size(), 1});
    check_same(across.sampler.results(), r1);
  }
  many.sim.domain.barrier();
  std::remove(settled.c_str());
  if (world_rank() == 0) std::remove(halfway.c_str());
}

TEST_CASE("slab domain: keep_whole turns slabs off the axis to keep, and keeps others") {
  parallel::slab_domain z(MPI_COMM_WORLD, 2);
  z.keep_whole(2);  // the Couette slice's z: slabs along z go to x
  CHECK(z.axis() == 0);
  CHECK(z.dims() == std::array<int, 3>{0, 1, 1});
  parallel::slab_domain y(MPI_COMM_WORLD, 1);
  y.keep_whole(2);  // slabs along y stay
  CHECK(y.axis() == 1);
  parallel::slab_domain x(MPI_COMM_WORLD, 0);
  x.keep_whole(0);  // keeping x whole: slabs along y
  CHECK(x.axis() == 1);
  CHECK_THROWS_AS(x.keep_whole(3), domain_error);
}

TEST_CASE("slab domain: refuses what it does not support, with the reason") {
  mpi_sim s;
  s.domain = parallel::grid_domain(MPI_COMM_WORLD, {world_size() + 1, 1, 0});  // never divides the ranks
  set_up(s, 7, 0.3);
  CHECK_THROWS_WITH_AS(s.initialize(), doctest::Contains("does not fit the"), configuration_error);
  s.domain = parallel::grid_domain(MPI_COMM_WORLD, {world_size(), 1, 1});  // every rank in x: fits
  CHECK_NOTHROW(s.initialize());
  CHECK(s.domain.dims() == std::array<int, 3>{world_size(), 1, 1});
  CHECK_THROWS_AS(parallel::grid_domain(MPI_COMM_WORLD, {-1, 0, 0}), domain_error);
  CHECK_THROWS_AS(parallel::slab_domain(MPI_COMM_WORLD, 3), domain_error);
}

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  doctest::Context ctx(argc, argv);
  if (world_rank() != 0) ctx.setOption("out", "/dev/null");  // one report; failures set every rank's code
  int rc = ctx.run();
  int worst = 0;
  MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}
