// rheodem/contact/detail/isa.hpp — which instruction set the batched force loop runs in: the one
// place where an ISA is named (the laws and the loop above it never are).
//
// A header-only library is compiled by its user, most often for the x86-64 baseline (SSE2,
// 2 lanes). Such a build carries one copy of the batched loop, compiled under
// [[gnu::target("avx2")]] with 4 lanes (contact/detail/batched_pairs.hpp: batched_pairs_avx2),
// which batched_kernel() picks once where the CPU has AVX2; on a CPU without it the loop takes the
// scalar body (contact/force_loop.hpp), not a 2-lane SSE2 copy: desktop and server x86-64 CPUs
// have AVX2 since 2013–15 (some Pentium, Celeron and Atom parts only since about 2020), and each
// copy of the batched loop is code that every user TU compiles (docs/performance.md, Compile time). target("avx2") does not enable FMA, so the AVX2 copy
// computes the scalar body's bits. A build for the CPU it runs on (-march=native), or one with
// -DRHEODEM_NO_DISPATCH (an old CPU: its 2 SSE2 lanes, no AVX2 copy), has the batched loop at its
// native width only. The lane types themselves (their width, the one intrinsic they need, a
// correctly rounded sqrt) are in contact/lanes.hpp.
#pragma once

#include "rheodem/contact/lanes.hpp"

// A baseline x86-64 build (no AVX2 at compile time) also carries an AVX2 copy of the batched loop.
#if RHEODEM_HAS_LANES && defined(__x86_64__) && !defined(__AVX2__) && !defined(RHEODEM_NO_DISPATCH)
#define RHEODEM_LANES_DISPATCH 1
#else
#define RHEODEM_LANES_DISPATCH 0
#endif

namespace rheodem::contact {

/// Which copy of the force loop runs for a vectorizable law: `native` (the batched loop at the
/// lane width the code is compiled for; in a baseline x86-64 build, which has no such copy, the
/// scalar body) or `avx2` (4 lanes; only in a baseline x86-64 build, chosen at start-up where the
/// CPU has AVX2). All give the same bits; tests and benchmarks may force one (forcing avx2 on a
/// CPU without AVX2 would stop at an illegal instruction).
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
  if (RHEODEM_LANES_DISPATCH) return "scalar (no AVX2 on this CPU)";
  return lanes::width == 8 ? "native, 8 lanes" : lanes::width == 4 ? "native, 4 lanes" : "native, 2 lanes";
#else
  return "scalar";
#endif
}

}  // namespace rheodem::contact
