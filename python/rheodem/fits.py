"""The fit_closures pipeline from Python: ``fit_closures(table)`` is ``fit_closures --csv FILE --json``.

Built from the fits of the extension (``fit_stress_coefficients``, ``fit_polynomial``,
``fit_order_parameter_logistic``, ``chialvo_calibrate``) in the order examples/fit_closures.cpp
calls the library, so the result is the example's JSON object as a dict, number for number.
``table`` is a dict of 1-D arrays, e.g. from ``rheodem.read_csv(path)``.
"""
from collections.abc import Mapping

import numpy as np

from . import _core

_COMPONENTS = ("xx", "yy", "zz", "xy", "xz", "yz")


def stress_tensors(table, prefix):
    """(n, 3, 3) symmetric tensors from the columns ``prefix + xx, yy, zz, xy, xz, yz`` of a table.

    ``stress_tensors(t, "s_")`` is the total stress of op_nu.csv, ``stress_tensors(t, "sf_")`` the
    fluidlike one.
    """
    xx, yy, zz, xy, xz, yz = (np.asarray(_column(table, prefix + c), dtype=np.float64) for c in _COMPONENTS)
    return np.stack([np.stack([xx, xy, xz], -1), np.stack([xy, yy, yz], -1), np.stack([xz, yz, zz], -1)], -2)


def _column(table, name):
    if name not in table:
        raise KeyError(f"the table has no column '{name}'")
    return table[name]


def _floats(a):
    return np.asarray(a, dtype=np.float64).tolist()


def _fit_op(table):
    nu, mu, ks, op = (_floats(_column(table, k)) for k in ("nu", "mu", "kstar", "op"))
    out = {"states": []}
    if nu:
        s, sf = stress_tensors(table, "s_"), stress_tensors(table, "sf_")
        ab = {k: v.tolist() for k, v in _core.fit_stress_coefficients(s, sf).items()}
        abg = {k: v.tolist() for k, v in _core.fit_stress_coefficients(s, sf, with_gamma=True).items()}
        for i in range(len(nu)):
            out["states"].append({
                "nu": nu[i], "mu": mu[i], "kstar": ks[i], "op": op[i],
                "alpha": ab["alpha"][i], "beta": ab["beta"][i], "eps_hat": ab["eps_hat"][i],
                "alpha3": abg["alpha"][i], "beta3": abg["beta"][i], "gamma3": abg["gamma"][i],
                "eps_hat3": abg["eps_hat"][i]})
    if len(nu) >= 4:  # cubic alpha(rho), beta(rho) over all states, rho = the measured op
        for key in ("alpha", "beta"):
            f = _core.fit_polynomial(op, [st[key] for st in out["states"]], 3)
            out[key + "_polynomial"] = {"coefficients": f["coefficients"].tolist(), "relative_error": f["relative_error"]}
    # logistic op(nu) per (mu, kstar), in increasing (mu, kstar), for groups of 3 or more states
    groups = {}
    for i, key in enumerate(zip(mu, ks)):
        groups.setdefault(key, []).append(i)
    out["op_logistic"] = []
    for (m, k) in sorted(groups):
        rows = groups[(m, k)]
        if len(rows) < 3:
            continue
        entry = {"mu": m, "kstar": k}
        try:
            f = _core.fit_order_parameter_logistic([nu[i] for i in rows], [op[i] for i in rows])
            entry.update(rho_max=f["rho_max"], nu_half=f["nu_half"], width=f["width"], rms=f["rms"])
        except _core.Error as e:
            entry["error"] = str(e)
        out["op_logistic"].append(entry)
    return out


def _fit_chialvo(tables, **options):
    if isinstance(tables, Mapping):
        tables = [tables]
    cols = {k: np.concatenate([np.asarray(_column(t, k), dtype=np.float64) for t in tables])
            for k in ("nu", "mu", "kstar", "p", "tau")}
    # a table without an e column counts as e = e_filter, as a CSV without one does in the example
    e_filter = options.get("e_filter", 0.7)
    e = np.concatenate([np.asarray(t["e"], dtype=np.float64) if "e" in t else np.full(len(t["nu"]), e_filter)
                        for t in tables])
    # p_err weights jamming_shift and joint where every table has it, as every file must in the example
    if "p_err" not in options and all("p_err" in t for t in tables):
        options["p_err"] = np.concatenate([np.asarray(t["p_err"], dtype=np.float64) for t in tables])
    return _core.chialvo_calibrate(**cols, e=e, **options)


def fit_closures(table, model="op", **options):
    """The whole fit_closures pipeline; returns the dict of ``fit_closures --json`` for the same data.

    model="op" (default): ``table`` as op_nu.csv (nu, mu, kstar, op, s_xx..s_yz, sf_xx..sf_yz):
      keys states (per-state alpha, beta, eps_hat, alpha3, beta3, gamma3, eps_hat3),
      alpha_polynomial, beta_polynomial (with 4 or more states) and op_logistic.
    model="chialvo": ``table`` a dict or a list of dicts (the files of ``--csv A,B``) with nu, mu,
      kstar, p, tau (and e); ``options`` are chialvo_calibrate's keywords (the example's flags:
      e_filter = --e, nu_min, nu_max, phi_c, mu_c, exponents, mu_exponent, rho_s, d, gdot,
      restitution, jamming_shift, restitution_distance, a_qs, joint, restitution_friction_shift,
      restitution_friction_decay; p_err is taken from the tables when every one has that column).
    """
    if model == "chialvo":
        return _fit_chialvo(table, **options)
    if model != "op":
        raise ValueError(f"model = '{model}': must be 'op' or 'chialvo'")
    if options:
        raise TypeError(f"model 'op' takes no options (got {', '.join(sorted(options))})")
    return _fit_op(table)
