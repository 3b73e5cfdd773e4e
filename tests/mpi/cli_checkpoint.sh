#!/usr/bin/env bash
# tests/mpi/cli_checkpoint.sh MPIRUN HOMOGENEOUS_SHEAR — the example's checkpoint over ranks: a run
# to strain 0.2 on 2 ranks writes a checkpoint, which resumes to 0.4 on 3 ranks and on one
# process; both reports must equal the uninterrupted single-process run to 0.4 within 1e-7
# relative (round-off of the redistribution grows over ~3000 steps to ~1e-10, measured) and have
# the same sample count. For each of velocity Verlet, Gear and leapfrog. Then a run on 2 ranks cut
# across x (--rank-grid 2x1x1: across the sliding images) against the same single-process run, and
# the flag's refusals.
set -euo pipefail
mpirun=$1; exe=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
for integ in velocity_verlet gear leapfrog; do  # leapfrog and Gear: their state travels too
a=(--box 7 --warmup 0.1 --integrator "$integ" --json)
"$mpirun" --oversubscribe -np 2 "$exe" "${a[@]}" --strain 0.2 --checkpoint "$work/ck.bin" > "$work/half.json" 2>/dev/null
"$mpirun" --oversubscribe -np 3 "$exe" "${a[@]}" --strain 0.4 --resume "$work/ck.bin" > "$work/res3.json" 2>/dev/null
"$exe" "${a[@]}" --strain 0.4 --resume "$work/ck.bin" > "$work/res1.json" 2>/dev/null
"$exe" "${a[@]}" --strain 0.4 > "$work/full.json" 2>/dev/null
/usr/bin/python3 - "$work" "$integ" <<'PY'
import json, sys
w, integ = sys.argv[1:3]
full = json.load(open(f"{w}/full.json"))
bad = 0
for name, ranks in (("res3", 3), ("res1", 1)):
    d = json.load(open(f"{w}/{name}.json"))
    ok = d["ranks"] == ranks and d["samples"] == full["samples"] and d["n_particles"] == full["n_particles"]
    for k in ("shear_stress", "pressure", "temperature", "coordination", "order_parameter", "mu_eff"):
        rel = abs(d[k] - full[k]) / abs(full[k])
        ok = ok and rel < 1e-7
        print(f"{integ} {name} {k}: {d[k]!r} vs {full[k]!r} (relative {rel:.2e})")
    print(("ok  " if ok else "FAIL") + f" {integ}: resumed on {ranks} rank(s) from a checkpoint written on 2")
    bad += not ok
sys.exit(1 if bad else 0)
PY
done
a=(--box 7 --warmup 0.1 --json --strain 0.4)
"$mpirun" --oversubscribe -np 2 "$exe" "${a[@]}" --rank-grid 2x1x1 > "$work/x2.json" 2>/dev/null
"$exe" "${a[@]}" > "$work/full.json" 2>/dev/null
/usr/bin/python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
full, d = json.load(open(f"{w}/full.json")), json.load(open(f"{w}/x2.json"))
ok = d["ranks"] == 2 and d["mpi"]["rank_grid"] == [2, 1, 1] and d["samples"] == full["samples"]
for k in ("shear_stress", "pressure", "temperature", "coordination", "order_parameter"):
    rel = abs(d[k] - full[k]) / abs(full[k])
    ok = ok and rel < 1e-7
    print(f"rank grid 2x1x1 {k}: {d[k]!r} vs {full[k]!r} (relative {rel:.2e})")
print(("ok  " if ok else "FAIL") + " 2 ranks cut across x (--rank-grid 2x1x1) against one process")
sys.exit(0 if ok else 1)
PY
if "$mpirun" --oversubscribe -np 2 "$exe" "${a[@]}" --rank-grid 3x1x1 > /dev/null 2> "$work/err.txt"; then
  echo "FAIL a grid of 3 on 2 ranks ran"; exit 1
fi
grep -q "does not fit the 2 ranks" "$work/err.txt" || { echo "FAIL no reason given:"; cat "$work/err.txt"; exit 1; }
if "$exe" "${a[@]}" --rank-grid 2x1 > /dev/null 2> "$work/err.txt"; then echo "FAIL a malformed grid ran"; exit 1; fi
grep -q "rank-grid" "$work/err.txt" || { echo "FAIL no reason given:"; cat "$work/err.txt"; exit 1; }
echo "ok  --rank-grid refusals"
