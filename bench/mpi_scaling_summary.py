#!/usr/bin/env python3
"""The tables of docs/scaling.md from the logs of bench/mpi_scaling.sh OUT: per scene, the median
(min-max) particle-steps/s of one process, 1 and 2 MPI ranks and LAMMPS `mpirun -np 2`, the
ratios of medians and the median of the per-repetition ratios, and the 2-rank run's ghost
fraction, exchange time share and bytes per step."""
import glob
import json
import os
import re
import statistics
import sys


def rates(files):
    out = []
    for f in sorted(files):
        with open(f) as fh:
            out.append(json.loads(fh.readline()))
    return out


def lammps_rate(log, n):
    text = open(log).read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", text)
    if not m:
        return None
    return int(m.group(3)) * int(m.group(2)) / float(m.group(1))


def fmt(xs):
    return f"{statistics.median(xs) / 1e6:.2f} ({min(xs) / 1e6:.2f}–{max(xs) / 1e6:.2f})"


def main(out):
    for scene in sorted(os.listdir(out)):
        d = os.path.join(out, scene)
        if not os.path.isdir(d):
            continue
        single = rates(glob.glob(os.path.join(d, "single_rep*.json")))
        np1 = rates(glob.glob(os.path.join(d, "np1_rep*.json")))
        np2 = rates(glob.glob(os.path.join(d, "np2_rep*.json")))
        if not single:
            continue
        n = single[0]["n"]
        lam = [lammps_rate(f, n) for f in sorted(glob.glob(os.path.join(d, "lammps_np2_rep*.log")))]
        lam = [x for x in lam if x]
        r = {k: [x["particle_steps_per_s"] for x in v] for k, v in (("single", single), ("np1", np1), ("np2", np2))}
        print(f"### {scene}: {n:.0f} particles, {single[0]['steps']} timed steps, {len(single)} repetitions\n")
        print("| run | 10⁶ particle-steps/s, median (min–max) |")
        print("|---|---|")
        print(f"| one process (bench_shear, 1 thread) | {fmt(r['single'])} |")
        print(f"| 1 MPI rank (bench_mpi) | {fmt(r['np1'])} |")
        print(f"| 2 MPI ranks | {fmt(r['np2'])} |")
        if lam:
            print(f"| LAMMPS `mpirun -np 2`, newton on | {fmt(lam)} |")
        med = statistics.median
        print()
        print(f"* 2 ranks / one process: {med(r['np2']) / med(r['single']):.2f} (ratio of medians), "
              f"{med([a / b for a, b in zip(r['np2'], r['single'])]):.2f} (median per repetition)")
        print(f"* 1 rank / one process: {med(r['np1']) / med(r['single']):.3f}")
        if lam:
            print(f"* 2 ranks / LAMMPS np 2: {med(r['np2']) / med(lam):.2f} (ratio of medians), "
                  f"{med([a / b for a, b in zip(r['np2'], lam)]):.2f} (median per repetition); "
                  f"one process / LAMMPS np 2: {med(r['single']) / med(lam):.2f}")
        g = np2[0]
        comm = med([x["comm_s"] / x["wall_s"] for x in np2])
        print(f"* 2 ranks: ghost fraction {g['ghost_fraction']:.3f}, time in exchanges {100 * comm:.1f} % of the loop "
              f"(slowest rank, waiting included), {med([x['bytes_per_step'] for x in np2]) / 1e3:.0f} kB per step "
              f"({med([x['bytes_per_step'] for x in np2]) / n:.1f} B per particle), rebuilds {g['rebuilds']}")
        print()


if __name__ == "__main__":
    main(sys.argv[1])
