#!/usr/bin/env python3
"""bench/threads_summary.py OUT_DIR — the tables of bench/threads.sh's logs: particle-steps/s
(median and min-max over the repetitions), the 1 -> 2 thread speed-up (median of the
per-repetition ratios), the new/old ratio where a baseline ran, and the per-pass time breakdown
(ns per particle-step, the median repetition)."""
import glob, json, os, statistics, sys

out = sys.argv[1]
runs = {}
for f in glob.glob(os.path.join(out, "*.json")):
    name = os.path.basename(f)[:-5]
    which, tile, threads, rep = name.split("_")
    with open(f) as fh:
        runs[(which, int(tile[4:]), int(threads[7:]), int(rep[3:]))] = json.load(fh)

def rate(d): return d["particle_steps_per_s"] / 1e6
builds = sorted({k[0] for k in runs}, reverse=True)  # new, old
reps = sorted({k[3] for k in runs})
scene = {1: "14³ (3249)", 2: "28³ (25 992)"}
print("| build | scene | 1 thread | 2 threads | 1 → 2, per repetition |")
print("|---|---|---|---|---|")
for b in builds:
    for tile in (1, 2):
        cells = []
        for t in (1, 2):
            v = [rate(runs[(b, tile, t, r)]) for r in reps]
            cells.append(f"{statistics.median(v):.2f} ({min(v):.2f}–{max(v):.2f})")
        s = [rate(runs[(b, tile, 2, r)]) / rate(runs[(b, tile, 1, r)]) for r in reps]
        print(f"| {b} | {scene[tile]} | {cells[0]} | {cells[1]} | **{statistics.median(s):.2f}** ({min(s):.2f}–{max(s):.2f}) |")
if len(builds) == 2:
    print()
    print("| scene | threads | new / old, per repetition |")
    print("|---|---|---|")
    for tile in (1, 2):
        for t in (1, 2):
            s = [rate(runs[("new", tile, t, r)]) / rate(runs[("old", tile, t, r)]) for r in reps]
            print(f"| {scene[tile]} | {t} | {statistics.median(s):.3f} ({min(s):.3f}–{max(s):.3f}) |")
print()
passes = ["force", "neighbour", "integrate", "rebuild_check", "guard"]
print("| build | scene | threads | loop | " + " | ".join(passes) + " |")
print("|---|---|---|---|" + "---|" * len(passes))
for b in builds:
    for tile in (1, 2):
        for t in (1, 2):
            ds = sorted((runs[(b, tile, t, r)] for r in reps), key=rate)
            d = ds[len(ds) // 2]
            ps = d["n"] * d["steps"]
            br = d["time_breakdown_s"]
            cells = [f"{1e9 * br[p] / ps:.1f}" for p in passes]
            print(f"| {b} | {scene[tile]} | {t} | {1e9 * d['wall_s'] / ps:.1f} | " + " | ".join(cells) + " |")
