#!/usr/bin/env bash
# tests/mpi/cli_couette.sh MPIRUN COUETTE_SLICE — the Couette example over ranks (a grid across x, y):
# a run to t = 0.4 on 2 ranks writes a checkpoint, which resumes to t = 0.8 on 3 ranks and on one
# process; both reports must equal the uninterrupted 2-rank run to 0.8 within 1e-7 relative
# (the same settle: a rank count repeats its trajectory; the redistribution's round-off grows
# over the ~1300 shear steps to ~1e-12, measured) and have the same sample and particle counts.
# The uninterrupted run is also checked for its "ranks" and "mpi" keys, and --rank-grid for being
# taken and, when wrong, refused. (A settle on another rank
# count is ~30 000 steps, over which trajectories part by chaos: compared statistically in
# docs/scaling.md, not here.)
set -euo pipefail
mpirun=$1; exe=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
a=(--box 5 --kn 2e4 --warmup 0.1 --json)
"$mpirun" --oversubscribe -np 2 "$exe" "${a[@]}" --time 0.4 --checkpoint "$work/ck.bin" > "$work/half.json" 2>/dev/null
"$mpirun" --oversubscribe -np 3 "$exe" "${a[@]}" --time 0.8 --resume "$work/ck.bin" > "$work/res3.json" 2>/dev/null
"$exe" "${a[@]}" --time 0.8 --resume "$work/ck.bin" > "$work/res1.json" 2>/dev/null
"$mpirun" --oversubscribe -np 2 "$exe" "${a[@]}" --time 0.8 > "$work/full.json" 2>/dev/null
# --rank-grid: a grid other than the chosen one (1x2x1) is taken and reported; malformed or
# not fitting the ranks, it is refused with the reason.
"$mpirun" --oversubscribe -np 2 "$exe" "${a[@]}" --time 0.2 --rank-grid 2x1x0 > "$work/grid.json" 2>/dev/null
if "$exe" "${a[@]}" --time 0.2 --rank-grid 2x1 > /dev/null 2> "$work/bad1.txt"; then echo "FAIL --rank-grid 2x1 accepted"; exit 1; fi
grep -q "must be DXxDYxDZ" "$work/bad1.txt" || { echo "FAIL --rank-grid 2x1: $(cat "$work/bad1.txt")"; exit 1; }
if "$mpirun" --oversubscribe -np 2 "$exe" "${a[@]}" --time 0.2 --rank-grid 3x1x1 > /dev/null 2> "$work/bad2.txt"; then
  echo "FAIL --rank-grid 3x1x1 accepted on 2 ranks"; exit 1
fi
grep -q "does not fit the 2 ranks" "$work/bad2.txt" || { echo "FAIL --rank-grid 3x1x1: $(head -c 600 "$work/bad2.txt")"; exit 1; }
echo "ok   --rank-grid 2x1 and 3x1x1 (on 2 ranks) refused with the reason"
/usr/bin/python3 - "$work" <<'PY'
import json, math, sys
w = sys.argv[1]
full = json.load(open(f"{w}/full.json"))
bad = 0
grid = full["mpi"]["rank_grid"]  # cut across x and y, never along z (the empty space above the bed)
ok = full["ranks"] == 2 and sorted(grid) == [1, 1, 2] and grid[2] == 1 and full["mpi"]["ghost_fraction"] > 0
print(("ok  " if ok else "FAIL") + f" the 2-rank report: ranks {full['ranks']}, mpi {full['mpi']}")
bad += not ok
grid = json.load(open(f"{w}/grid.json"))["mpi"]["rank_grid"]
ok = grid == [2, 1, 1]
print(("ok  " if ok else "FAIL") + f" --rank-grid 2x1x0 on 2 ranks: rank_grid {grid}")
bad += not ok
keys = ("wall_shear_stress", "wall_normal_stress", "stress_ratio", "bed_height", "bed_top",
        "fixed_wall_shear_stress", "order_parameter")
for name, ranks in (("res3", 3), ("res1", 1)):
    d = json.load(open(f"{w}/{name}.json"))
    ok = d["ranks"] == ranks and d["samples"] == full["samples"] and d["n_particles"] == full["n_particles"]
    ok = ok and d["steps"] == full["steps"] and ("mpi" in d) == (ranks > 1)
    for k in keys:
        rel = abs(d[k] - full[k]) / abs(full[k])
        ok = ok and rel < 1e-7
        print(f"{name} {k}: {d[k]!r} vs {full[k]!r} (relative {rel:.2e})")
    for k in ("nu", "order_parameter"):
        for x, y in zip(d["profiles"][k], full["profiles"][k]):
            ok = ok and ((x is None and y is None) or (x is not None and y is not None and abs(x - y) <= 1e-7 * abs(y)))
    print(("ok  " if ok else "FAIL") + f" resumed on {ranks} rank(s) from a checkpoint written on 2")
    bad += not ok
sys.exit(1 if bad else 0)
PY
