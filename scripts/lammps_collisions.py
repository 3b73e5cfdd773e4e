#!/usr/bin/env python3
"""Binary collisions side by side: rheodem's binary_collision and LAMMPS pair granular.

    /usr/bin/python3 scripts/lammps_collisions.py BINARY LMP OUTDIR

For each case, runs BINARY (examples/binary_collision) with --json, writes a LAMMPS input that
sets up the same two spheres (same d, m, initial gap, velocities and dt; the set-up of
include/rheodem/scenes/binary_collision.hpp), runs LMP on it with a per-step dump, measures the
same quantities from the dump the way the scene measures them, and prints the table
(case, quantity, rheodem, LAMMPS, relative difference). OUTDIR keeps the LAMMPS inputs and logs,
rheodem's JSON, results.json and table.md (the per-step dumps stay in a temporary folder).
Standard library only. The correspondence of the parameters is in docs/validation.md, §8.
"""
import json
import math
import os
import subprocess
import sys
import shutil
import tempfile

binary, lmp, outdir = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(outdir, exist_ok=True)
work = tempfile.mkdtemp(prefix="lammps_collisions.")

D, M = 1.0, 1.0                 # rheodem's defaults: diameter and mass of each sphere
A, MEFF, RSTAR = 0.5 * D, 0.5 * M, 0.25 * D
RHO = M / (math.pi * D ** 3 / 6)  # LAMMPS density giving mass M
KN = 2e5                        # binary_collision's default k_n (also JKR's k_t = 2/7 k_n)
YOUNGS, POISSON = 2e6, 0.3      # binary_collision's defaults
ESTAR = 1.0 / (2 * (1 - POISSON ** 2) / YOUNGS)
GSTAR = 1.0 / (2 * 2 * (2 - POISSON) * (1 + POISSON) / YOUNGS)


def tsuji_alpha(cor):
    """LAMMPS' damping tsuji: the coefficient it derives from the restitution it is given."""
    return (1.2728 - 4.2783 * cor + 11.087 * cor ** 2 - 22.348 * cor ** 3 + 27.467 * cor ** 4
            - 18.022 * cor ** 5 + 4.8218 * cor ** 6)


def rheodem_alpha(e):
    """rheodem's Hertz-Mindlin damping 2 sqrt(5/6) |beta| sqrt(S_n m*), S_n = 2 E* a, written as
    LAMMPS' alpha sqrt(m* (4/3) E* a): alpha = 2 sqrt(5/6) |beta| sqrt(3/2) = sqrt(5) |beta|."""
    le = math.log(e)
    return math.sqrt(5) * abs(le / math.sqrt(le * le + math.pi ** 2))


def cor_for_alpha(alpha):
    """The restitution to give LAMMPS' tsuji so that its alpha is `alpha` (bisection; the
    polynomial falls monotonically on (0, 1])."""
    lo, hi = 1e-6, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        (lo, hi) = (mid, hi) if tsuji_alpha(mid) > alpha else (lo, mid)
    return 0.5 * (lo + hi)


def gamma_n_linear(e, kn=KN, meff=MEFF):
    w0, le = math.sqrt(kn / meff), math.log(e)
    return 2 * w0 * (-le) / math.sqrt(math.pi ** 2 + le * le)


def jkr_lammps_pulloff_overlap(w):
    """LAMMPS' JKR ends a formed contact at this (negative) overlap: the overlap at the contact
    radius of the largest tensile force, a = (9 pi coh R*^2 / (4 E*))^{1/3}, coh = w/2."""
    coh = 0.5 * w
    a = (9 * math.pi * coh * RSTAR ** 2 / (4 * ESTAR)) ** (1 / 3)
    return a * a / RSTAR - 2 * math.sqrt(math.pi * coh * a / ESTAR)


def jkr_rheodem_range(w):
    """rheodem's JKR range delta_c = (3/4)(pi^2 w^2 R*/E*^2)^{1/3} (include/rheodem/contact/jkr.hpp)."""
    return 0.75 * (math.pi ** 2 * w ** 2 * RSTAR / ESTAR ** 2) ** (1 / 3)


# ---- the cases: (name, rheodem flags, [(lammps variant, pair lines, reach beyond d)]) ----
def linear_variants(e, mu, rolling=None):
    gn, kt = gamma_n_linear(e), 2.0 / 7.0 * KN
    out = []
    if rolling is None:
        out.append(("gran/hooke/history",
                    f"pair_style gran/hooke/history {KN:.17g} {kt:.17g} {gn:.17g} 0 {mu:.17g} 0\npair_coeff * *", 0.0))
    roll = "" if rolling is None else " rolling sds {:.17g} {:.17g} {:.17g}".format(*rolling)
    out.append(("granular hooke",
                f"pair_style granular\npair_coeff * * hooke {KN:.17g} {gn:.17g} damping mass_velocity "
                f"tangential linear_history {kt:.17g} 0 {mu:.17g}{roll}", 0.0))
    return out


def hm_variants(e, mu):
    xt = math.sqrt(4 * GSTAR / ESTAR)  # tangential/normal damping ratio sqrt(S_t/S_n)
    cor_eq = cor_for_alpha(rheodem_alpha(e))
    line = ("pair_style granular\npair_coeff * * hertz/material {E:.17g} {c:.17g} {nu:.17g} damping tsuji "
            "tangential mindlin_rescale NULL {xt:.17g} {mu:.17g}")
    return [(f"tsuji, e = {e:g} as given", line.format(E=YOUNGS, c=e, nu=POISSON, xt=xt, mu=mu), 0.0),
            (f"tsuji, e_in = {cor_eq:.5f} (same damping)", line.format(E=YOUNGS, c=cor_eq, nu=POISSON, xt=xt, mu=mu), 0.0)]


def jkr_variants(w, gamma_n, mu=0.5):
    kt = 2.0 / 7.0 * KN
    return [("granular jkr", f"pair_style granular\npair_coeff * * jkr {YOUNGS:.17g} {gamma_n:.17g} {POISSON:.17g} "
             f"{0.5 * w:.17g} damping mass_velocity tangential linear_history {kt:.17g} 0 {mu:.17g}",
             -jkr_lammps_pulloff_overlap(w))]


cases = [
    ("linear head-on", ["--contact", "linear"], 0.0, linear_variants(0.7, 0.5)),
    ("linear vt=1 mu=0.5", ["--contact", "linear", "--vt", "1", "--mu", "0.5"], 1.0, linear_variants(0.7, 0.5)),
    ("linear vt=5 mu=0.1", ["--contact", "linear", "--vt", "5", "--mu", "0.1"], 5.0, linear_variants(0.7, 0.1)),
    ("hertz-mindlin head-on", ["--contact", "hertz-mindlin"], 0.0, hm_variants(0.7, 0.5)),
    ("hertz-mindlin vt=1 mu=0.5", ["--contact", "hertz-mindlin", "--vt", "1", "--mu", "0.5"], 1.0, hm_variants(0.7, 0.5)),
    ("hertz-mindlin vt=5 mu=0.1", ["--contact", "hertz-mindlin", "--vt", "5", "--mu", "0.1"], 5.0, hm_variants(0.7, 0.1)),
    ("jkr w=10", ["--contact", "jkr", "--adhesion", "10"], 0.0, jkr_variants(10, 0)),
    ("jkr w=100", ["--contact", "jkr", "--adhesion", "100"], 0.0, jkr_variants(100, 0)),
    ("jkr w=30 gamma_n=20", ["--contact", "jkr", "--adhesion", "30", "--gamma-n", "20"], 0.0, jkr_variants(30, 20)),
    ("rolling vt=1 mu=0.5", ["--contact", "rolling", "--vt", "1", "--mu", "0.5"], 1.0,
     linear_variants(0.7, 0.5, rolling=(0.1 * KN, 0.0, 0.05))),
]


def slug(s):
    return "".join(c if c.isalnum() else "_" for c in s).strip("_").replace("__", "_")


def lammps_input(pair, dt, vn, vt, steps, dump):
    gap0 = 0.25 * D + 0.37 * dt * vn
    t_touch = gap0 / vn
    x0, y0 = 0.5 * (D + gap0), 0.5 * vt * t_touch
    return f"""# generated by scripts/lammps_collisions.py: the set-up of scenes/binary_collision.hpp
units lj
atom_style sphere
dimension 3
boundary f f f
newton off
comm_modify vel yes
atom_modify map array
region box block {-4 * D} {4 * D} {-4 * D} {4 * D} {-2 * D} {2 * D} units box
create_box 1 box
create_atoms 1 single {-x0:.17g} {-y0:.17g} 0 units box
create_atoms 1 single {x0:.17g} {y0:.17g} 0 units box
set atom * diameter {D:.17g}
set atom * density {RHO:.17g}
set atom 1 vx {0.5 * vn:.17g} vy {0.5 * vt:.17g} vz 0
set atom 2 vx {-0.5 * vn:.17g} vy {-0.5 * vt:.17g} vz 0
{pair}
neighbor 0.1 bin
neigh_modify delay 0 every 1 check yes
timestep {dt:.17g}
fix integrate all nve/sphere
dump d all custom 1 {dump} id x y z vx vy vz omegax omegay omegaz fx fy fz mass
dump_modify d sort id format float %.17g
thermo_style custom step ke
thermo {steps}
run {steps}
"""


def read_dump(path):
    frames, lines = [], open(path).read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            atoms = [[float(x) for x in lines[i + 9 + k].split()] for k in range(2)]
            frames.append((step, atoms))
            i += 11
        else:
            i += 1
    return frames


def measure(frames, dt, vn, vt, reach):
    """binary_collision's measurement, on the dump (atom 1 = rheodem's sphere 0)."""
    gap0 = 0.25 * D + 0.37 * dt * vn
    t_touch = gap0 / vn
    touched, tensile = False, 0.0
    sub = lambda p, q: [p[k] - q[k] for k in range(3)]
    dot = lambda p, q: sum(p[k] * q[k] for k in range(3))
    cross = lambda p, q: [p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]]
    for idx, (step, (a0, a1)) in enumerate(frames):
        if step == 0:
            mass = a0[13]
            continue
        r = sub(a0[1:4], a1[1:4])
        dist = math.sqrt(dot(r, r))
        if dist < D:
            touched = True
        if touched:
            tensile = max(tensile, -dot(a0[10:13], r) / dist)
        if touched and dist > reach:
            step2, (b0, b1) = frames[idx + 1]
            r2 = sub(b0[1:4], b1[1:4])
            d2 = math.sqrt(dot(r2, r2))
            n = [x / d2 for x in r2]
            v = sub(b0[4:7], b1[4:7])
            w = [A * (b0[7 + k] + b1[7 + k]) for k in range(3)]
            vn_after = dot(v, n)
            res = {"restitution": vn_after / vn,
                   "contact_time": (step2 * dt - (d2 - reach) / vn_after) - t_touch,
                   "steps": step2, "mass": mass}
            if vt > 0:
                vta = [v[k] - vn_after * n[k] - cross(w, n)[k] for k in range(3)]
                t = [0 - n[1] * n[0], 1 - n[1] * n[1], 0 - n[1] * n[2]]
                tn = math.sqrt(dot(t, t))
                res["tangential_restitution"] = -dot(vta, [x / tn for x in t]) / vt
            res["pull_off_force"] = tensile
            return res
    raise RuntimeError("LAMMPS: the spheres did not separate within the run")


results, rows = [], []
for name, flags, vt, variants in cases:
    cs = slug(name)
    rj = json.loads(subprocess.run([binary, *flags, "--json"], check=True, capture_output=True, text=True).stdout)
    with open(os.path.join(outdir, f"rheodem.{cs}.json"), "w") as f:
        json.dump({"command": "binary_collision " + " ".join(flags) + " --json", "result": rj}, f, indent=1)
    dt, vn = rj["dt"], 1.0
    steps = int(1.5 * rj["steps"]) + 200
    entry = {"case": name, "rheodem_flags": flags, "rheodem": rj, "lammps": []}
    for vname, pair, beyond in variants:
        vs = slug(vname)[:24]
        inp = os.path.abspath(os.path.join(outdir, f"in.{cs}.{vs}.lmp"))
        open(inp, "w").write(lammps_input(pair, dt, vn, vt, steps, f"{cs}.{vs}.dump"))
        log = os.path.abspath(os.path.join(outdir, f"log.{cs}.{vs}.lammps"))
        # run in the temporary folder: the per-step dump (not kept) is written there
        subprocess.run([lmp, "-nocite", "-screen", "none", "-log", log, "-in", inp], check=True, cwd=work)
        dump = os.path.join(work, f"{cs}.{vs}.dump")
        lm = measure(read_dump(dump), dt, vn, vt, D + beyond)
        entry["lammps"].append({"variant": vname, "pair": pair, "reach": D + beyond, "result": lm})
        quantities = ["restitution", "contact_time"]
        if vt > 0:
            quantities.append("tangential_restitution")
        if "jkr" in flags:
            quantities.append("pull_off_force")
        for q in quantities:
            a, b = rj[q], lm[q]
            rows.append((name, vname, q, a, b, (a - b) / abs(b) if b != 0 else float("nan")))
    results.append(entry)

json.dump({"lammps": subprocess.run([lmp, "-h"], capture_output=True, text=True).stdout.split("\n")[1].strip(),
           "cases": results}, open(os.path.join(outdir, "results.json"), "w"), indent=1)
head = "| case | LAMMPS variant | quantity | rheodem | LAMMPS | rel. diff |\n|---|---|---|---|---|---|\n"
body = "".join(f"| {c} | {v} | {q} | {a:.6g} | {b:.6g} | {r:+.2e} |\n" for c, v, q, a, b, r in rows)
open(os.path.join(outdir, "table.md"), "w").write(head + body)
print(head + body, end="")
shutil.rmtree(work)
