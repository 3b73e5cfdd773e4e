#!/usr/bin/env bash
# bench/mpi_scaling.sh OUT [BUILD_DIR] [REPS] — docs/scaling.md's measurements: the dense sheared
# scene of bench_shear (ν = 0.62, μ_p = 0.5, e = 0.7, k* = 1e5, skin 0.3, OP ages tracked, a
# stress sample every 100 steps) on one process (bench_shear), on 1 and 2 MPI ranks (bench_mpi,
# slabs along z), and LAMMPS `mpirun -np 2` (newton on, skin 0.3, every 1 delay 0 check yes: its
# best exact setting at this size, docs/performance.md round four) from the state bench_shear
# reaches after the same warm-up. REPS interleaved repetitions (default 3), every JSON and LAMMPS
# log kept under OUT with the load average before each run; then the medians
# (bench/mpi_scaling_summary.py OUT).
#   28³: 25 992 particles (the 14³ packing tiled 2³), warm-up 10 000 steps, 4 000 timed;
#   56³: 207 936 particles (tiled 4³), warm-up 1 000 steps, 1 000 timed (rheodem only).
# Needs a build with -DRHEODEM_MPI=ON -DRHEODEM_BUILD_BENCH=ON; LAMMPS is skipped where absent.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: mpi_scaling.sh OUT [BUILD_DIR] [REPS]}
build=${2:-build}; reps=${3:-3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
bench="$build/bench/bench_shear"; mpi="$build/bench/bench_mpi"
for b in "$bench" "$mpi"; do [[ -x "$b" ]] || { echo "mpi_scaling: $b missing"; exit 1; }; done
lmp=""
for c in lmp lmp_mpi lmp_stable; do command -v "$c" >/dev/null 2>&1 && { lmp=$c; break; }; done
mkdir -p "$out"
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit: $(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet 2>/dev/null || echo ' (dirty)')"
  echo "cpu: $(grep -m1 "model name" /proc/cpuinfo | cut -d: -f2- | sed "s/^ *//"), $(nproc --all) cores"
  echo "mpi: $(mpirun --version 2>&1 | head -1)"
  echo "lammps: ${lmp:-none}"
  echo "reps: $reps"
} > "$out/meta.txt"

run() {  # label file command...
  local label=$1 file=$2; shift 2
  echo "$label $(cut -d' ' -f1-3 /proc/loadavg)" >> "$out/load.txt"
  "$@" > "$file"
}
for scene in "28cubed 2 10000 4000" "56cubed 4 1000 1000"; do
  read -r name tile warmup steps <<< "$scene"
  dir="$out/$name"; mkdir -p "$dir"
  common=(--box 14 --tile "$tile" --warmup "$warmup" --steps "$steps" --skin 0.3 --sample-every 100)
  if [[ -n "$lmp" && $name == 28cubed ]]; then
    "$bench" --box 14 --tile "$tile" --steps 1 --warmup "$warmup" --skin 0.3 --lammps-data "$dir/shear.data" > "$dir/state.json"
    /usr/bin/python3 scripts/lammps_shear_input.py "$dir/state.json" shear.data "$dir/in.shear" \
      --steps "$steps" --thermo 100 --newton on --skin 0.3
  fi
  for rep in $(seq "$reps"); do
    run "$name single rep$rep" "$dir/single_rep$rep.json" taskset -c 0 "$bench" "${common[@]}"
    run "$name np1 rep$rep" "$dir/np1_rep$rep.json" mpirun --oversubscribe -np 1 --bind-to core "$mpi" "${common[@]}"
    run "$name np2 rep$rep" "$dir/np2_rep$rep.json" mpirun --oversubscribe -np 2 --bind-to core "$mpi" "${common[@]}"
    if [[ -n "$lmp" && $name == 28cubed ]]; then
      echo "$name lammps_np2 rep$rep $(cut -d' ' -f1-3 /proc/loadavg)" >> "$out/load.txt"
      (cd "$dir" && mpirun --oversubscribe -np 2 --bind-to core "$lmp" -nocite -log "lammps_np2_rep$rep.log" -screen none -in in.shear)
    fi
  done
  rm -f "$dir/shear.data"
done
/usr/bin/python3 bench/mpi_scaling_summary.py "$out"
