#!/usr/bin/env bash
# bench/compile_time.sh [REPS] [CXX] — the compile time of a header-only library is part of its
# interface: every user TU pays it. Compiles, interleaved REPS times (default 5), at -O2 with
# OpenMP as the project's targets do:
#   eigen     a TU with #include <Eigen/Dense> and an empty main (the yardstick)
#   umbrella  #include <rheodem/rheodem.hpp>, empty main
#   dem       #include <rheodem/dem.hpp>, empty main
#   user      dem.hpp and one sheared scene run with a sampler (bench/compile_time_user.cpp)
# and prints, per TU, the median CPU time (user + sys) and peak memory, and the ratio of the
# medians to eigen's (a ratio within one run: the machine's speed drifts between runs).
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${1:-5}
cxx=${2:-g++}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
. bench/compile_tus.sh
write_compile_tus "$work"
flags=(-std=c++20 -O2 -fopenmp -Iinclude -I/usr/include/eigen3 -c)
for r in $(seq "$reps"); do
  for tu in eigen umbrella dem user; do
    /usr/bin/time -f "$tu %U %S %M" "$cxx" "${flags[@]}" "$work/$tu.cpp" -o "$work/$tu.o" 2>> "$work/times.txt"
  done
done
/usr/bin/python3 - "$work/times.txt" "$cxx" "$reps" <<'PY'
import collections, statistics, sys
t = collections.defaultdict(list); m = collections.defaultdict(list)
for line in open(sys.argv[1]):
    f = line.split()
    if len(f) == 4 and f[0] in ("eigen", "umbrella", "dem", "user"):
        t[f[0]].append(float(f[1]) + float(f[2])); m[f[0]].append(int(f[3]))
ref = statistics.median(t["eigen"])
print(f"compiler {sys.argv[2]}, -O2 -fopenmp, {sys.argv[3]} interleaved repetitions")
print("| TU | CPU s (median) | min–max | peak MB | ratio to <Eigen/Dense> |")
print("|---|---|---|---|---|")
for tu in ("eigen", "umbrella", "dem", "user"):
    med = statistics.median(t[tu])
    print(f"| {tu} | {med:.2f} | {min(t[tu]):.2f}–{max(t[tu]):.2f} | {max(m[tu]) / 1024:.0f} | {med / ref:.2f} |")
PY
