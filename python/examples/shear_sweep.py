#!/usr/bin/python3
"""Notebook-style example: a small solid-fraction sweep of homogeneous shear, set next to the closures.

Runs rheodem.homogeneous_shear at a few solid fractions (small box, short runs: a demonstration,
not the validated numbers of docs/validation.md) and plots, against nu,
  (a) the order parameter (cf. docs/validation.md section 1, Figs. 3.7a / 4.5),
  (b) the granular temperature of the DEM against the PTE steady temperature of the KTGF
      (cf. section 2, Table 4.1),
  (c) the shear stress of the DEM against ROP-KT at the measured order parameter (cf. section 4).

    PYTHONPATH=<build>/python /usr/bin/python3 python/examples/shear_sweep.py [--out shear_sweep.png]
"""
import argparse
import time

import numpy as np

import rheodem

# %% Parameters
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="shear_sweep.png", help="figure file (PNG)")
parser.add_argument("--box", type=float, default=5.0, help="box side in diameters")
parser.add_argument("--strain", type=float, default=2.0, help="averaging strain")
parser.add_argument("--warmup", type=float, default=1.0, help="warm-up strain")
args = parser.parse_args()

nus = np.array([0.50, 0.55, 0.58, 0.60, 0.62])
mu_p, e, kstar = 0.5, 0.7, 1e5

# %% DEM: one homogeneous-shear run per state (the same computation as `homogeneous_shear --json`)
t0 = time.time()
runs = []
for nu in nus:
    r = rheodem.homogeneous_shear(nu=float(nu), mu=mu_p, e=e, kstar=kstar, box=args.box, strain=args.strain,
                                  warmup=args.warmup, seed=1)
    runs.append(r)
    print(f"nu = {nu:.2f}: N = {r['n_particles']}, tau = {r['shear_stress']:.4g} +- {r['shear_stress_err']:.2g}, "
          f"T = {r['temperature']:.4g}, OP = {r['order_parameter']:.3f}  ({r['wall_seconds']:.1f} s)")
print(f"DEM sweep: {time.time() - t0:.1f} s")

op = np.array([r["order_parameter"] for r in runs])
op_err = np.array([r["order_parameter_err"] for r in runs])
T_dem = np.array([r["temperature"] for r in runs])
T_err = np.array([r["temperature_err"] for r in runs])
tau_dem = np.array([r["shear_stress"] for r in runs])
tau_err = np.array([r["shear_stress_err"] for r in runs])

# %% Closures, vectorised over the states (gdot = 1 in the shear scaling)
nu_fine = np.linspace(0.45, 0.63, 60)
T_pte = rheodem.pte_steady_temperature(nu_fine, gdot=1.0, e=e)["T"]
rop = rheodem.rop_kt_steady(nus, op, gdot=1.0, e=e)  # ROP-KT at the measured OP
tau_rop = -rop["total"][:, 0, 1]

# %% Figure
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, ax = plt.subplots(1, 3, figsize=(13, 4))
ax[0].errorbar(nus, op, yerr=op_err, fmt="o-", label="DEM")
ax[0].set(xlabel=r"solid fraction $\nu$", ylabel=r"order parameter $\rho$", title=r"OP vs $\nu$")
ax[1].errorbar(nus, T_dem, yerr=T_err, fmt="o", label="DEM")
ax[1].plot(nu_fine, T_pte, "-", label="PTE (KTGF steady)")
ax[1].set(xlabel=r"$\nu$", ylabel=r"$T / (\dot\gamma d)^2$", yscale="log", title="granular temperature")
ax[2].errorbar(nus, tau_dem, yerr=tau_err, fmt="o", label="DEM")
ax[2].plot(nus, tau_rop, "s--", label="ROP-KT at DEM OP")
ax[2].set(xlabel=r"$\nu$", ylabel=r"$\tau d / (m \dot\gamma^2)$", yscale="log", title="shear stress")
for a in ax:
    a.grid(alpha=0.3)
    a.legend()
fig.suptitle(f"homogeneous shear, $\\mu_p$ = {mu_p}, e = {e}, k* = {kstar:g}, box {args.box:g} d "
             f"(demonstration: small box, short runs)")
fig.tight_layout()
fig.savefig(args.out, dpi=120)
print(f"wrote {args.out}; total {time.time() - t0:.1f} s")
