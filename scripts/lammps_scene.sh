#!/usr/bin/env bash
# scripts/lammps_scene.sh — run one homogeneous-shear scene of rheodem in LAMMPS
# (pair gran/hooke/history, fix nve/sphere, fix deform xy erate remap v; the correspondence is in
# scripts/compare_lammps.sh) and print LAMMPS' steady means of T, p and τ = −σ_xy over the second
# half of the run, next to rheodem's homogeneous_shear on the same scene. The independent check
# that docs/validation.md uses where our DEM disagrees with the thesis.
#
#   scripts/lammps_scene.sh BUILD NU MU E KSTAR BOX STRAIN [OUTDIR]
#   scripts/lammps_scene.sh build 0.45 0.5 0.7 1e5 10 10
# With OUTDIR, the LAMMPS input and log, rheodem's JSON and the printed summary (summary.txt) are
# kept there (docs/validation.md's cross-checks are committed this way, validation/lammps/).
# Skips (exit 0) with a message where LAMMPS is not installed.
set -euo pipefail
cd "$(dirname "$0")/.."
build=$1; nu=$2; mu=$3; e=$4; kstar=$5; box=$6; strain=$7; outdir=${8:-}
command -v lmp >/dev/null 2>&1 || { echo "lammps_scene: LAMMPS (lmp) not installed: skipped"; exit 0; }
bench=$build/bench/bench_shear
[[ -x "$bench" ]] || { echo "lammps_scene: $bench missing (build with -DRHEODEM_BUILD_BENCH=ON)"; exit 1; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
"$bench" --box "$box" --nu "$nu" --mu "$mu" --e "$e" --kstar "$kstar" --steps 1 --warmup 0 \
  --lammps-data "$work/scene.data" > "$work/scene.json"
steps=$(python3 -c "import json; print(int(round($strain / json.load(open('$work/scene.json'))['dt'])))")
python3 scripts/lammps_shear_input.py "$work/scene.json" "$work/scene.data" "$work/in.scene" \
  --steps "$steps" --thermo 100 --temperature
lmp -nocite -log "$work/log.lammps" -screen none -in "$work/in.scene"
"$build/examples/homogeneous_shear" --nu "$nu" --mu "$mu" --e "$e" --kstar "$kstar" --box "$box" \
  --warmup "$(python3 -c "print($strain/2)")" --strain "$(python3 -c "print($strain/2)")" --json > "$work/rheodem.json" 2>/dev/null
python3 - "$work" <<'PY' | tee "$work/summary.txt"
import json, math, sys
work = sys.argv[1]
rows, on = [], False
for line in open(f"{work}/log.lammps"):
    f = line.split()
    if f[:1] == ["Step"]: on = True; continue
    if on and line.startswith("Loop time"): break
    if on and len(f) == 6 and f[0].isdigit(): rows.append([float(x) for x in f])
rows = rows[len(rows) // 2:]
def mean_err(v, nb=10):
    b = len(v) // nb
    blocks = [sum(v[i * b:(i + 1) * b]) / b for i in range(nb)]
    m = sum(blocks) / nb
    return m, math.sqrt(sum((x - m) ** 2 for x in blocks) / (nb - 1) / nb)
# LAMMPS temp (lj): Σ m v²/(k_B dof), dof = 3N − 3; rheodem: Σ m v²/(3 Σ m) — equal to O(1/N)
T = mean_err([x[1] for x in rows]); p = mean_err([(x[2] + x[3] + x[4]) / 3 for x in rows])
tau = mean_err([-x[5] for x in rows])
r = json.load(open(f"{work}/rheodem.json"))
print(f"LAMMPS : T = {T[0]:.4g} ± {T[1]:.2g}   p = {p[0]:.4g} ± {p[1]:.2g}   tau = {tau[0]:.4g} ± {tau[1]:.2g}")
print(f"rheodem: T = {r['temperature']:.4g} ± {r['temperature_err']:.2g}   p = {r['pressure']:.4g} ± {r['pressure_err']:.2g}   "
      f"tau = {r['shear_stress']:.4g} ± {r['shear_stress_err']:.2g}")
PY
if [[ -n "$outdir" ]]; then
  mkdir -p "$outdir"
  cp "$work/in.scene" "$work/log.lammps" "$work/rheodem.json" "$work/summary.txt" "$outdir/"
  echo "scripts/lammps_scene.sh BUILD $nu $mu $e $kstar $box $strain  ($(lmp -h | grep -m1 'Large-scale'))" > "$outdir/command.txt"
fi
