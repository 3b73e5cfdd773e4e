#!/usr/bin/env bash
# The test command of the README: install what is missing, configure, build, run every test,
# then build a tiny consumer project against the *installed* package (find_package(rheodem)).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
build=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DRHEODEM_BUILD_TESTS=ON -DRHEODEM_BUILD_EXAMPLES=ON \
      -DRHEODEM_BUILD_BENCH=OFF ${CMAKE_ARGS:-}
cmake --build "$build" -j "$jobs"
(cd "$build" && ctest --output-on-failure -j "$jobs")

# Consumer check: install into a temporary prefix and build tests/consumer against it.
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
cmake -S tests/consumer -B "$prefix/consumer-build" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$prefix/consumer-build" -j "$jobs"
"$prefix/consumer-build/consumer"
