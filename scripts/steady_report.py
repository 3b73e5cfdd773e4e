#!/usr/bin/python3
"""Steady-state report of the cached homogeneous-shear runs of docs/validation.md.

    /usr/bin/python3 scripts/steady_report.py [--all] validation/<preset> [validation/<preset> ...]

Reads every homogeneous-shear JSON cached by scripts/reproduce.py under
validation/<preset>/runs/*/ (the Couette caches have no "steady_state" object and are skipped),
and also any homogeneous-shear JSON lying directly in validation/<preset>/ (reruns such as
steady_check_*.json, listed separately). A state that several studies share (the same file name
in op_nu/, pte/, rop_kt/, ...) is one run and is counted once; the studies are listed with it.

Each JSON's "steady_state" object holds, for shear_stress, pressure, temperature and
enduring_contacts, the means m1, m2 of the two halves of the averaged window and
z = |m2 - m1| / SE, SE = sqrt(2) x the blocking error of the linearly detrended second half
(measure::steady_state, docs/measurements.md; steady when z < 3).
Prints one line per state (ν, μ_p, e, k*, box; the four z's; '*' marks |z| >= 3), or with the
default only the states with some |z| >= 3, then a summary per preset and per study.
Standard library only.
"""
import glob
import json
import os
import sys

QUANTITIES = [("tau", "shear_stress"), ("p", "pressure"), ("T", "temperature"), ("enduring", "enduring_contacts")]
THRESHOLD = 3.0


def load_states(preset):
    """{file name: (json, [studies])} for the homogeneous-shear runs of one preset."""
    states = {}
    for path in sorted(glob.glob(os.path.join(preset, "runs", "*", "*.json"))):
        with open(path) as f:
            d = json.load(f)
        if "steady_state" not in d:
            continue  # Couette slice caches
        name = os.path.basename(path)
        study = os.path.basename(os.path.dirname(path))
        if name in states:
            states[name][1].append(study)
        else:
            states[name] = (d, [study])
    extra = {}
    for path in sorted(glob.glob(os.path.join(preset, "*.json"))):
        with open(path) as f:
            d = json.load(f)
        if isinstance(d, dict) and "steady_state" in d:
            extra[os.path.basename(path)] = (d, [os.path.basename(path)])
    return states, extra


def zs(d):
    return [d["steady_state"][key]["z"] for _, key in QUANTITIES]


def unsteady(d):
    return any(abs(z) >= THRESHOLD for z in zs(d))


def line(d, studies):
    cells = []
    for z in zs(d):
        cells.append(f"{z:6.2f}{'*' if abs(z) >= THRESHOLD else ' '}")
    state = (f"nu={d['nu']:<5g} mu_p={d['mu']:<4g} e={d['e']:<3g} kstar={d['kstar']:<8g} box={d['box']:<3g}"
             f" strain={d['warmup']:g}+{d['strain']:g}")
    return f"{state}  " + " ".join(cells) + "  " + ",".join(sorted(studies))


def report(preset, show_all):
    states, extra = load_states(preset)
    print(f"== {preset}: {len(states)} distinct homogeneous-shear states")
    print(f"{'state':<70}  " + " ".join(f"{'z(' + q + ')':>7}" for q, _ in QUANTITIES) + "  studies")
    for _, (d, studies) in sorted(states.items(), key=lambda kv: (kv[1][0]["mu"], kv[1][0]["nu"], kv[1][0]["kstar"], kv[1][0]["e"])):
        if show_all or unsteady(d):
            print(line(d, studies))
    n_bad = sum(unsteady(d) for d, _ in states.values())
    print(f"all four |z| < {THRESHOLD:g}: {len(states) - n_bad} of {len(states)} states")
    for q, key in QUANTITIES:
        n = sum(abs(d["steady_state"][key]["z"]) >= THRESHOLD for d, _ in states.values())
        print(f"  |z({q})| >= {THRESHOLD:g}: {n}")
    studies = sorted({s for _, ss in states.values() for s in ss})
    for study in studies:
        sel = [d for d, ss in states.values() if study in ss]
        n_bad = sum(unsteady(d) for d in sel)
        print(f"  study {study}: {len(sel) - n_bad} of {len(sel)} steady by all four z")
    for name, (d, _) in extra.items():
        print(f"  rerun {name}: " + line(d, []).rstrip())
    print()


def main(argv):
    show_all = "--all" in argv
    presets = [a for a in argv if a != "--all"]
    if not presets or any(a.startswith("-") for a in presets):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    for preset in presets:
        if not os.path.isdir(os.path.join(preset, "runs")):
            print(f"steady_report.py: {preset}/runs is not a directory", file=sys.stderr)
            return 2
        report(preset, show_all)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
