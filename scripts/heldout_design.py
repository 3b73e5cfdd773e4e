#!/usr/bin/env python3
"""The held-out DEM states of the closures' out-of-sample test, fixed before any calibration.

    /usr/bin/python3 scripts/heldout_design.py > validation/heldout/design.csv

No fit may see these states: the closures are calibrated on the training presets of
scripts/reproduce.py (op_nu, op_kstar, models, rop_kt: ν = 0.45–0.62, μ_p = 0.1/0.5/1.0, e = 0.7
or 0.9, k* = 1e4–1e7) and judged here, on other ν, μ_p, e and k*. The design is
  * a Latin hypercube of 36 points (seed 20261215, Python's own Mersenne Twister, so the list is
    the same on every machine): ν uniform in [0.45, 0.63], μ_p log-uniform in [0.05, 1.2],
    e uniform in [0.5, 0.95], k* log-uniform in [1e4, 1e7];
  * the regime edges: ν = φ_c(μ_p) ∓ 0.01 just below and above jamming for μ_p = 0.05, 0.3, 0.8
    (none a training value), e = 0.8, k* = 1e5, with φ_c(μ_p) = φ_c∞ + (φ_c0 − φ_c∞) exp(−μ_p/μ_ref)
    at the constants calibrated on the training states (closure/chialvo_sundaresan.hpp defaults:
    0.6336, 0.5733, 0.3665). These edges move if the calibration changes; the committed CSV is
    what counts.
`scripts/reproduce.py --preset full heldout` runs them (cached and restartable like every study).
"""
import math
import random
import sys

SEED = 20261215
N = 36
RANGES = dict(nu=(0.45, 0.63, "lin"), mu=(0.05, 1.2, "log"), e=(0.5, 0.95, "lin"), kstar=(1e4, 1e7, "log"))
PHI_C0, PHI_CINF, MU_REF = 0.6336, 0.5733, 0.3665


def latin_hypercube(n, rng):
    """One stratum per point and axis, each axis's strata shuffled independently."""
    cols = {}
    for name, (lo, hi, scale) in RANGES.items():
        strata = list(range(n))
        rng.shuffle(strata)
        vals = []
        for s in strata:
            u = (s + rng.random()) / n
            vals.append(lo + u * (hi - lo) if scale == "lin" else math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo))))
        cols[name] = vals
    return [{k: cols[k][i] for k in RANGES} for i in range(n)]


def main():
    rng = random.Random(SEED)
    rows = [dict(kind="lhs", **p) for p in latin_hypercube(N, rng)]
    for mu in (0.05, 0.3, 0.8):
        phi_c = PHI_CINF + (PHI_C0 - PHI_CINF) * math.exp(-mu / MU_REF)
        for dnu, kind in ((-0.01, "below_phi_c"), (+0.01, "above_phi_c")):
            rows.append(dict(kind=kind, nu=phi_c + dnu, mu=mu, e=0.8, kstar=1e5))
    w = sys.stdout
    w.write("id,kind,nu,mu,e,kstar\n")
    for i, r in enumerate(rows):
        # rounded to the precision a command line carries: the CSV is the design, exactly
        w.write(f"{i},{r['kind']},{r['nu']:.4f},{r['mu']:.4f},{r['e']:.4f},{r['kstar']:.4g}\n")


if __name__ == "__main__":
    main()
