#!/usr/bin/env python3
"""The rheodem-vs-LAMMPS tables of docs/performance.md, computed from the kept logs.

    /usr/bin/python3 scripts/lammps_summary.py DIR        # DIR as written by scripts/lammps_benchmark.sh

Per scene and configuration (rN: rheodem at skin N; LonN / LoffN: LAMMPS at newton on / off and
skin N): particle-steps per second of the timed loop (wall clock and CPU time; median and
min–max over the interleaved repetitions), neighbour rebuilds, listed and touching pairs per
particle, and each code's own breakdown of its loop. Then the ratios (of medians, and the range
of the per-repetition ratios: repetition k of every configuration ran in the same sweep), and the
mean stresses of both codes with block standard errors. Standard library only.
"""
import json
import math
import os
import re
import statistics
import sys


DISCARD = 0.2  # fraction of the timed window left out of the stress means
# the passes compared: force loop / LAMMPS Pair, rebuilds / Neigh, the rest (integrator, rebuild
# test, guards, sampling / Comm, Modify, Output, Other)
PASSES = ("pair forces", "neighbour rebuilds", "the rest")


def lammps_run(d):
    log = open(os.path.join(d, "log.lammps")).read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", log)
    loop, steps, n = float(m.group(1)), int(m.group(3)), int(m.group(4))
    cpu = re.search(r"([0-9.]+)% CPU use", log)
    part = log[m.end():]  # the first run's summary (a zero-step run counting contacts follows)
    part = part[:part.find("Loop time of", 1)] if "Loop time of" in part else part
    brk = {}
    for line in part.splitlines():
        f = [x.strip() for x in line.split("|")]
        if len(f) == 6 and f[0] in ("Pair", "Neigh", "Comm", "Modify", "Output", "Other"):
            brk[f[0]] = float(f[5])
    rows, on = [], False
    for line in log.splitlines():
        if line.split()[:2] == ["Step", "c_p[1]"]:
            on = True
            continue
        if on and line.startswith("Loop time"):
            break
        if on:
            f = line.split()
            if len(f) == 5 and f[0].isdigit():
                rows.append([float(x) for x in f])
    contacts = re.search(r"Step c_contacts\s*\n\s*\d+\s+([0-9.eE+-]+)", log)
    get = lambda pat: int(re.search(pat, part).group(1)) if re.search(pat, part) else None
    return dict(n=n, steps=steps, threads=int(m.group(2)), wall=loop, cpu=loop * float(cpu.group(1)) / 100 if cpu else float("nan"),
                rebuilds=get(r"Neighbor list builds = (\d+)"), dangerous=get(r"Dangerous builds = (\d+)"),
                listed=get(r"Total # of neighbors = (\d+)"),
                touching=float(contacts.group(1)) / 2 if contacts else None, breakdown=brk, stress=rows)


def rheodem_run(d):
    r = json.load(open(os.path.join(d, "rheodem.json")))
    rows = [[float(x) for x in l.split()] for l in open(os.path.join(d, "rheodem_stress.txt"))]
    b = r["time_breakdown_s"]
    brk = {k: 100 * v / r["wall_s"] for k, v in b.items()}
    return dict(n=r["n"], steps=r["steps"], threads=r["threads"], wall=r["wall_s"], cpu=r["cpu_s"], rebuilds=r["rebuilds"], dangerous=None,
                listed=r["contacts_listed"], touching=r.get("touching"), breakdown=brk, stress=rows,
                kernel=r.get("force_kernel"))


def mean_err(v, blocks=5):
    """Mean and its standard error from `blocks` contiguous blocks (samples are correlated)."""
    n = len(v)
    mu = sum(v) / n
    b = n // blocks
    if b == 0:
        return mu, float("nan")
    means = [sum(v[i * b:(i + 1) * b]) / b for i in range(blocks)]
    m = sum(means) / blocks
    return mu, math.sqrt(sum((x - m) ** 2 for x in means) / (blocks - 1) / blocks)


def fmt_rate(x):
    return f"{x / 1e6:.2f}"


def main(top):
    if os.path.exists(os.path.join(top, "meta.txt")):
        print("".join("    " + l for l in open(os.path.join(top, "meta.txt"))))
    loads = []
    if os.path.exists(os.path.join(top, "load.txt")):
        loads = [float(l.split()[3]) for l in open(os.path.join(top, "load.txt")) if len(l.split()) >= 6]
    if loads:
        print(f"1-min load average before the runs: median {statistics.median(loads):.2f}, "
              f"range {min(loads):.2f}–{max(loads):.2f} (2 cores; 1.0 = this benchmark alone)\n")
    for scene in sorted(d for d in os.listdir(top) if os.path.isdir(os.path.join(top, d))):
        sdir = os.path.join(top, scene)
        cfgs = sorted(c for c in os.listdir(sdir) if os.path.isdir(os.path.join(sdir, c)))
        runs = {}
        for c in cfgs:
            reader = rheodem_run if c.startswith("r") else lammps_run
            reps = sorted(os.listdir(os.path.join(sdir, c)))
            runs[c] = {rep: reader(os.path.join(sdir, c, rep)) for rep in reps}
        any_run = next(iter(next(iter(runs.values())).values()))
        t = any_run["threads"]
        print(f"### {scene}: {any_run['n']} particles, {any_run['steps']} steps, "
              f"{t} thread{'s' if t > 1 else ''} (rheodem) / MPI rank{'s' if t > 1 else ''} (LAMMPS)\n")
        print("| configuration | p-s/s wall, 10⁶ (median, min–max) | p-s/s CPU, 10⁶ (median) | rebuilds | "
              "listed pairs / N | touching / N | own breakdown of the loop, % |")
        print("|---|---|---|---|---|---|---|")
        rate = {}
        for c in cfgs:
            rs = list(runs[c].values())
            w = [r["n"] * r["steps"] / r["wall"] for r in rs]
            cp = [r["n"] * r["steps"] / r["cpu"] for r in rs]
            rate[c] = (w, cp)
            r0 = rs[0]
            if c.startswith("r"):
                b = r0["breakdown"]
                brk = (f"force {b['force']:.0f}, neighbour {b['neighbour']:.1f}, rebuild test {b['rebuild_check']:.1f}, "
                       f"integrate {b['integrate']:.1f}, guard {b['guard']:.1f}, sampling {b['sampling']:.1f}")
                name = f"rheodem, skin {c[1:]}"
            else:
                b = r0["breakdown"]
                brk = ", ".join(f"{k} {v:.1f}" for k, v in b.items() if k in ("Pair", "Neigh", "Comm", "Modify", "Output", "Other"))
                newton = "on" if c.startswith("Lon") else "off"
                name = f"LAMMPS, newton {newton}, skin {c[3:] if newton == 'on' else c[4:]}"
                if r0["dangerous"]:
                    brk += f"; {r0['dangerous']} dangerous builds"
            reb = sorted({r["rebuilds"] for r in rs})
            touch = f"{r0['touching'] / r0['n']:.3f}" if r0["touching"] is not None else "–"
            # CPU time is comparable for one thread only (rheodem's sums its threads, LAMMPS' is per rank)
            cpu_rate = fmt_rate(statistics.median(cp)) if r0["threads"] == 1 else "–"
            print(f"| {name} | {fmt_rate(statistics.median(w))} ({fmt_rate(min(w))}–{fmt_rate(max(w))}) | "
                  f"{cpu_rate} | {'/'.join(map(str, reb))} | {r0['listed'] / r0['n']:.3f} | "
                  f"{touch} | {brk} |")
        # per pass, in ns per particle-step (the repetition with the median rate): what each costs
        print()
        print("| configuration | ns per particle-step: " + " / ".join(("loop",) + PASSES) + " | per rebuild, in steps |")
        print("|---|---|---|")
        for c in cfgs:
            rs = sorted(runs[c].values(), key=lambda r: r["wall"])
            r = rs[len(rs) // 2]
            ns = 1e9 * r["wall"] / (r["n"] * r["steps"])
            b = r["breakdown"]
            if c.startswith("r"):
                parts = [b["force"], b["neighbour"], b["rebuild_check"] + b["integrate"] + b["guard"] + b["sampling"]]
                neigh = b["neighbour"]
            else:
                parts = [b.get("Pair", 0), b.get("Neigh", 0), 100 - b.get("Pair", 0) - b.get("Neigh", 0)]
                neigh = b.get("Neigh", 0)
            per_rebuild = neigh / 100 * r["steps"] / r["rebuilds"] if r["rebuilds"] else float("nan")
            print(f"| {c} | {ns:.0f} / " + " / ".join(f"{ns * x / 100:.0f}" for x in parts) + f" | {per_rebuild:.1f} |")
        rcfg = [c for c in cfgs if c.startswith("r")]
        lcfg = [c for c in cfgs if c.startswith("L")]
        best_r = max(rcfg, key=lambda c: statistics.median(rate[c][0]))
        best_l = max(lcfg, key=lambda c: statistics.median(rate[c][0]))
        print()
        # The machine's speed drifts over minutes (a shared VM): repetition k of two configurations
        # ran close together, so the per-repetition ratios are the fairer statistic.
        print("| ratio | of the wall-clock medians | per repetition: median (min–max) | of the CPU-time medians |")
        print("|---|---|---|---|")
        pairs = [(best_r, best_l, "rheodem at its best skin / LAMMPS at its best setting")]
        if "r0.3" in rcfg:
            for l in ("Lon0.3", "Loff0.3"):
                if l in lcfg:
                    pairs.append(("r0.3", l, f"rheodem skin 0.3 / {l}"))
        for a, b, what in pairs:
            wa, ca = rate[a]
            wb, cb = rate[b]
            per = [x / y for x, y in zip(wa, wb)]
            cpu_ratio = f"{statistics.median(ca) / statistics.median(cb):.2f}" if any_run["threads"] == 1 else "–"
            print(f"| {what} ({a} / {b}) | {statistics.median(wa) / statistics.median(wb):.2f} | "
                  f"**{statistics.median(per):.2f}** ({min(per):.2f}–{max(per):.2f}) | {cpu_ratio} |")
        print()
        # the stresses of one repetition (every repetition of a configuration is the same trajectory)
        ref_l = "Lon0.3" if "Lon0.3" in lcfg else best_l
        ours = next(iter(runs["r0.3" if "r0.3" in rcfg else best_r].values()))["stress"]
        theirs = next(iter(runs[ref_l].values()))["stress"]
        # LAMMPS starts its tangential springs at zero (the data file carries no contact history):
        # the first fifth of the window, a few contact lifetimes, is left out of both codes' means
        steps = any_run["steps"]
        ours = [x for x in ours if x[0] - ours[0][0] >= DISCARD * steps]
        theirs = [x for x in theirs if x[0] > DISCARD * steps]
        print(f"Mean stresses over the timed window without its first {DISCARD:.0%} (rheodem skin 0.3 vs "
              f"{ref_l}; 5-block standard errors):\n")
        print("| component | rheodem | LAMMPS | relative difference |")
        print("|---|---|---|---|")
        for k, col in (("xx", 1), ("yy", 2), ("zz", 3), ("xy", 4)):
            mo, so = mean_err([x[col] for x in ours])
            ml, sl = mean_err([x[col] for x in theirs])
            print(f"| {k} | {mo:.5g} ± {so:.2g} | {ml:.5g} ± {sl:.2g} | {(mo - ml) / abs(ml):+.4f} ± "
                  f"{math.hypot(so, sl) / abs(ml):.4f} |")
        print()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "validation/lammps/round4")
