#!/usr/bin/env bash
# scripts/lammps_collisions.sh — rheodem's binary collisions side by side with LAMMPS pair granular
# (and pair gran/hooke/history for the linear law): the same two spheres (d = m = 1, the same
# initial gap, velocities and dt as include/rheodem/scenes/binary_collision.hpp), measured the same
# way (normal and tangential restitution, contact time, largest tensile force), for the linear law,
# Hertz–Mindlin with material parameters, JKR and the linear law with rolling resistance. Prints
# the table (case, LAMMPS variant, quantity, rheodem, LAMMPS, relative difference); the parameter
# correspondence and the reading of every difference are in docs/validation.md, §8.
#
#   scripts/lammps_collisions.sh [BUILD] [OUTDIR]
#   scripts/lammps_collisions.sh build validation/lammps/collisions    # what docs/validation.md shows
# OUTDIR (default: a temporary folder, removed) keeps the LAMMPS inputs and logs, rheodem's JSON,
# results.json and table.md. About a minute on one core. Skips (exit 0) with a message where
# LAMMPS is not installed.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}; outdir=${2:-}
lmp=""
for c in lmp lmp_serial lmp_stable lmp_mpi; do command -v "$c" >/dev/null 2>&1 && { lmp=$c; break; }; done
if [[ -z "$lmp" ]]; then
  echo "lammps_collisions: LAMMPS not installed (apt-get install -y lammps): skipped"; exit 0
fi
"$lmp" -h 2>&1 | grep granular >/dev/null || { echo "lammps_collisions: $lmp has no pair granular (GRANULAR package): skipped"; exit 0; }
bin="$build/examples/binary_collision"
[[ -x "$bin" ]] || { echo "lammps_collisions: $bin missing (build the examples)"; exit 1; }
py=/usr/bin/python3; [[ -x "$py" ]] || py=python3
if [[ -z "$outdir" ]]; then
  work=$(mktemp -d); trap 'rm -rf "$work"' EXIT; outdir=$work
else
  mkdir -p "$outdir"
fi
OMP_NUM_THREADS=1 "$py" scripts/lammps_collisions.py "$bin" "$lmp" "$outdir"
if [[ "$outdir" != "${work:-}" ]]; then
  echo "scripts/lammps_collisions.sh $build $outdir  ($(date -u +%Y-%m-%d), $("$lmp" -h 2>&1 | awk '/Large-scale/ && !n {sub(/^ */, ""); print; n = 1}'))" \
    > "$outdir/command.txt"
fi
