// rheodem/contact/detail/batched_pairs.hpp — the batched pair loop: W contacts at a time in SIMD
// lanes (contact/lanes.hpp), for laws that are `vectorizable`; the law's one evaluate template is
// instantiated for lanes::basic_real<W>. One entry point per instruction set (the native width
// of the translation unit and, in a baseline x86-64 build, an AVX2 copy); detail/isa.hpp chooses
// between them at run time. Called by contact/force_loop.hpp, which owns the threads.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "rheodem/contact/contact_sample.hpp"
#include "rheodem/contact/detail/isa.hpp"
#include "rheodem/contact/detail/pair_kinematics.hpp"
#include "rheodem/contact/detail/reaction_sink.hpp"
#include "rheodem/contact/lanes.hpp"
#include "rheodem/contact/law.hpp"
#include "rheodem/core/particles.hpp"
#include "rheodem/neighbor/verlet_list.hpp"

namespace rheodem::contact::loop_detail {

#if RHEODEM_HAS_LANES
/// A law's lanes history from W records (lane l from record k[l]), field by field: each field's
/// offset inside the scalar history is taken from a prototype, so any law's history works.
template <int W, class Law, class Record>
RHEODEM_LANES_INLINE void gather_history(typename Law::template history<lanes::basic_real<W>>& hl, const Record* rec,
                                         const std::uint32_t* k) noexcept {
  using HL = typename Law::template history<lanes::basic_real<W>>;
  const auto& proto = rec[k[0]].history();
  HL::zip(
      [&](auto& lane_field, const auto& proto_field) __attribute__((always_inline)) {
        using F = std::remove_cvref_t<decltype(proto_field)>;
        const std::ptrdiff_t off = reinterpret_cast<const char*>(&proto_field) - reinterpret_cast<const char*>(&proto);
        lanes::load_lanes<W>(lane_field, [&](int l) -> const F& {
          return *reinterpret_cast<const F*>(reinterpret_cast<const char*>(&rec[k[l]].history()) + off);
        });
      },
      hl, proto);
}
/// Lane l of a lanes history back into a scalar history.
template <int W, class Law, class History>
RHEODEM_LANES_INLINE void scatter_history(const typename Law::template history<lanes::basic_real<W>>& hl, int l,
                                          History& out) noexcept {
  using HL = typename Law::template history<lanes::basic_real<W>>;
  HL::zip([&](const auto& lane_field, auto& field) __attribute__((always_inline)) { field = lanes::lane<W>(lane_field, l); },
          hl, out);
}

/// The batched pair loop over particles [i_begin, i_end), in chunks of up to `capacity` touching
/// pairs, three passes per chunk:
///  A (scalar, every listed pair): branch vector, overlap test, branch-free compaction of the
///    touching pairs into the chunk buffer; resets the record of a contact that has just ended;
///  B (lanes): geometry and law for W touching pairs at a time (gathers from the particle arrays
///    and the records; the history, flags and ages written back);
///  C (scalar, touching pairs): Newton's third law into the thread's sink (F and T, or deferred), samples.
/// Forces reach F in the order of the scalar body (F[i] summed over its pairs first, then added),
/// so both paths give the same bits unless a particle's list overflows a chunk, or FMA
/// contraction differs between the two.
/// Always inlined into the copy of the loop that calls it (one per instruction set,
/// detail/isa.hpp), so its lane code is compiled for that copy's target.
/// Sampling is a run-time switch here (one well-predicted branch per batch and per touching pair):
/// a compile-time one would double the copies of this loop that every user TU compiles
/// (docs/performance.md, compile time) for a step taken once in every sample interval.
template <int W, bool Commit, bool SeparateStep, class Law, class Boundary, class Record>
RHEODEM_LANES_INLINE double batched_pairs(particles& p, const neighbor::verlet_list& nl, std::vector<Record>& records,
                                          std::vector<contact_sample>* samples, const typename Law::params& prm,
                                          const Boundary& box, double dt, step_motion step, const vec3* shift,
                                          std::size_t i_begin, std::size_t i_end, reaction_sink& out) {
  constexpr bool keep_records = Record::stores;
  constexpr bool write_records = keep_records && Commit;
  constexpr bool tangential = Law::has_tangential;
  constexpr bool spin = law_detail::uses_spin<Law>();
  [[maybe_unused]] constexpr bool extra = law_detail::extra_torques<Law>();
  static_assert(!law_detail::reaches_beyond_contact<Law>(),
                "a law that reaches beyond contact runs in the scalar loop (vectorizable = false)");
  using real = lanes::basic_real<W>;
  using lvec = lanes::basic_vec<W>;
  using lane_history = typename Law::template history<real>;
  // a law whose history holds anything: gathered into lanes and written back field by field
  constexpr bool has_state = keep_records && !std::is_empty_v<typename Law::template history<double>>;
  const double dt_history = Commit ? dt : 0.0;  // evaluate-only: the stored history as it is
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
  const bool sample = samples != nullptr;
  contact_sample* const smp_out = sample ? samples->data() : nullptr;
  // Every listed pair's sample starts empty (a pair not touching keeps it so).
  if (sample && i_begin < i_end)
    std::fill(smp_out + nl.offsets[i_begin], smp_out + nl.offsets[i_end], contact_sample{});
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
  using Flow = typename Boundary::streaming_type;
  const Flow flow = box.streaming();
  // The streaming field's relative velocity of W separations (its scalar form, lane by lane).
  [[maybe_unused]] auto streaming = [&](const lvec& r) __attribute__((always_inline)) {
    auto at = [&](int l) { return flow.relative_velocity(vec3{r.x[l], r.y[l], r.z[l]}); };
    return lvec{lanes::gather<W>([&](int l) { return at(l).x; }), lanes::gather<W>([&](int l) { return at(l).y; }),
                lanes::gather<W>([&](int l) { return at(l).z; })};
  };
  // W particle vectors a[index[l]] as lanes.
  [[maybe_unused]] auto gather_vec = [](const vec3* a, const std::uint32_t* index) __attribute__((always_inline)) {
    lvec out;
    lanes::load_lanes<W>(out, [&](int l) -> const vec3& { return a[index[l]]; });
    return out;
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
      pair_geometry<real> g;
      g.n = inv_r * r;
      g.delta = rsum - rl;
      g.d = rsum;
      const real mi = lanes::gather<W>([&](int l) { return mass[ib[l]]; });
      const real mj = lanes::gather<W>([&](int l) { return mass[jb[l]]; });
      g.meff = mi * mj / (mi + mj);
      // v_i − v_j + ΔU(r): the streaming field's term per lane (zero without a field).
      const lvec vij{
          lanes::gather<W>([&](int l) {
            return v[ib[l]].x - v[jb[l]].x + flow.relative_velocity(vec3{c.rx[b + l], c.ry[b + l], c.rz[b + l]}).x;
          }),
          lanes::gather<W>([&](int l) {
            return v[ib[l]].y - v[jb[l]].y + flow.relative_velocity(vec3{c.rx[b + l], c.ry[b + l], c.rz[b + l]}).y;
          }),
          lanes::gather<W>([&](int l) {
            return v[ib[l]].z - v[jb[l]].z + flow.relative_velocity(vec3{c.rx[b + l], c.ry[b + l], c.rz[b + l]}).z;
          })};
      g.vn = lanes::dot(vij, g.n);
      lane_history h{};
      if constexpr (tangential || spin) {  // (a law without either does not read the radii)
        g.ai = lanes::gather<W>([&](int l) { return radius[ib[l]]; });
        g.aj = lanes::gather<W>([&](int l) { return radius[jb[l]]; });
      }
      if constexpr (tangential) {
        const lvec wi = gather_vec(w, ib), wj = gather_vec(w, jb);
        g.vt = vij - g.vn * g.n - lanes::cross(g.ai * wi + g.aj * wj, g.n);
        if constexpr (SeparateStep) {
          // The drift velocities (and, under shear, the streaming of the mid-step separation).
          lvec cs{lanes::gather<W>([&](int l) { return vs[ib[l]].x - vs[jb[l]].x; }),
                  lanes::gather<W>([&](int l) { return vs[ib[l]].y - vs[jb[l]].y; }),
                  lanes::gather<W>([&](int l) { return vs[ib[l]].z - vs[jb[l]].z; })};
          if constexpr (Flow::active) cs = cs + streaming(r - (0.5 * dt) * cs);
          const lvec wsi = gather_vec(ws, ib), wsj = gather_vec(ws, jb);
          g.vt_step = cs - lanes::dot(cs, g.n) * g.n - lanes::cross(g.ai * wsi + g.aj * wsj, g.n);
        } else if constexpr (Flow::active) {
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
        if constexpr (spin) {
          g.wrel = wi - wj;
          if constexpr (SeparateStep) g.wrel_step = gather_vec(ws, ib) - gather_vec(ws, jb);
          else g.wrel_step = g.wrel;
        }
      }
      if constexpr (has_state) gather_history<W, Law>(h, records.data(), c.k + b);
      const pair_result<real> fp = Law::evaluate(prm, g, h, dt_history);
      const lvec f = fp.fn + fp.ft;
      lanes::store(f.x, c.fx + b), lanes::store(f.y, c.fy + b), lanes::store(f.z, c.fz + b);
      if (sample) {
        lanes::store(fp.fn.x, c.fnx + b), lanes::store(fp.fn.y, c.fny + b), lanes::store(fp.fn.z, c.fnz + b);
        lanes::store(fp.ft.x, c.ftx + b), lanes::store(fp.ft.y, c.fty + b), lanes::store(fp.ft.z, c.ftz + b);
      }
      if constexpr (tangential) {
        const lvec ti = fp.total_torque_i(g.n, extra), tj = fp.total_torque_j(g.n, extra);
        lanes::store(ti.x, c.tix + b), lanes::store(ti.y, c.tiy + b), lanes::store(ti.z, c.tiz + b);
        lanes::store(tj.x, c.tjx + b), lanes::store(tj.y, c.tjy + b), lanes::store(tj.z, c.tjz + b);
      }
      // The records of the live lanes, here rather than in pass C: their cache lines were just
      // read for the history.
      if constexpr (write_records) {
        const int live = std::min(W, pos - b);
        for (int l = 0; l < live; ++l) {
          auto& rec = records[c.k[b + l]];
          if constexpr (has_state) scatter_history<W, Law>(h, l, rec.history());
          rec.touching = true;
          if constexpr (Record::tracked) {
            rec.age += dt;
            rec.stuck = fp.stuck[l];
          }
        }
      }
      ov_max = max(ov_max, g.delta / rsum);
    }
    // Pass C, in the scalar body's order: F[i] takes the sum over its pairs, F[j] each pair (in
    // place, or deferred where j is another thread's: detail/reaction_sink.hpp).
    vec3* const F = out.F;
    vec3* const T = out.T;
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
      if constexpr (tangential) ti += vec3{c.tix[q], c.tiy[q], c.tiz[q]};
      out.react<tangential>(j, f, tangential ? vec3{c.tjx[q], c.tjy[q], c.tjz[q]} : vec3{});
      if (sample) {
        auto& smp = smp_out[c.k[q]];
        smp.r = {c.rx[q], c.ry[q], c.rz[q]};
        smp.fn = {c.fnx[q], c.fny[q], c.fnz[q]};
        smp.ft = {c.ftx[q], c.fty[q], c.ftz[q]};
        if constexpr (tangential) {
          smp.ti = {c.tix[q], c.tiy[q], c.tiz[q]};
          smp.tj = {c.tjx[q], c.tjy[q], c.tjz[q]};
        }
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

/// The batched loop at the native lane width of the translation unit, or (a baseline x86-64
/// build) its copy compiled for AVX2 with 4 lanes: the entry points of detail/isa.hpp's choice.
/// Separate functions with the loop's own parameters, so that inside each the loop's state lives
/// in registers (through a closure of references it was measured 3–5 % slower).
template <bool Commit, bool SeparateStep, class Law, class Boundary, class Record>
double batched_pairs_native(particles& p, const neighbor::verlet_list& nl, std::vector<Record>& records,
                            std::vector<contact_sample>* samples, const typename Law::params& prm,
                            const Boundary& box, double dt, step_motion step, const vec3* shift,
                            std::size_t i_begin, std::size_t i_end, reaction_sink& out) {
  return batched_pairs<lanes::width, Commit, SeparateStep, Law>(p, nl, records, samples, prm, box, dt, step,
                                                                        shift, i_begin, i_end, out);
}
#if RHEODEM_LANES_DISPATCH
template <bool Commit, bool SeparateStep, class Law, class Boundary, class Record>
[[gnu::target("avx2")]] double batched_pairs_avx2(particles& p, const neighbor::verlet_list& nl,
                                                  std::vector<Record>& records, std::vector<contact_sample>* samples,
                                                  const typename Law::params& prm, const Boundary& box, double dt,
                                                  step_motion step, const vec3* shift, std::size_t i_begin,
                                                  std::size_t i_end, reaction_sink& out) {
  return batched_pairs<4, Commit, SeparateStep, Law>(p, nl, records, samples, prm, box, dt, step, shift,
                                                             i_begin, i_end, out);
}
#endif
#endif

}  // namespace rheodem::contact::loop_detail
