#!/usr/bin/env bash
# scripts/compare_lammps.sh — the same homogeneous-shear scene in rheodem and in LAMMPS
# (pair gran/hooke/history + fix nve/sphere + fix deform xy erate ... remap v), same
# configuration, same steps, same thread count: prints both codes' particle-steps per second,
# their ratio, and both codes' mean stresses (pressure convention) with their difference.
#
#   scripts/compare_lammps.sh [BUILD_DIR] [BOX] [TILE] [STEPS] [THREADS] [SAMPLE_EVERY] [DISCARD]
#   scripts/compare_lammps.sh build-perf 14 1 20000 1 100 5000     # the 14³ scene (3249 particles)
#   scripts/compare_lammps.sh build-perf 14 2 3000 1 100 0          # 25 992 particles
#
# Correspondence (docs/performance.md §LAMMPS): our SLLOD peculiar velocities c map to LAMMPS
# lab velocities c + γ̇ (y − y_lo) x̂ (temp/deform's streaming profile is zero at y_lo); our
# Lees–Edwards offset is LAMMPS' xy tilt (flips are an equivalent relabelling of the images);
# kn, kt, γ_n (1/time, multiplying m_eff: same in both), γ_t = 0, dampflag 0, μ_p; the stress is
# compute pressure with temp/deform (kinetic part from the peculiar velocities) — both codes use
# P_ab = (Σ m c_a c_b + Σ r_a f_b)/V, positive in compression, so pxy < 0 under γ̇ > 0 in both.
# Skips (exit 0) with a message where LAMMPS is not installed.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-perf}; box=${2:-14}; tile=${3:-1}; steps=${4:-20000}; threads=${5:-1}
every=${6:-100}; discard=${7:-5000}
lmp=""
for c in lmp lmp_serial lmp_stable lmp_mpi; do command -v "$c" >/dev/null 2>&1 && { lmp=$c; break; }; done
if [[ -z "$lmp" ]]; then
  echo "compare_lammps: LAMMPS not installed (apt-get install -y lammps): skipped"; exit 0
fi
bench="$build/bench/bench_shear"
[[ -x "$bench" ]] || { echo "compare_lammps: $bench missing (build with -DRHEODEM_BUILD_BENCH=ON)"; exit 1; }
work=${KEEP_WORK:-$(mktemp -d)}; mkdir -p "$work"; [[ -n "${KEEP_WORK:-}" ]] || trap 'rm -rf "$work"' EXIT

# 1. rheodem: writes the initial configuration, then runs and times the loop.
OMP_NUM_THREADS=$threads "$bench" --box "$box" --tile "$tile" --steps "$steps" --threads "$threads" \
  --sample-every "$every" --discard "$discard" --lammps-data "$work/shear.data" \
  --stress-out "$work/rheodem_stress.txt" > "$work/rheodem.json"

# 2. LAMMPS input with the same parameters (read back from rheodem's JSON).
# NEWTON=on (default: LAMMPS at its fastest in serial, each pair across a periodic boundary once)
# or off (the granular default, which computes those pairs twice: +11 % listed pairs at 14³).
newton=${NEWTON:-on}
python3 scripts/lammps_shear_input.py "$work/rheodem.json" "$work/shear.data" "$work/in.shear" \
  --steps "$steps" --thermo "$every" --newton "$newton"
# Several threads: LAMMPS' OPENMP package where built in, else MPI ranks (the Debian package has
# no OPENMP package), one per thread.
launch=(); lmpflags=()
if [[ "$threads" -gt 1 ]]; then
  if "$lmp" -h | grep -q OPENMP; then lmpflags=(-sf omp -pk omp "$threads")
  else launch=(mpirun --allow-run-as-root --oversubscribe -np "$threads"); fi
fi
OMP_NUM_THREADS=$threads "${launch[@]}" "$lmp" -nocite -log "$work/log.lammps" -screen none "${lmpflags[@]}" -in "$work/in.shear"

# 3. Compare.
python3 - "$work" "$discard" "$threads" <<'EOF'
import json, math, re, sys
work, discard, threads = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
r = json.load(open(f"{work}/rheodem.json"))
log = open(f"{work}/log.lammps").read()
m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", log)
loop, nsteps, natoms = float(m.group(1)), int(m.group(3)), int(m.group(4))
rows, on = [], False
for line in log.splitlines():
    if line.split()[:1] == ["Step"]: on = True; continue
    if on and line.startswith("Loop time"): break
    if on:
        f = line.split()
        if len(f) == 5 and f[0].isdigit(): rows.append([float(x) for x in f])
rows = [x for x in rows if x[0] > discard]
def mean_err(v):
    n = len(v); mu = sum(v) / n
    # standard error from 5 blocks (samples are correlated over a strain of ~0.1)
    b = max(n // 5, 1); blocks = [sum(v[i:i+b]) / b for i in range(0, b * 5, b)] if n >= 5 else v
    sd = math.sqrt(sum((x - sum(blocks)/len(blocks))**2 for x in blocks) / max(len(blocks) - 1, 1))
    return mu, sd / math.sqrt(len(blocks))
lps = natoms * nsteps / loop
mc = re.search(r"([0-9.]+)% CPU use", log)
lcpu = loop * float(mc.group(1)) / 100 if mc else float("nan")
print(f"scene: N = {natoms}, steps = {nsteps}, threads = {threads}, dt = {r['dt']:.6g}")
mb = re.search(r"Neighbor list builds = (\d+)", log)
mn = re.search(r"Total # of neighbors = (\d+)", log)
newton = re.search(r"^newton (\w+)", open(f"{work}/in.shear").read(), re.M).group(1)
print(f"neighbour-list rebuilds: rheodem {r.get('rebuilds', 'n/a')}, LAMMPS {mb.group(1) if mb else 'n/a'}; "
      f"listed pairs: rheodem {r.get('contacts_listed', 'n/a')}, LAMMPS {mn.group(1) if mn else 'n/a'} "
      f"(LAMMPS newton {newton})")
# LAMMPS' own breakdown of its loop (Pair, Neigh, Comm, Modify, Output, Other)
for line in log.splitlines():
    f = [x.strip() for x in line.split("|")]
    if len(f) == 6 and f[0] in ("Pair", "Neigh", "Comm", "Modify", "Output", "Other"):
        print(f"  LAMMPS {f[0]:<6} {float(f[5]):5.1f} % of its loop")
print(f"rheodem : {r['particle_steps_per_s']:.4g} particle-steps/s  (loop {r['wall_s']:.3f} s)")
print(f"LAMMPS  : {lps:.4g} particle-steps/s  (loop {loop:.3f} s)")
print(f"ratio rheodem/LAMMPS = {r['particle_steps_per_s'] / lps:.3f}   (wall clock)")
if threads == 1:
  print(f"ratio of CPU times LAMMPS/rheodem = {lcpu / r['cpu_s']:.3f}   (loop CPU: rheodem {r['cpu_s']:.3f} s, "
        f"LAMMPS {lcpu:.3f} s; robust to other load on the machine)")
ours = [[float(x) for x in l.split()] for l in open(f"{work}/rheodem_stress.txt")]
ours = [x for x in ours if x[0] > discard]
for k, col in (("xx", 1), ("yy", 2), ("zz", 3), ("xy", 4)):
    mu, se = mean_err([x[col] for x in rows])
    mo, so = mean_err([x[col] for x in ours])
    print(f"stress {k}: rheodem {mo:.6g} ± {so:.2g}   LAMMPS {mu:.6g} ± {se:.2g}   "
          f"rel. diff {(mo - mu) / abs(mu):+.4f} ± {math.hypot(so, se) / abs(mu):.4f}")
print(json.dumps({"n": natoms, "steps": nsteps, "threads": threads, "rheodem_ps": r["particle_steps_per_s"],
                  "lammps_ps": lps, "ratio": r["particle_steps_per_s"] / lps, "cpu_ratio": lcpu / r["cpu_s"],
                  "lammps_newton": newton, "rheodem_rebuilds": r.get("rebuilds"),
                  "lammps_rebuilds": int(mb.group(1)) if mb else None}))
EOF
