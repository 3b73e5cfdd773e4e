#!/usr/bin/env bash
# bench/threads.sh OUT_DIR REPS BENCH_SHEAR [BASELINE_BENCH_SHEAR] — one against two OpenMP threads
# on the dense shear scene (ν = 0.62, μ_p = 0.5, k* = 1e5, OP tracking on) at 14³ (3249
# particles) and 28³ (25 992), interleaved REPS times, each run from the packing after a warm-up;
# with a baseline binary (the same program built from an earlier commit) the two alternate
# within each repetition, so that their ratio cancels the host's drift. One JSON per run
# (bench_shear's: rate, CPU time, the per-pass breakdown) in OUT_DIR, the 1-minute load average
# before each in OUT_DIR/load.txt. The tables: bench/threads_summary.py OUT_DIR.
set -euo pipefail
out=$1 reps=$2 new=$3 old=${4:-}
mkdir -p "$out"
: > "$out/load.txt"
for r in $(seq "$reps"); do
  for scene in "14 1 6000" "14 2 1500"; do
    set -- $scene
    for t in 1 2; do
      for which in new old; do
        b=$new; [ "$which" = old ] && b=$old
        [ -n "$b" ] || continue
        name="${which}_tile$2_threads${t}_rep${r}"
        echo "$name $(cut -d' ' -f1 /proc/loadavg)" >> "$out/load.txt"
        pin=(); [ "$t" = 1 ] && pin=(taskset -c 0)
        "${pin[@]}" "$b" --box "$1" --tile "$2" --steps "$3" --warmup 300 --skin 0.3 --threads "$t" > "$out/$name.json"
      done
    done
  done
done
