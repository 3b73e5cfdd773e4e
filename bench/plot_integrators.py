#!/usr/bin/python3
"""bench/plot_integrators.py CSV... — table (markdown, stdout) and Pareto plot of the run-time
against error study (bench_integrators output). The cost of every point is the CPU time per
strain unit of the 7³ shear scene run with the same integrator and dt, so all three error
measures share one cost axis.

    bench_integrators > /tmp/int.csv
    /usr/bin/python3 bench/plot_integrators.py /tmp/int.csv docs/figures/integrators_pareto.png
"""
import collections
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = []
for path in sys.argv[1:-1]:
    for line in open(path):
        if line.startswith("#") or line.strip() in ("", "done") or "," not in line:
            continue
        rows.append(line.strip().split(","))
out_png = sys.argv[-1]

rest = collections.defaultdict(dict)    # (integrator, e) -> N -> (err_e, err_tc)
energy = collections.defaultdict(dict)  # integrator -> N -> drift
tang = collections.defaultdict(dict)    # integrator -> N -> (β_t error, stuck-oscillation error)
stress = collections.defaultdict(dict)  # integrator -> N -> (mean, se, cost)
ref = None
for r in rows:
    kind, integ, N = r[0], r[1], float(r[2])
    if kind == "restitution":
        rest[(integ, r[3])][N] = (float(r[4]), float(r[5]))
    elif kind == "energy":
        energy[integ][N] = float(r[4])
    elif kind == "tangential":
        tang[integ][N] = (float(r[4]), float(r[5]))
    elif kind == "stress":
        if r[3] == "reference":
            ref = (float(r[4]), float(r[5]), float(r[6]))
        else:
            stress[integ][N] = (float(r[4]), float(r[5]), float(r[6]))

integrators = ["velocity_verlet", "leapfrog", "gear", "symplectic_euler"]
fractions = sorted({N for d in stress.values() for N in d} | {N for d in energy.values() for N in d})


def cost(integ, N):
    s = stress.get(integ, {}).get(N)
    return s[2] if s else float("nan")


print("| integrator | N = t_c/dt | CPU s / strain | e err (e=0.5) | e err (e=0.7) | t_c err (e=0.7) |"
      " β_t err (stuck) | u_t err (10 periods) | energy drift (1000 t_c) | σ_xy | σ_xy − ref (± SE) |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for integ in integrators:
    for N in fractions:
        e5 = rest.get((integ, "e=0.5"), {}).get(N, (math.nan, math.nan))
        e7 = rest.get((integ, "e=0.7"), {}).get(N, (math.nan, math.nan))
        en = energy.get(integ, {}).get(N, math.nan)
        tg = tang.get(integ, {}).get(N, (math.nan, math.nan))
        s = stress.get(integ, {}).get(N)
        if s and ref:
            d = s[0] - ref[0]
            se = math.hypot(s[1], ref[1])
            st = f"{s[0]:.1f} | {d:+.1f} ± {se:.1f} ({100 * d / abs(ref[0]):+.1f} %)"
        else:
            st = "– | –"
        print(f"| {integ} | {N:g} | {cost(integ, N):.3g} | {e5[0]:.2e} | {e7[0]:.2e} | {e7[1]:.2e} | {tg[0]:.2e} |"
              f" {tg[1]:.2e} | {en:+.2e} | {st} |")
if ref:
    print(f"\nreference: leapfrog, N = 400: σ_xy = {ref[0]:.2f} ± {ref[1]:.2f}, {ref[2]:.3g} CPU s per strain unit")

fig, ax = plt.subplots(1, 4, figsize=(19, 4.6))
marks = {"velocity_verlet": "o-", "leapfrog": "s-", "gear": "^-", "symplectic_euler": "v-"}
for integ in integrators:
    Ns = [N for N in fractions if N in stress.get(integ, {})]
    c = [cost(integ, N) for N in Ns]
    if not Ns:
        continue
    ax[0].loglog(c, [rest[(integ, "e=0.5")][N][0] for N in Ns], marks[integ], label=integ)
    ax[1].loglog(c, [max(abs(energy[integ][N]), 1e-9) for N in Ns], marks[integ], label=integ)
    if integ in tang:
        ax[3].loglog(c, [tang[integ][N][1] for N in Ns], marks[integ], label=integ)
    if ref:
        ax[2].errorbar(c, [100 * abs(stress[integ][N][0] - ref[0]) / abs(ref[0]) for N in Ns],
                       yerr=[100 * math.hypot(stress[integ][N][1], ref[1]) / abs(ref[0]) for N in Ns],
                       fmt=marks[integ], label=integ, capsize=3)
    for N, x in zip(Ns, c):
        ax[0].annotate(f"{N:g}", (x, rest[(integ, 'e=0.5')][N][0]), fontsize=7, alpha=0.6)
ax[2].set_xscale("log")
ax[0].set_title("restitution error |Δe|/e (e = 0.5)")
ax[1].set_title("energy drift |ΔE|/E, elastic gas, 1000 t_c")
ax[2].set_title("|σ_xy − σ_ref| / |σ_ref| [%] (7³, ν = 0.58)")
ax[3].set_title("stuck contact: max |Δu_t|/u_max over 10 periods")
for a in ax:
    a.set_xlabel("CPU seconds per strain unit (7³ shear)")
    a.grid(True, which="both", alpha=0.3)
ax[0].legend(fontsize=8)
fig.suptitle("rheodem: error against cost, dt = t_c/N, N ∈ {10, 20, 50, 100, 200} (labels: N)")
fig.tight_layout()
fig.savefig(out_png, dpi=110)
