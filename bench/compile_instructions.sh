#!/usr/bin/env bash
# bench/compile_instructions.sh [INCLUDE_DIR] — the instructions the compiler proper (cc1plus)
# executes for the four TUs of bench/compile_time.sh, counted by valgrind (cachegrind without its
# cache model). Unlike CPU time, the count does not drift with the machine's load, so two versions
# of the headers compare in one number each (pass the other version's include/ folder). Not a
# substitute for compile_time.sh, whose CPU-time ratios are the targets: an instruction of the
# parser and one of the optimiser do not cost the same time (the user TU executes ≈ 4× the
# instructions of <Eigen/Dense> for ≈ 3× its time). Needs valgrind; ≈ 3 minutes on two cores.
set -euo pipefail
cd "$(dirname "$0")/.."
inc=$(realpath "${1:-include}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
. bench/compile_tus.sh
write_compile_tus "$work"
# The cc1plus command line g++ runs for these flags (the driver's own work is not counted).
flags=(-std=c++20 -O2 -fopenmp -I"$inc" -I/usr/include/eigen3)
count() {
  local cc1
  cc1=$(g++ "${flags[@]}" -c "$work/$1.cpp" -o "$work/$1.o" -### 2>&1 | grep -m1 cc1plus | sed -E "s/^ *//; s| -o [^ ]+| -o $work/$1.s|")
  eval "valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file=/dev/null $cc1" 2>&1 |
    sed -nE 's/.*I +refs: +([0-9,]+).*/\1/p' | tr -d ,
}
for tu in eigen umbrella dem user; do count $tu > "$work/$tu.n" & done
wait  # (in parallel: a count does not depend on the load)
declare -A n
for tu in eigen umbrella dem user; do n[$tu]=$(cat "$work/$tu.n"); done
echo "cc1plus instructions (g++ -O2 -fopenmp), headers from $inc"
echo "| TU | instructions (1e9) | ratio to <Eigen/Dense> |"
echo "|---|---|---|"
for tu in eigen umbrella dem user; do
  awk -v t="$tu" -v a="${n[$tu]}" -v e="${n[eigen]}" 'BEGIN { printf "| %s | %.2f | %.2f |\n", t, a / 1e9, a / e }'
done
