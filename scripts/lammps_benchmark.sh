#!/usr/bin/env bash
# scripts/lammps_benchmark.sh — the speed comparison with LAMMPS of docs/performance.md, repeated
# and interleaved, with every log kept: the data behind each number of the comparison.
#
#   [THREADS=T] scripts/lammps_benchmark.sh OUT [BUILD_DIR] [REPS]
#   scripts/lammps_benchmark.sh validation/lammps/round4 build 3
#   THREADS=2 scripts/lammps_benchmark.sh validation/lammps/round4_2threads build 3
#   /usr/bin/python3 scripts/lammps_summary.py validation/lammps/round4     # the tables, from the logs
#
# Scenes: dense homogeneous shear, ν = 0.62, μ_p = 0.5, e = 0.7, k* = 1e5 (bench_shear's defaults),
# 14³ (3249 particles) and 28³ (25 992, the 14³ packing tiled 2³). Each scene is sheared for
# WARMUP steps first (2 strain units at 14³, 1 at 28³: the stresses are steady, the start-up
# transient of the packing is over); bench_shear then writes that state as the LAMMPS data file,
# so both codes time the same steady state (LAMMPS starts its tangential springs at zero, and
# its first rebuild check happens at once). One thread pinned to core 0 (taskset) when
# available; with THREADS=T > 1, rheodem on T OpenMP threads and LAMMPS on T MPI ranks (the Debian
# LAMMPS has no OPENMP package), unpinned, and only the skin-0.3 configurations. Configurations, run interleaved REPS times (all configurations once, then again):
#   rheodem skin 0.3 (LAMMPS' skin), 0.2 and 0.4 (rheodem's optimum is flat in between);
#   LAMMPS newton on at skin 0.3, 0.2, 0.4 and 0.5, and newton off at skin 0.3 (its granular
#   default), always `neigh_modify every 1 delay 0 check yes` — LAMMPS' exact setting: a larger
#   `every` or `delay` risks missed pairs (LAMMPS' "Dangerous builds"), which we do not accept
#   for a comparison of the same physics, and the check itself is cheap (Neigh is the rebuilds).
# The 28³ scene runs fewer configurations (rheodem 0.3; LAMMPS on at 0.2, 0.3, 0.4, off at 0.3)
# over a shorter window (0.4 strain units: its stresses are indicative only).
# Records per run: bench_shear's JSON (rates, CPU time, rebuilds, listed and touching pairs, the
# per-pass time breakdown), its stress series; LAMMPS' input and log (Loop time, CPU use, its
# timing breakdown, neighbour and rebuild counts, touching contacts); the load average before
# each run (load.txt), the machine (meta.txt, lscpu.txt). The data files themselves are deleted (the scene is regenerated from the
# seed). Skips (exit 0) where LAMMPS is not installed.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: lammps_benchmark.sh OUT [BUILD_DIR] [REPS]}
build=${2:-build}; reps=${3:-3}
lmp=""
for c in lmp lmp_serial lmp_stable lmp_mpi; do command -v "$c" >/dev/null 2>&1 && { lmp=$c; break; }; done
[[ -n "$lmp" ]] || { echo "lammps_benchmark: LAMMPS not installed (apt-get install -y lammps): skipped"; exit 0; }
bench="$build/bench/bench_shear"
[[ -x "$bench" ]] || { echo "lammps_benchmark: $bench missing (build with -DRHEODEM_BUILD_BENCH=ON)"; exit 1; }
threads=${THREADS:-1}
pin=(); [[ $threads -eq 1 ]] && command -v taskset >/dev/null 2>&1 && pin=(taskset -c 0)
launch=(); [[ $threads -gt 1 ]] && launch=(mpirun --allow-run-as-root --oversubscribe -np "$threads")
mkdir -p "$out"

{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit: $(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet 2>/dev/null || echo ' (dirty)')"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores"
  echo "compiler: $(grep -m1 CMAKE_CXX_COMPILER: "$build/CMakeCache.txt" | cut -d= -f2) $(g++ -dumpfullversion 2>/dev/null), $(grep -m1 CMAKE_BUILD_TYPE: "$build/CMakeCache.txt" | cut -d= -f2), flags: $(grep -m1 '^CMAKE_CXX_FLAGS:' "$build/CMakeCache.txt" | cut -d= -f2)"
  echo "force kernel: $("$bench" --box 5 --steps 1 | sed -n 's/.*"force_kernel": "\([^"]*\)".*/\1/p')"
  echo "lammps: $("$lmp" -h | grep -m1 -i 'Large-scale' | sed 's/^ *//')"
  echo "reps: $reps, threads (rheodem) / MPI ranks (LAMMPS): $threads, pinned: ${pin[*]:-no}"
} > "$out/meta.txt"
lscpu 2>/dev/null | grep -v '^Vulnerability' > "$out/lscpu.txt" || true

# scene name, bench_shear --box, --tile, timed steps, warm-up steps, sampling interval, configs
scenes=("14cubed 14 1 20000 20000 100 r0.3 r0.2 r0.4 Lon0.3 Lon0.2 Lon0.4 Lon0.5 Loff0.3"
        "28cubed 14 2 4000 10000 100 r0.3 Lon0.3 Lon0.2 Lon0.4 Loff0.3")
[[ $threads -gt 1 ]] && scenes=("14cubed 14 1 20000 20000 100 r0.3 Lon0.3 Loff0.3"
                                "28cubed 14 2 4000 10000 100 r0.3 Lon0.3 Loff0.3")

run_one() {  # scene_dir box tile steps warmup every config rep
  local dir=$1 box=$2 tile=$3 steps=$4 warmup=$5 every=$6 cfg=$7 rep=$8
  local d="$dir/$cfg/rep$rep"; mkdir -p "$d"
  echo "$(basename "$dir") $cfg rep$rep $(cut -d' ' -f1-3 /proc/loadavg)" >> "$out/load.txt"
  case $cfg in
    r*)
      local skin=${cfg#r}
      OMP_NUM_THREADS=$threads "${pin[@]}" "$bench" --box "$box" --tile "$tile" --steps "$steps" --warmup "$warmup" --threads "$threads" \
        --skin "$skin" --sample-every "$every" --stress-out "$d/rheodem_stress.txt" > "$d/rheodem.json" ;;
    L*)
      local newton=on skin=${cfg#Lon}
      [[ $cfg == Loff* ]] && { newton=off; skin=${cfg#Loff}; }
      /usr/bin/python3 scripts/lammps_shear_input.py "$dir/state.json" "$dir/shear.data" "$d/in.shear" \
        --steps "$steps" --thermo "$every" --newton "$newton" --skin "$skin" --count-contacts
      sed -i "s|read_data $dir/shear.data|read_data shear.data   # written by bench_shear after the warm-up (not kept)|" "$d/in.shear"
      (cd "$d" && ln -sf "../../shear.data" shear.data &&
        OMP_NUM_THREADS=1 "${pin[@]}" "${launch[@]}" "$lmp" -nocite -log log.lammps -screen none -in in.shear && rm -f shear.data) ;;
  esac
}

for s in "${scenes[@]}"; do
  read -r name box tile steps warmup every cfgs <<< "$s"
  dir="$out/$name"; mkdir -p "$dir"
  # the steady state both codes start from (the same for every repetition: the run is deterministic)
  "$bench" --box "$box" --tile "$tile" --steps 1 --warmup "$warmup" --threads 1 --skin 0.3 \
    --lammps-data "$dir/shear.data" > "$dir/state.json"
  for rep in $(seq "$reps"); do
    for cfg in $cfgs; do run_one "$dir" "$box" "$tile" "$steps" "$warmup" "$every" "$cfg" "$rep"; done
  done
  rm -f "$dir/shear.data"
done
/usr/bin/python3 scripts/lammps_summary.py "$out"
