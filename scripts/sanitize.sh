#!/usr/bin/env bash
# Build the test suite with AddressSanitizer + UndefinedBehaviorSanitizer (-DRHEODEM_SANITIZE=ON)
# in build-asan and run it under ctest. Any sanitizer report aborts the test (-fno-sanitize-recover).
#   scripts/sanitize.sh                 # every test executable
#   TARGETS="test_reliability" scripts/sanitize.sh   # a subset (ctest then runs those tests only)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build-asan}
jobs=${JOBS:-$(nproc)}
# -O1 -g1 (ASan's recommended level; line tables for the reports): a test TU compiles 2.9x faster
# and in 40 % less memory than at RelWithDebInfo's -O2 -g (measured on energy_test.cpp: 48 vs
# 139 s, 0.63 vs 1.09 GB), which is most of this script's time.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
      -DRHEODEM_SANITIZE=ON -DRHEODEM_BUILD_TESTS=ON \
      -DRHEODEM_BUILD_EXAMPLES=ON -DRHEODEM_BUILD_BENCH=OFF ${CMAKE_ARGS:-}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
if [[ -n "${TARGETS:-}" ]]; then
  regex=""
  for t in $TARGETS; do
    cmake --build "$build" --target "$t" -j "$jobs"
    regex+="${regex:+|}^${t#test_}\$"
  done
  (cd "$build" && ctest --output-on-failure -R "$regex")
else
  cmake --build "$build" -j "$jobs"
  # the reproduction preset is a physics-trend test of the release build; under ASan it only adds
  # minutes (the example programs are still exercised by test_cli and test_reliability)
  (cd "$build" && ctest --output-on-failure -j "$jobs" -E reproduce_quick)
fi
