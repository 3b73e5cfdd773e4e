// rheodem/contact/force_loop.hpp — the one templated force loop: neighbour iteration, images,
// relative velocities, Newton's third law, history bookkeeping and (on sampling steps only) the
// per-contact record needed by the stress measurements. Everything a law does not need
// is compiled out: no history array for frictionless laws without OP tracking, no torque for
// frictionless laws, no sample buffer writes unless `Sample`.
//
// Two kinds of evaluation (the template bool Commit):
//  * a time step's (Commit = true): each touching contact's tangential history advances by
//    dt × its contact-point velocity over the step, its age by dt, its stuck flag is set, and the
//    record of a contact that has ended is cleared;
//  * evaluate-only (Commit = false; initialisation and re-sampling): the forces of the current
//    state with the stored history, and no contact record is written — so any number of such
//    evaluations leave the state as it was (LAMMPS' setup evaluation does not advance the
//    history either).
//
// Threads: each thread accumulates over a static block of i, thread 0 into the particle arrays,
// the others into their own force/torque buffers, which are then added in thread order: a run is
// bit-reproducible for a given thread count and differs between thread counts only by the
// round-off of that final sum.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <vector>

#include "rheodem/boundary/plane_wall.hpp"
#include "rheodem/contact/geometry.hpp"
#include "rheodem/contact/lanes.hpp"
#include "rheodem/core/parallel.hpp"
#include "rheodem/core/particles.hpp"
#include "rheodem/neighbor/pair_history.hpp"
#include "rheodem/neighbor/verlet_list.hpp"

// A baseline x86-64 build (no AVX2 at compile time) also carries an AVX2 copy of the batched loop.
#if RHEODEM_HAS_LANES && defined(__x86_64__) && !defined(__AVX2__) && !defined(RHEODEM_NO_DISPATCH)
#define RHEODEM_LANES_DISPATCH 1
#else
#define RHEODEM_LANES_DISPATCH 0
#endif

namespace rheodem::contact {

/// What a sampling step records per listed pair (or per particle–wall pair): the branch vector
/// r_ij at evaluation time and the two force parts on i. Zero for pairs not touching.
struct contact_sample {
  vec3 r;
  vec3 fn;
  vec3 ft;
};

/// The velocities of the step's drift, where they differ from the velocities the force sees
/// (Integrator::separate_step_velocity: leapfrog's half-step velocities, Gear's predictor chord):
/// the contacts' tangential history advances with these. Null: the particles' own velocity and ω.
struct step_motion {
  const vec3* velocity = nullptr;
  const vec3* omega = nullptr;
};

/// Per-thread scratch reused between steps (no allocation per step once sized). Thread 0 adds
/// into the particle arrays directly; threads 1.. each have a buffer, which the thread zeroes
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

namespace loop_detail {
/// Index of an image s ∈ {−2, …, 2}³ into a table of the step's 125 shifts. The neighbour build
/// guarantees |s| ≤ verlet_list::max_image (it rejects unwrapped positions).
inline constexpr int image_range = neighbor::verlet_list::max_image, image_side = 2 * image_range + 1;
inline int image_code(pair_image s) noexcept {
  return (s.sx + image_range) + image_side * ((s.sy + image_range) + image_side * (s.sz + image_range));
}

/// A listed pair as the force loop sees it: the branch vector r_ij = x_i − (x_j + image shift)
/// and the contact distance a_i + a_j. One definition for the scalar body and the batched loop's
/// pass A, so the two cannot drift apart.
struct listed_pair {
  vec3 r;
  double rsum;
  [[gnu::always_inline]] bool touching() const noexcept { return norm2(r) < rsum * rsum; }
};
[[gnu::always_inline]] inline listed_pair branch(const vec3& xi, double ai, const vec3* x, const double* radius,
                                                 const vec3* shift, const pair_image* image, std::uint32_t j,
                                                 std::uint32_t k) noexcept {
  return {xi - (x[j] + shift[image_code(image[k])]), ai + radius[j]};
}

#if RHEODEM_HAS_LANES
/// Whether Law has the lanes form of evaluate (spring_dashpot.hpp); other laws use the scalar loop.
template <class Law>
concept has_lanes = requires(const typename Law::params& prm, const lanes::geometry& g, lanes::vec& ut) {
  { Law::evaluate(prm, g, ut, 0.0) } -> std::same_as<lanes::force_pair>;
};

/// The batched pair loop over particles [i_begin, i_end), in chunks of up to `capacity` touching
/// pairs, three passes per chunk:
///  A (scalar, every listed pair): branch vector, overlap test, branch-free compaction of the
///    touching pairs into the chunk buffer; resets the record of a contact that has just ended;
///  B (lanes): geometry and law for W touching pairs at a time (gathers from the
///    particle arrays and the records; the history, flags and ages written back);
///  C (scalar, touching pairs): Newton's third law into F and T, samples.
/// Forces reach F in the order of the scalar body (F[i] summed over its pairs first, then added),
/// so both paths give the same bits unless a particle's list overflows a chunk, or FMA
/// contraction differs between the two.
/// Always inlined into the copy of the loop that calls it (one per instruction set, below), so
/// its lane code is compiled for that copy's target.
template <int W, bool Sample, bool Commit, bool SeparateStep, class Law, class Boundary, class Record>
RHEODEM_LANES_INLINE double batched_pairs(particles& p, const neighbor::verlet_list& nl, std::vector<Record>& records,
                                          std::vector<contact_sample>& samples, const typename Law::params& prm,
                                          const Boundary& box, double dt, step_motion step, const vec3* shift,
                                          std::size_t i_begin, std::size_t i_end, vec3* F, vec3* T) {
  constexpr bool keep_records = Record::stores;
  constexpr bool write_records = keep_records && Commit;
  constexpr bool tangential = Law::has_tangential;
  const double dt_history = Commit ? dt : 0.0;  // evaluate-only: the stored history as it is
  using real = lanes::basic_real<W>;
  using lvec = lanes::basic_vec<W>;
  // 256 pairs: the chunk (≈ 40 kB with its results) stays in L1; flushed at a particle boundary
  // once fewer than `slack` free slots remain, so only a list longer than slack is ever split.
  constexpr int capacity = 256, slack = 64;
  struct chunk {
    alignas(64) double rx[capacity + W], ry[capacity + W], rz[capacity + W], rsum[capacity + W];
    alignas(64) double fx[capacity + W], fy[capacity + W], fz[capacity + W];      // F_n + F_t on i
    alignas(64) double tix[capacity + W], tiy[capacity + W], tiz[capacity + W];   // torque on i
    alignas(64) double tjx[capacity + W], tjy[capacity + W], tjz[capacity + W];   // torque on j
    alignas(64) double fnx[capacity + W], fny[capacity + W], fnz[capacity + W];   // F_n (samples)
    alignas(64) double ftx[capacity + W], fty[capacity + W], ftz[capacity + W];   // F_t (samples)
    std::uint32_t k[capacity + W], i[capacity + W], j[capacity + W];
  };
  chunk c;
  const vec3* const x = p.position.data();
  const vec3* const v = p.velocity.data();
  const vec3* const w = p.omega.data();
  const double* const radius = p.radius.data();
  const double* const mass = p.mass.data();
  const std::uint32_t* const partner = nl.partner.data();
  const pair_image* const image = nl.image.data();
  [[maybe_unused]] const vec3* const vs = step.velocity;
  [[maybe_unused]] const vec3* const ws = step.omega;
  real ov_max(0.0);
  // The boundary's relative streaming velocity of W separations (its scalar form, lane by lane).
  [[maybe_unused]] auto streaming = [&](const lvec& r) __attribute__((always_inline)) {
    auto at = [&](int l) { return box.relative_streaming_velocity(vec3{r.x[l], r.y[l], r.z[l]}); };
    return lvec{lanes::gather<W>([&](int l) { return at(l).x; }), lanes::gather<W>([&](int l) { return at(l).y; }),
                lanes::gather<W>([&](int l) { return at(l).z; })};
  };

  // Passes B and C over the pos pairs of the chunk. pos is passed by value (and the chunk reset by
  // the caller) so that pass A keeps it in a register: a captured counter would be stored and
  // reloaded for every listed pair.
  auto flush = [&](const int pos) __attribute__((always_inline)) {
    if (pos == 0) return;
    // Pad to a whole number of lanes with copies of the last pair (identical inputs give
    // identical outputs, so the duplicate history write-back is harmless; pass C skips them).
    const int padded = (pos + W - 1) / W * W;
    for (int q = pos; q < padded; ++q) {
      c.rx[q] = c.rx[pos - 1], c.ry[q] = c.ry[pos - 1], c.rz[q] = c.rz[pos - 1];
      c.rsum[q] = c.rsum[pos - 1];
      c.k[q] = c.k[pos - 1], c.i[q] = c.i[pos - 1], c.j[q] = c.j[pos - 1];
    }
    // Pass B.
    for (int b = 0; b < padded; b += W) {
      const std::uint32_t* const ib = c.i + b;
      const std::uint32_t* const jb = c.j + b;
      const lvec r{lanes::load<W>(c.rx + b), lanes::load<W>(c.ry + b), lanes::load<W>(c.rz + b)};
      const real rsum = lanes::load<W>(c.rsum + b);
      const real rl = sqrt(lanes::norm2(r)), inv_r = 1.0 / rl;
      lanes::basic_geometry<W> g;
      g.n = inv_r * r;
      g.delta = rsum - rl;
      g.d = rsum;
      const real mi = lanes::gather<W>([&](int l) { return mass[ib[l]]; });
      const real mj = lanes::gather<W>([&](int l) { return mass[jb[l]]; });
      g.meff = mi * mj / (mi + mj);
      // v_i − v_j + ΔU(r): the boundary's streaming term per lane (zero, and folded away, for a
      // periodic box).
      const lvec vij{
          lanes::gather<W>([&](int l) {
            return v[ib[l]].x - v[jb[l]].x + box.relative_streaming_velocity(vec3{c.rx[b + l], c.ry[b + l], c.rz[b + l]}).x;
          }),
          lanes::gather<W>([&](int l) {
            return v[ib[l]].y - v[jb[l]].y + box.relative_streaming_velocity(vec3{c.rx[b + l], c.ry[b + l], c.rz[b + l]}).y;
          }),
          lanes::gather<W>([&](int l) {
            return v[ib[l]].z - v[jb[l]].z + box.relative_streaming_velocity(vec3{c.rx[b + l], c.ry[b + l], c.rz[b + l]}).z;
          })};
      g.vn = lanes::dot(vij, g.n);
      real ai(0.0), aj(0.0);
      lvec ut{real(0.0), real(0.0), real(0.0)};
      if constexpr (tangential) {
        ai = lanes::gather<W>([&](int l) { return radius[ib[l]]; });
        aj = lanes::gather<W>([&](int l) { return radius[jb[l]]; });
        const lvec wi{lanes::gather<W>([&](int l) { return w[ib[l]].x; }),
                      lanes::gather<W>([&](int l) { return w[ib[l]].y; }),
                      lanes::gather<W>([&](int l) { return w[ib[l]].z; })};
        const lvec wj{lanes::gather<W>([&](int l) { return w[jb[l]].x; }),
                      lanes::gather<W>([&](int l) { return w[jb[l]].y; }),
                      lanes::gather<W>([&](int l) { return w[jb[l]].z; })};
        g.vt = vij - g.vn * g.n - lanes::cross(ai * wi + aj * wj, g.n);
        if constexpr (SeparateStep) {
          // The drift velocities (and, under shear, the streaming of the mid-step separation).
          lvec cs{lanes::gather<W>([&](int l) { return vs[ib[l]].x - vs[jb[l]].x; }),
                  lanes::gather<W>([&](int l) { return vs[ib[l]].y - vs[jb[l]].y; }),
                  lanes::gather<W>([&](int l) { return vs[ib[l]].z - vs[jb[l]].z; })};
          if constexpr (Boundary::sheared) cs = cs + streaming(r - (0.5 * dt) * cs);
          const lvec wsi{lanes::gather<W>([&](int l) { return ws[ib[l]].x; }),
                         lanes::gather<W>([&](int l) { return ws[ib[l]].y; }),
                         lanes::gather<W>([&](int l) { return ws[ib[l]].z; })};
          const lvec wsj{lanes::gather<W>([&](int l) { return ws[jb[l]].x; }),
                         lanes::gather<W>([&](int l) { return ws[jb[l]].y; }),
                         lanes::gather<W>([&](int l) { return ws[jb[l]].z; })};
          g.vt_step = cs - lanes::dot(cs, g.n) * g.n - lanes::cross(ai * wsi + aj * wsj, g.n);
        } else if constexpr (Boundary::sheared) {
          // The drift velocities are the ones above; only the streaming part changes: it is that
          // of the mid-step separation r − dt/2 (c_i − c_j).
          const lvec half_c{lanes::gather<W>([&](int l) { return 0.5 * dt * (v[ib[l]].x - v[jb[l]].x); }),
                            lanes::gather<W>([&](int l) { return 0.5 * dt * (v[ib[l]].y - v[jb[l]].y); }),
                            lanes::gather<W>([&](int l) { return 0.5 * dt * (v[ib[l]].z - v[jb[l]].z); })};
          const lvec dv = streaming(half_c);
          g.vt_step = g.vt - (dv - lanes::dot(dv, g.n) * g.n);
        } else {
          g.vt_step = g.vt;
        }
        if constexpr (keep_records) {
          const std::uint32_t* const kb = c.k + b;
          ut = {lanes::gather<W>([&](int l) { return records[kb[l]].history().ut.x; }),
                lanes::gather<W>([&](int l) { return records[kb[l]].history().ut.y; }),
                lanes::gather<W>([&](int l) { return records[kb[l]].history().ut.z; })};
        }
      }
      const lanes::basic_force_pair<W> fp = Law::evaluate(prm, g, ut, dt_history);
      const lvec f = fp.fn + fp.ft;
      lanes::store(f.x, c.fx + b), lanes::store(f.y, c.fy + b), lanes::store(f.z, c.fz + b);
      if constexpr (Sample) {
        lanes::store(fp.fn.x, c.fnx + b), lanes::store(fp.fn.y, c.fny + b), lanes::store(fp.fn.z, c.fnz + b);
        lanes::store(fp.ft.x, c.ftx + b), lanes::store(fp.ft.y, c.fty + b), lanes::store(fp.ft.z, c.ftz + b);
      }
      if constexpr (tangential) {
        const lvec nxft = lanes::cross(g.n, fp.ft);  // (A.8): τ_i = −ℓ_i n × F_t, τ_j = −ℓ_j n × F_t
        const real li = -Law::lever::arm(ai, g.delta), lj = -Law::lever::arm(aj, g.delta);
        lanes::store(li * nxft.x, c.tix + b), lanes::store(li * nxft.y, c.tiy + b), lanes::store(li * nxft.z, c.tiz + b);
        lanes::store(lj * nxft.x, c.tjx + b), lanes::store(lj * nxft.y, c.tjy + b), lanes::store(lj * nxft.z, c.tjz + b);
      }
      // The records of the live lanes, here rather than in pass C: their cache lines were just
      // read for the history.
      if constexpr (write_records) {
        const int live = std::min(W, pos - b);
        for (int l = 0; l < live; ++l) {
          auto& rec = records[c.k[b + l]];
          if constexpr (tangential) rec.history().ut = {ut.x[l], ut.y[l], ut.z[l]};
          rec.touching = true;
          if constexpr (Record::tracked) {
            rec.age += dt;
            rec.stuck = fp.stuck[l];
          }
        }
      }
      ov_max = max(ov_max, g.delta / rsum);
    }
    // Pass C, in the scalar body's order: F[i] takes the sum over its pairs, F[j] each pair.
    std::uint32_t cur = c.i[0];
    vec3 fi{}, ti{};
    for (int q = 0; q < pos; ++q) {
      const std::uint32_t i = c.i[q], j = c.j[q];
      if (i != cur) {
        F[cur] += fi;
        if constexpr (tangential) T[cur] += ti;
        fi = {}, ti = {}, cur = i;
      }
      const vec3 f{c.fx[q], c.fy[q], c.fz[q]};
      fi += f;
      F[j] -= f;
      if constexpr (tangential) {
        ti += vec3{c.tix[q], c.tiy[q], c.tiz[q]};
        T[j] += vec3{c.tjx[q], c.tjy[q], c.tjz[q]};
      }
      if constexpr (Sample) {
        samples[c.k[q]] = {vec3{c.rx[q], c.ry[q], c.rz[q]}, vec3{c.fnx[q], c.fny[q], c.fnz[q]},
                           vec3{c.ftx[q], c.fty[q], c.ftz[q]}};
      }
    }
    F[cur] += fi;
    if constexpr (tangential) T[cur] += ti;
  };

  // Pass A. The inner loop makes no call (a call would force its many live values out of
  // registers): it runs over at most as many listed pairs as the chunk has free slots. A chunk
  // takes whole lists while more than `slack` slots are free, or the part of a long list that
  // fits (rare; see above); flush has this one call site, so inlining it costs one copy.
  std::size_t i = i_begin;
  // Bounds in locals: the chunk's uint32 stores could alias nl.offsets for the compiler.
  std::uint32_t k = i_begin < i_end ? nl.offsets[i_begin] : 0;
  while (i < i_end) {
    int pos = 0;
    do {
      const vec3 xi = x[i];
      const double ai = radius[i];
      const std::uint32_t k_end = nl.offsets[i + 1];
      const std::uint32_t k_stop = std::min<std::uint32_t>(k_end, k + static_cast<std::uint32_t>(capacity - pos));
      for (; k < k_stop; ++k) {
        const std::uint32_t j = partner[k];
        const listed_pair pair = branch(xi, ai, x, radius, shift, image, j, k);
        const int touching = pair.touching();
        // A record not touching is the default record: only a contact that has just ended needs
        // clearing. Written as one comparison of two flags, so the compiler emits one rarely
        // taken branch instead of a mispredicted one on the overlap test.
        if constexpr (write_records)
          if (static_cast<int>(records[k].touching) > touching) records[k] = Record{};
        if constexpr (Sample) samples[k] = {};
        c.rx[pos] = pair.r.x, c.ry[pos] = pair.r.y, c.rz[pos] = pair.r.z, c.rsum[pos] = pair.rsum;
        c.k[pos] = k, c.i[pos] = static_cast<std::uint32_t>(i), c.j[pos] = j;
        pos += touching;
      }
      if (k != k_end) break;  // the chunk is full inside i's list: flush, then go on with it
      ++i;
    } while (i < i_end && pos <= capacity - slack);
    flush(pos);
  }
  double mo = 0;
  for (int l = 0; l < W; ++l) mo = std::max(mo, static_cast<double>(ov_max[l]));
  return mo;
}

/// The batched loop at the native lane width of the translation unit.
template <bool Sample, bool Commit, bool SeparateStep, class Law, class Boundary, class Record>
double batched_pairs_native(particles& p, const neighbor::verlet_list& nl, std::vector<Record>& records,
                            std::vector<contact_sample>& samples, const typename Law::params& prm,
                            const Boundary& box, double dt, step_motion step, const vec3* shift,
                            std::size_t i_begin, std::size_t i_end, vec3* F, vec3* T) {
  return batched_pairs<lanes::width, Sample, Commit, SeparateStep, Law>(p, nl, records, samples, prm, box, dt, step,
                                                                        shift, i_begin, i_end, F, T);
}

#if RHEODEM_LANES_DISPATCH
/// The same loop compiled for AVX2, 4 lanes, in a translation unit built for the x86-64
/// baseline: run where the CPU has AVX2 (lanes_kernel below). target("avx2") does not enable
/// FMA, so this copy computes the same bits as the native one and the scalar loop.
template <bool Sample, bool Commit, bool SeparateStep, class Law, class Boundary, class Record>
[[gnu::target("avx2")]] double batched_pairs_avx2(particles& p, const neighbor::verlet_list& nl,
                                                  std::vector<Record>& records, std::vector<contact_sample>& samples,
                                                  const typename Law::params& prm, const Boundary& box, double dt,
                                                  step_motion step, const vec3* shift, std::size_t i_begin,
                                                  std::size_t i_end, vec3* F, vec3* T) {
  return batched_pairs<4, Sample, Commit, SeparateStep, Law>(p, nl, records, samples, prm, box, dt, step, shift,
                                                             i_begin, i_end, F, T);
}
#endif
#endif
}  // namespace loop_detail

/// Which copy of the batched force loop runs: `native` (the lane width the code is compiled for:
/// 2 in a baseline x86-64 build) or `avx2` (4 lanes; only in a baseline x86-64 build, chosen at
/// start-up where the CPU has AVX2). Both give the same bits; tests and benchmarks may force one
/// (forcing avx2 on a CPU without AVX2 would stop at an illegal instruction).
enum class lanes_kernel { native, avx2 };
inline lanes_kernel& batched_kernel() noexcept {
  static lanes_kernel k = [] {
#if RHEODEM_LANES_DISPATCH
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2")) return lanes_kernel::avx2;
#endif
    return lanes_kernel::native;
  }();
  return k;
}
/// Whether this build has the AVX2 copy (a baseline x86-64 build with GCC or Clang).
inline constexpr bool has_avx2_kernel = RHEODEM_LANES_DISPATCH;
/// The lanes of the batched loop as it runs now, e.g. "avx2, 4 lanes" (benchmark reports).
inline const char* batched_kernel_name() noexcept {
#if RHEODEM_HAS_LANES
  if (batched_kernel() == lanes_kernel::avx2) return "avx2, 4 lanes";
  return lanes::width == 8 ? "native, 8 lanes" : lanes::width == 4 ? "native, 4 lanes" : "native, 2 lanes";
#else
  return "scalar";
#endif
}

/// The same law with its lanes form hidden (the derived evaluate hides the base's overloads): the
/// force loop then takes its scalar path. The reference the batched path is tested and
/// benchmarked against.
template <class Law>
struct scalar_path : Law {
  static force_pair evaluate(const typename Law::params& p, const geometry& g, typename Law::history& h,
                             double dt) noexcept {
    return Law::evaluate(p, g, h, dt);
  }
};

/// Particle–particle forces, added to force_out / torque_out (arrays of p.size()). Commit: a time
/// step's evaluation, or evaluate-only (see the header comment). SeparateStep: the history
/// advances with step.velocity/omega (the drift velocities) rather than p.velocity/omega.
/// Returns the largest δ/d seen.
template <bool Sample, bool Commit, bool SeparateStep, class Law, class Boundary, class Record>
double pair_forces(particles& p, const neighbor::verlet_list& nl, std::vector<Record>& records,
                   std::vector<contact_sample>& samples, const typename Law::params& prm,
                   const Boundary& box, double dt, step_motion step, vec3* force_out, vec3* torque_out,
                   force_scratch& scratch) {
  using loop_detail::branch;
  using loop_detail::listed_pair;
  constexpr bool keep_records = Record::stores;
  constexpr bool write_records = keep_records && Commit;
  const double dt_history = Commit ? dt : 0.0;  // evaluate-only: the stored history as it is
  [[maybe_unused]] const vec3* const vs = step.velocity;
  [[maybe_unused]] const vec3* const ws = step.omega;
  const std::size_t n = p.size();
  const int nt = std::min<int>(parallel::max_threads(), static_cast<int>(std::max<std::size_t>(n / 256, 1)));
  if (nt > 1) scratch.size_for(nt, n);
  double max_ov = 0;

  // The image shifts of this step, looked up by image code (no int→double conversions per pair).
  constexpr int side = loop_detail::image_side, range = loop_detail::image_range;
  std::array<vec3, side * side * side> shift;
  for (int c = 0; c < side * side * side; ++c)
    shift[c] = box.image_shift(pair_image{static_cast<std::int8_t>(c % side - range),
                                          static_cast<std::int8_t>(c / side % side - range),
                                          static_cast<std::int8_t>(c / (side * side) - range)});
  const vec3* const x = p.position.data();
  const vec3* const v = p.velocity.data();
  [[maybe_unused]] const vec3* const w = p.omega.data();
  const double* const radius = p.radius.data();
  const double* const mass = p.mass.data();
  const std::uint32_t* const partner = nl.partner.data();
  const pair_image* const image = nl.image.data();

  auto body = [&](std::size_t i_begin, std::size_t i_end, vec3* F, vec3* T) {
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
        const double r2 = norm2(r);
        if (!pair.touching()) {
          // A record not touching is the default record (scatter and this reset keep it so):
          // only a contact that has just ended needs clearing.
          if constexpr (write_records)
            if (records[k].touching) records[k] = Record{};
          if constexpr (Sample) samples[k] = {};
          continue;
        }
        const double rl = std::sqrt(r2), inv_r = 1.0 / rl;
        geometry g;
        g.n = inv_r * r;
        g.delta = rsum - rl;
        g.d = rsum;
        const double mj = mass[j];
        g.meff = mi * mj / (mi + mj);
        const vec3 vij = vi - v[j] + box.relative_streaming_velocity(r);
        g.vn = dot(vij, g.n);
        if constexpr (Law::has_tangential) {
          g.vt = vij - g.vn * g.n - cross(ai * wi + radius[j] * w[j], g.n);
          if constexpr (SeparateStep) {
            vec3 cs = vs[i] - vs[j];
            if constexpr (Boundary::sheared) cs += box.relative_streaming_velocity(r - (0.5 * dt) * cs);
            g.vt_step = cs - dot(cs, g.n) * g.n - cross(ai * ws[i] + radius[j] * ws[j], g.n);
          } else if constexpr (Boundary::sheared) {
            const vec3 dv = box.relative_streaming_velocity((0.5 * dt) * (vi - v[j]));
            g.vt_step = g.vt - (dv - dot(dv, g.n) * g.n);
          } else {
            g.vt_step = g.vt;
          }
        }
        typename Law::history scratch_history{};
        auto& h = [&]() -> typename Law::history& {
          if constexpr (write_records) return records[k].history();
          else if constexpr (keep_records) return scratch_history = records[k].history();
          else return scratch_history;
        }();
        const force_pair fp = Law::evaluate(prm, g, h, dt_history);
        if constexpr (write_records) {
          records[k].touching = true;
          if constexpr (Record::tracked) {
            records[k].age += dt;
            records[k].stuck = fp.stuck;
          }
        }
        const vec3 f = fp.fn + fp.ft;
        fi += f;
        F[j] -= f;
        if constexpr (Law::has_tangential) {
          const vec3 nxft = cross(g.n, fp.ft);  // (A.8): τ_i = −ℓ_i n × F_t, τ_j = −ℓ_j n × F_t
          ti -= Law::lever::arm(ai, g.delta) * nxft;
          T[j] -= Law::lever::arm(radius[j], g.delta) * nxft;
        }
        if constexpr (Sample) samples[k] = {r, fp.fn, fp.ft};
        mo = std::max(mo, g.delta / rsum);
      }
      F[i] += fi;
      if constexpr (Law::has_tangential) T[i] += ti;
    }
    return mo;
  };

  // The batched path (lanes.hpp) where the law has a lanes form; else the scalar body.
  [[maybe_unused]] const lanes_kernel kernel = batched_kernel();
  auto run = [&](std::size_t b, std::size_t e, vec3* F, vec3* T) {
#if RHEODEM_HAS_LANES
    if constexpr (loop_detail::has_lanes<Law>) {
#if RHEODEM_LANES_DISPATCH
      if (kernel == lanes_kernel::avx2)
        return loop_detail::batched_pairs_avx2<Sample, Commit, SeparateStep, Law>(p, nl, records, samples, prm, box, dt,
                                                                                 step, shift.data(), b, e, F, T);
#endif
      return loop_detail::batched_pairs_native<Sample, Commit, SeparateStep, Law>(p, nl, records, samples, prm, box, dt,
                                                                                 step, shift.data(), b, e, F, T);
    } else
#endif
      return body(b, e, F, T);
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

/// Particle–wall forces for NW walls, added to force_out / torque_out; the force the particles
/// exert on each wall is returned in wall_force. Commit and SeparateStep as for pair_forces.
/// Returns the largest δ/(2a) seen.
template <bool Sample, bool Commit, bool SeparateStep, class Law, class Boundary, class Record, std::size_t NW>
double wall_forces(particles& p, const std::array<boundary::plane_wall, NW>& walls,
                   std::vector<std::array<Record, NW>>& records,
                   std::vector<std::array<contact_sample, NW>>& samples, const Boundary& box,
                   std::array<vec3, NW>& wall_force, double dt, step_motion step, vec3* force_out,
                   vec3* torque_out) {
  constexpr bool keep_records = Record::stores;
  constexpr bool write_records = keep_records && Commit;
  const double dt_history = Commit ? dt : 0.0;
  const std::size_t n = p.size();
  const int nt = std::min<int>(parallel::max_threads(), static_cast<int>(std::max<std::size_t>(n / 256, 1)));
  // Per-thread partial wall forces over static blocks, summed in thread order (reproducible).
  std::array<std::array<vec3, NW>, 64> partial{};
  std::array<double, 64> partial_ov{};
  const int nthreads = std::min(nt, 64);
#pragma omp parallel num_threads(nthreads)
  {
    const int t = parallel::thread_id();
    const int T = parallel::num_threads();
    const std::size_t i_begin = n * t / T, i_end = n * (t + 1) / T;
    double mo = 0;
    for (std::size_t i = i_begin; i < i_end; ++i) {
      const double ai = p.radius[i];
      for (std::size_t w = 0; w < NW; ++w) {
        const auto& wall = walls[w];
        const double delta = ai - wall.gap(p.position[i]);
        if (delta <= 0) {
          if constexpr (write_records) records[i][w] = Record{};
          if constexpr (Sample) samples[i][w] = {};
          continue;
        }
        geometry g;
        g.n = wall.normal();
        g.delta = delta;
        g.d = 2 * ai;
        g.meff = p.mass[i];
        vec3 vi = p.velocity[i];  // lab velocity of the particle minus the wall's
        if constexpr (Boundary::sheared) vi += box.streaming_velocity(p.position[i].y);
        const vec3 vij = vi - wall.velocity;
        g.vn = dot(vij, g.n);
        if constexpr (Law::has_tangential) {
          g.vt = vij - g.vn * g.n - cross(ai * p.omega[i], g.n);
          if constexpr (SeparateStep) {
            // the drift velocity; under shear the streaming velocity at the mid-step height
            vec3 cs = step.velocity[i];
            if constexpr (Boundary::sheared) cs += box.streaming_velocity(p.position[i].y - 0.5 * dt * cs.y);
            cs -= wall.velocity;
            g.vt_step = cs - dot(cs, g.n) * g.n - cross(ai * step.omega[i], g.n);
          } else if constexpr (Boundary::sheared) {
            const vec3 dv = box.relative_streaming_velocity((0.5 * dt) * p.velocity[i]);
            g.vt_step = g.vt - (dv - dot(dv, g.n) * g.n);
          } else {
            g.vt_step = g.vt;
          }
        }
        typename Law::history scratch_history{};
        auto& h = [&]() -> typename Law::history& {
          if constexpr (write_records) return records[i][w].history();
          else if constexpr (keep_records) return scratch_history = records[i][w].history();
          else return scratch_history;
        }();
        const force_pair fp = Law::evaluate(wall.params, g, h, dt_history);
        if constexpr (write_records) {
          records[i][w].touching = true;
          if constexpr (Record::tracked) {
            records[i][w].age += dt;
            records[i][w].stuck = fp.stuck;
          }
        }
        const vec3 f = fp.fn + fp.ft;
        force_out[i] += f;
        if constexpr (Law::has_tangential) torque_out[i] -= Law::lever::arm(ai, 2 * delta) * cross(g.n, fp.ft);
        partial[t][w] -= f;
        // lever arm from the particle centre to the contact point, (a − δ) along −n
        if constexpr (Sample) samples[i][w] = {(ai - delta) * g.n, fp.fn, fp.ft};
        mo = std::max(mo, delta / (2 * ai));
      }
    }
    partial_ov[t] = mo;
  }
  double max_ov = 0;
  for (std::size_t w = 0; w < NW; ++w) {
    wall_force[w] = {};
    for (int t = 0; t < nthreads; ++t) wall_force[w] += partial[t][w];
  }
  for (int t = 0; t < nthreads; ++t) max_ov = std::max(max_ov, partial_ov[t]);
  return max_ov;
}

}  // namespace rheodem::contact
