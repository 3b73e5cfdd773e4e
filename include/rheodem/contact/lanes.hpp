// rheodem/contact/lanes.hpp — several contacts at once: the SIMD types of the batched force loop.
//
// Why: the scalar per-pair chain (sqrt, division, Coulomb test, on sliding a second sqrt and
// division, two data-dependent branches) is latency-bound; LAMMPS' pair gran/hooke/history runs
// the same chain. Evaluating `width` touching contacts side by side in SIMD lanes turns the
// branches into blends and overlaps the latencies.
//
// The lane types are GCC/Clang vector extensions, templates on the width W. The native width is
// one register of what the translation unit is compiled for (2 with the x86-64 baseline SSE2, 4
// with AVX, 8 with AVX-512). A baseline x86-64 build also compiles a copy of the batched loop
// for AVX2 with W = 4 and selects it at run time (force_loop.hpp), so a portable binary gets
// the wide lanes on a machine that has them. (W = 4 in SSE2 code, two registers per value, was
// measured 1.37× slower than W = 2: GCC's lowering of the wide type spills.) Lane arithmetic
// performs the same IEEE operations in the same order as the scalar law (no FMA unless the whole
// translation unit is compiled with it), so the scalar loop, the baseline lanes and the AVX2
// lanes give bit-identical results.
//
// RHEODEM_HAS_LANES is 0 (the force loop keeps its scalar path) without vector extensions or
// with RHEODEM_NO_LANES defined.
#pragma once

#if !defined(RHEODEM_NO_LANES) && (defined(__GNUC__) || defined(__clang__))
#define RHEODEM_HAS_LANES 1
#else
#define RHEODEM_HAS_LANES 0
#endif

#if RHEODEM_HAS_LANES
#include <cmath>
#include <cstdint>
#include <utility>

#include "rheodem/core/vec3.hpp"
// Only an AVX-512 build needs the intrinsics header (for _mm512_sqrt_pd); the SSE2 and AVX roots
// are the compilers' own builtins, the ones the intrinsics wrap: <immintrin.h> alone would add
// 0.7 s to every user TU (docs/performance.md, compile time).
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

// Lane values are whole SIMD registers: a call that is not inlined passes them through memory
// and costs more than the arithmetic (and could not cross into the AVX2 copy of the loop), so
// every lane helper is forced inline.
#define RHEODEM_LANES_INLINE [[gnu::always_inline]] inline

// A 32-byte vector in a function of a baseline translation unit makes GCC note that its calling
// convention would differ with AVX (-Wpsabi); these helpers are always inlined, so no call ever
// passes one. The note is reported at the instantiation, which can lie anywhere after this
// header in the user's TU, so the note is switched off for the rest of the TU (it concerns only
// passing such vectors between TUs compiled differently, which the library never does).
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wpsabi"
#elif defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
// GCC 12: a false -W(maybe-)uninitialized inside _mm512_sqrt_pd (its undefined pass-through
// operand under an all-true mask).
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace rheodem::contact::lanes {

/// The native width: one register of the instruction set the translation unit is compiled for.
#if defined(__AVX512F__)
inline constexpr int width = 8;
#elif defined(__AVX__)
inline constexpr int width = 4;
#else
inline constexpr int width = 2;
#endif

// The vector types per width (an alias template would drop the dependent vector_size attribute).
template <int W>
struct raw_types;
#define RHEODEM_LANES_RAW(W)                                             \
  template <>                                                            \
  struct raw_types<W> {                                                  \
    typedef double real __attribute__((vector_size(8 * W)));             \
    typedef std::int64_t bits __attribute__((vector_size(8 * W)));       \
  };
RHEODEM_LANES_RAW(2)
RHEODEM_LANES_RAW(4)
RHEODEM_LANES_RAW(8)
#undef RHEODEM_LANES_RAW
template <int W>
using raw_real = typename raw_types<W>::real;
template <int W>
using raw_bits = typename raw_types<W>::bits;

namespace detail {
template <class V, class F, std::size_t... L>
RHEODEM_LANES_INLINE V make(F&& f, std::index_sequence<L...>) noexcept {
  return V{f(static_cast<int>(L))...};
}
template <class V, int W, class F>
RHEODEM_LANES_INLINE V make(F&& f) noexcept {
  return make<V>(static_cast<F&&>(f), std::make_index_sequence<W>{});
}
}  // namespace detail

/// W booleans (all bits set = true).
template <int W>
struct basic_mask {
  raw_bits<W> bits;
  basic_mask() = default;
  RHEODEM_LANES_INLINE explicit basic_mask(const raw_bits<W>& b) noexcept : bits(b) {}
  RHEODEM_LANES_INLINE explicit basic_mask(bool b) noexcept
      : bits(detail::make<raw_bits<W>, W>([b](int) { return b ? std::int64_t(-1) : std::int64_t(0); })) {}
  RHEODEM_LANES_INLINE bool operator[](int l) const noexcept { return bits[l] != 0; }
};
template <int W>
RHEODEM_LANES_INLINE basic_mask<W> operator!(const basic_mask<W>& m) noexcept { return basic_mask<W>(~m.bits); }

/// W doubles. Mixed scalar–lane expressions broadcast the scalar, so the lanes law reads like the
/// scalar one.
template <int W>
struct basic_real {
  raw_real<W> v;
  basic_real() = default;
  RHEODEM_LANES_INLINE explicit basic_real(const raw_real<W>& r) noexcept : v(r) {}
  RHEODEM_LANES_INLINE basic_real(double s) noexcept : v(detail::make<raw_real<W>, W>([s](int) { return s; })) {}
  RHEODEM_LANES_INLINE double operator[](int l) const noexcept { return v[l]; }
};
template <int W>
using R = basic_real<W>;
#define RHEODEM_LANES_BINARY(op)                                                                   \
  template <int W>                                                                               \
  RHEODEM_LANES_INLINE R<W> operator op(const R<W>& a, const R<W>& b) noexcept {                 \
    return R<W>(a.v op b.v);                                                                     \
  }                                                                                              \
  template <int W>                                                                               \
  RHEODEM_LANES_INLINE R<W> operator op(double a, const R<W>& b) noexcept {                      \
    return R<W>(a) op b;                                                                         \
  }                                                                                              \
  template <int W>                                                                               \
  RHEODEM_LANES_INLINE R<W> operator op(const R<W>& a, double b) noexcept {                      \
    return a op R<W>(b);                                                                         \
  }
RHEODEM_LANES_BINARY(+)
RHEODEM_LANES_BINARY(-)
RHEODEM_LANES_BINARY(*)
RHEODEM_LANES_BINARY(/)
#undef RHEODEM_LANES_BINARY
template <int W>
RHEODEM_LANES_INLINE R<W> operator-(const R<W>& a) noexcept { return R<W>(-a.v); }
template <int W>
RHEODEM_LANES_INLINE basic_mask<W> operator<(const R<W>& a, const R<W>& b) noexcept {
  return basic_mask<W>((raw_bits<W>)(a.v < b.v));
}
template <int W>
RHEODEM_LANES_INLINE basic_mask<W> operator>(const R<W>& a, const R<W>& b) noexcept {
  return basic_mask<W>((raw_bits<W>)(a.v > b.v));
}
template <int W>
RHEODEM_LANES_INLINE basic_mask<W> operator>(const R<W>& a, double b) noexcept { return a > R<W>(b); }

/// a where m, else b (a bitwise blend: no branch).
template <int W>
RHEODEM_LANES_INLINE R<W> select(const basic_mask<W>& m, const R<W>& a, const R<W>& b) noexcept {
  return R<W>((raw_real<W>)(((raw_bits<W>)a.v & m.bits) | ((raw_bits<W>)b.v & ~m.bits)));
}
/// |a|: the sign bit cleared, as std::abs does.
template <int W>
RHEODEM_LANES_INLINE R<W> abs(const R<W>& a) noexcept {
  return R<W>((raw_real<W>)((raw_bits<W>)a.v & detail::make<raw_bits<W>, W>([](int) { return INT64_MAX; })));
}
/// std::max per lane: b where a < b, else a.
template <int W>
RHEODEM_LANES_INLINE R<W> max(const R<W>& a, const R<W>& b) noexcept { return select(a < b, b, a); }

namespace detail {
template <int W, std::size_t... L>
RHEODEM_LANES_INLINE auto lower(const raw_real<W>& v, std::index_sequence<L...>) noexcept {
  return __builtin_shufflevector(v, v, L...);
}
template <int W, std::size_t... L>
RHEODEM_LANES_INLINE auto upper(const raw_real<W>& v, std::index_sequence<L...>) noexcept {
  return __builtin_shufflevector(v, v, (L + W / 2)...);
}
template <int W, std::size_t... L>
RHEODEM_LANES_INLINE raw_real<W> join(const raw_real<W / 2>& lo, const raw_real<W / 2>& hi,
                                      std::index_sequence<L...>) noexcept {
  return __builtin_shufflevector(lo, hi, L...);
}
}  // namespace detail

/// Correctly rounded square root per lane (the same bits as std::sqrt).
template <int W>
RHEODEM_LANES_INLINE R<W> sqrt(const R<W>& a) noexcept {
#if defined(__AVX512F__)
  if constexpr (W == 8) return R<W>((raw_real<W>)_mm512_sqrt_pd((__m512d)a.v));
#endif
#if defined(__AVX__)
  if constexpr (W == 4) return R<W>(__builtin_ia32_sqrtpd256(a.v));
#endif
#if defined(__SSE2__)
  if constexpr (W == 2) return R<W>(__builtin_ia32_sqrtpd(a.v));
#endif
  if constexpr (W > 2 && W % 2 == 0) {
    // Two halves: in the AVX2 copy of a baseline build's loop, two VEX-encoded SSE2 roots.
    constexpr auto half = std::make_index_sequence<W / 2>{};
    const R<W / 2> lo = sqrt(R<W / 2>((raw_real<W / 2>)detail::lower<W>(a.v, half)));
    const R<W / 2> hi = sqrt(R<W / 2>((raw_real<W / 2>)detail::upper<W>(a.v, half)));
    return R<W>(detail::join<W>(lo.v, hi.v, std::make_index_sequence<W>{}));
  } else {
    return R<W>(detail::make<raw_real<W>, W>([&](int l) { return std::sqrt(a.v[l]); }));
  }
}

/// Lane l of the result is f(l).
template <int W = width, class F>
RHEODEM_LANES_INLINE R<W> gather(F&& f) noexcept {
  return R<W>(detail::make<raw_real<W>, W>([&](int l) { return static_cast<double>(f(l)); }));
}
template <int W = width>
RHEODEM_LANES_INLINE R<W> load(const double* p) noexcept {
  raw_real<W> r;
  __builtin_memcpy(&r, p, sizeof r);
  return R<W>(r);
}
template <int W>
RHEODEM_LANES_INLINE void store(const R<W>& v, double* p) noexcept { __builtin_memcpy(p, &v.v, sizeof v.v); }

/// A 3-vector per lane.
template <int W>
struct basic_vec {
  R<W> x, y, z;
};
template <int W>
using V = basic_vec<W>;
template <int W>
RHEODEM_LANES_INLINE V<W> operator+(const V<W>& a, const V<W>& b) noexcept { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <int W>
RHEODEM_LANES_INLINE V<W> operator-(const V<W>& a, const V<W>& b) noexcept { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <int W>
RHEODEM_LANES_INLINE V<W> operator*(const R<W>& s, const V<W>& a) noexcept { return {s * a.x, s * a.y, s * a.z}; }
template <int W>
RHEODEM_LANES_INLINE V<W> operator*(double s, const V<W>& a) noexcept { return R<W>(s) * a; }
template <int W>
RHEODEM_LANES_INLINE R<W> dot(const V<W>& a, const V<W>& b) noexcept { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <int W>
RHEODEM_LANES_INLINE R<W> norm2(const V<W>& a) noexcept { return dot(a, a); }
template <int W>
RHEODEM_LANES_INLINE V<W> cross(const V<W>& a, const V<W>& b) noexcept {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <int W>
RHEODEM_LANES_INLINE V<W> select(const basic_mask<W>& m, const V<W>& a, const V<W>& b) noexcept {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

// The native width's types.
using real = basic_real<width>;
using mask = basic_mask<width>;
using vec = basic_vec<width>;

/// v with every lane of every component negated.
template <int W>
RHEODEM_LANES_INLINE V<W> operator-(const V<W>& a) noexcept { return {-a.x, -a.y, -a.z}; }

/// Lane l of a W-vector as a vec3 (for write-back), and W values from a lane-indexed source.
template <int W>
RHEODEM_LANES_INLINE vec3 lane(const V<W>& v, int l) noexcept { return {v.x[l], v.y[l], v.z[l]}; }
template <int W>
RHEODEM_LANES_INLINE double lane(const R<W>& v, int l) noexcept { return v[l]; }
/// Fill `out` lane by lane from at(l), a vec3 or a double.
template <int W, class At>
RHEODEM_LANES_INLINE void load_lanes(V<W>& out, At&& at) noexcept {
  out = {gather<W>([&](int l) { return at(l).x; }), gather<W>([&](int l) { return at(l).y; }),
         gather<W>([&](int l) { return at(l).z; })};
}
template <int W, class At>
RHEODEM_LANES_INLINE void load_lanes(R<W>& out, At&& at) noexcept {
  out = gather<W>([&](int l) { return at(l); });
}

}  // namespace rheodem::contact::lanes

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif
