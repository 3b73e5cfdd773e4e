#!/usr/bin/env bash
# bench/regress.sh BUILD_DIR — bitwise checksums of short shear runs for every integrator, law,
# OP-tracking switch and thread count, then (below) walls, the Couette samplers and the binary
# collision through the example programs. Run before and after a hot-loop change: identical output
# proves the change left the trajectories bitwise unchanged (diff the two outputs).
set -euo pipefail
b=${1:-build-perf}/bench/bench_shear
for law in linear hertz frictionless; do
  for it in velocity_verlet leapfrog gear symplectic_euler; do
    for t in 1 2; do
      printf '%s %s threads=%s ' "$law" "$it" "$t"
      "$b" --box 7 --steps 1500 --law "$law" --integrator "$it" --threads "$t" --checksum --sample-every 7 \
        | sed -E 's/.*"stress": (\{[^}]*\}).*"checksum": "([0-9a-f]+)".*/\2 \1/'
    done
  done
done
"$b" --box 7 --steps 1500 --no-age --checksum | sed -E 's/.*"checksum": "([0-9a-f]+)".*/no-age \1/'
"$b" --box 7 --tile 2 --steps 500 --threads 2 --checksum | sed -E 's/.*"checksum": "([0-9a-f]+)".*/tile2 threads=2 \1/'
# Walls, gravity and the Couette samplers (open and closed gap), and the binary collision of every
# law and integrator: the examples' JSON without its wall-clock keys, hashed.
ex=${1:-build-perf}/examples
strip_clock() { sed -E 's/"(wall_seconds|particle_steps_per_second)": ?[^,}]*//g' | sha1sum | cut -c1-16; }
printf 'couette open   '; "$ex/couette_slice" --box 5 --warmup 0.2 --time 1.0 --shear-rate 0.5 --vz 0.01 --json 2>/dev/null | strip_clock
printf 'couette closed '; "$ex/couette_slice" --closed --box 5 --nu0 0.58 --warmup 0.2 --time 1.0 --shear-rate 0.5 --json 2>/dev/null | strip_clock
for law in linear hertz; do
  for it in velocity_verlet leapfrog gear symplectic_euler; do
    printf 'collision %s %s ' "$law" "$it"
    "$ex/binary_collision" --contact "$law" --integrator "$it" --e 0.7 --vt 0.8 --mu 0.3 --json | strip_clock
  done
done
