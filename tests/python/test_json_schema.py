"""The examples' --json output against its documented schema (docs/output.md, "JSON output of the
examples"): the tables there are parsed, the programs run on tiny scenes with each option that adds
keys, and every printed key must be documented, every key documented as "always" must be printed,
and every value must have the documented type. The docs cannot drift from the programs."""
import json
import math
import os
import pathlib
import re
import subprocess

import pytest

from conftest import example

DOC = pathlib.Path(__file__).resolve().parents[2] / "docs" / "output.md"
STRESS_KEYS = {"xx", "yy", "zz", "xy", "xz", "yz"}


def schema():
    """{program: {key: (type, when)}} from the tables of docs/output.md."""
    text = DOC.read_text()
    out, current = {}, None
    for line in text.splitlines():
        m = re.match(r"^### `(\w+) --json`", line)
        if m:
            current = out.setdefault(m.group(1), {})
            continue
        if line.startswith("## ") or line.startswith("### "):
            current = None
            continue
        m = re.match(r"^\| `(\w+)` \| ([^|]+?) \| ([^|]+?) \|", line.replace("\\|", "/"))
        if current is not None and m:
            current[m.group(1)] = (m.group(2).strip(), m.group(3).strip())
    return out


def type_ok(kind, v):
    number = isinstance(v, (int, float)) and not isinstance(v, bool)
    if kind == "integer":
        return isinstance(v, int) and not isinstance(v, bool)
    if kind == "number":
        return number
    if kind == "number/null":
        return number or v is None
    if kind == "string":
        return isinstance(v, str)
    if kind == "stress":
        return isinstance(v, dict) and set(v) == STRESS_KEYS and all(
            isinstance(x, (int, float)) or x is None for x in v.values())
    if kind == "boolean":
        return isinstance(v, bool)
    if kind == "object":
        return isinstance(v, dict)
    if kind == "array":
        return isinstance(v, list)
    raise AssertionError(f"docs/output.md: unknown type '{kind}'")


CLOSURE_MODELS = ["rop-kt", "rop-fsm", "ktgf", "fsm", "losert", "mu-i", "jop-kt", "chialvo"]
RUNS = {
    "binary_collision": [[], ["--vt", "1"], ["--contact", "jkr", "--adhesion", "10"],
                         ["--contact", "rolling", "--spin", "3"], ["--contact", "hertz-mindlin", "--vt", "1"]],
    "homogeneous_shear": [[], ["--pressure", "50"], ["--oscillate", "0.1:6"]],
    "couette_slice": [[], ["--closed", "--nu0", "0.58"]],
    "closure_table": [["--model", m, *(["--pressure", "20"] if m == "mu-i" else [])] for m in CLOSURE_MODELS]
                     + [["--model", "default", "--kstar", "1e6"],
                        ["--model", "ktgf", "--temperature", "0.3", "--convention", "gdot2"],
                        ["--model", "rop-kt", "--op", "0.4", "--alpha-visc", "0.6"],
                        ["--model", "rop-kt", "--op", "closure", "--kstar", "1e6"],
                        ["--model", "chialvo", "--e", "0.9", "--phi-c-slope", "0.0167", "--restitution-exponent", "0.49",
                         "--restitution-mu-ref", "2.4"]],
    # {name}: the CSV files written by csv_inputs()
    "fit_closures": [["--csv", "{op_nu}"], ["--csv", "{op_nu_3}"],
                     ["--model", "chialvo", "--csv", "{chialvo}"],
                     ["--model", "chialvo", "--csv", "{chialvo},{chialvo}", "--exponents", "--mu-exponent"],
                     ["--model", "mu-i", "--csv", "{mu_i}"],
                     ["--model", "chialvo", "--csv", "{chialvo_e}", "--restitution"],
                     ["--model", "chialvo", "--csv", "{chialvo_e}", "--jamming-shift"],
                     ["--model", "chialvo", "--csv", "{chialvo_e}", "--joint"],
                     ["--model", "op-closure", "--csv", "{op_closure}"],
                     ["--model", "op-closure", "--csv", "{op_closure}", "--unweighted"]],
}
TINY = {
    "binary_collision": [],
    "homogeneous_shear": ["--box", "4", "--strain", "0.2", "--warmup", "0.1"],
    "couette_slice": ["--box", "5", "--warmup", "0.05", "--time", "0.1"],
    "closure_table": ["--nu", "0.58", "--mu", "0.3"],
    "fit_closures": [],
}
TENSOR = ["xx", "yy", "zz", "xy", "xz", "yz"]


def csv_inputs(examples_dir, tmp_path):
    """Small synthetic CSVs for fit_closures, as {placeholder: path}.

    op_nu: 8 states (two frictions x four nu, k* = 1e5) with an anisotropic total stress, a
    fluidlike part alpha sigma0 I + beta sigma0 b (plus a little noise) and a logistic OP(nu): every
    per-state fit, both polynomials and two logistic fits. op_nu_3: its first 3 states (no polynomials).
    chialvo: 16 states (two frictions x four nu, two k*, across the jamming point) with p and tau
    the Chialvo closure's own (closure_table --model chialvo) times 1 +- 5 %, so the fit has work.
    """
    rows = []
    for mu in (0.1, 0.5):
        for nu in (0.50, 0.53, 0.56, 0.59):
            op = 0.8 / (1 + math.exp(-(nu - 0.55) / 0.02))
            p = 10 * nu**3
            total = [1.05 * p, 0.97 * p, 0.98 * p, -0.4 * p, 0.01 * p, 0.0]
            alpha, beta = 0.9 - 0.8 * op, 1 - op
            fluid = [alpha * p + beta * (x - p) if k < 3 else beta * x for k, x in enumerate(total)]
            fluid[0] += 0.01 * p
            rows.append([nu, mu, 1e5, op, *total, *fluid])
    header = ",".join(["nu", "mu", "kstar", "op"] + ["s_" + c for c in TENSOR] + ["sf_" + c for c in TENSOR])
    files = {"op_nu": rows, "op_nu_3": rows[:3]}
    ct = example(examples_dir, "closure_table")
    ch = []
    for mu in (0.1, 0.5):
        for nu in (0.45, 0.55, 0.60, 0.64):
            for kstar in (1e3, 1e5):
                p = subprocess.run([str(ct), "--model", "chialvo", "--nu", str(nu), "--mu", str(mu),
                                    "--kstar", str(kstar), "--json"], capture_output=True, text=True, timeout=30)
                assert p.returncode == 0, p.stderr
                out = json.loads(p.stdout)
                f = 1 + 0.05 * math.sin(len(ch))
                ch.append([nu, mu, kstar, out["pressure"] * f, out["shear_stress"] / f])
    paths = {}
    for name, data in files.items():
        paths[name] = tmp_path / f"{name}.csv"
        paths[name].write_text(header + "\n" + "".join(",".join(repr(v) for v in r) + "\n" for r in data))
    # chialvo_e: the chialvo states (at e = 0.7) and inertial ones at e = 0.5 and 0.9, with an e
    # column and a p_err (2 %) that weights --jamming-shift; made with a friction fade of the
    # restitution factor that two frictions determine (mu_e = 0.5) and no phi_c shift, so that
    # --restitution has a finite optimum (the defaults' mu_e = 8 is no fade at mu_p <= 0.5)
    che = [r + [0.7, 0.02 * r[3]] for r in ch]
    for e in (0.5, 0.9):
        for mu in (0.1, 0.5):
            for nu in (0.45, 0.50, 0.55):
                p = subprocess.run([str(ct), "--model", "chialvo", "--nu", str(nu), "--mu", str(mu), "--e", str(e),
                                    "--kstar", "1e5", "--restitution-mu-ref", "0.5", "--phi-c-slope", "0", "--json"],
                                   capture_output=True, text=True, timeout=30)
                out = json.loads(p.stdout)
                f = 1 + 0.05 * math.cos(len(che))
                che.append([nu, mu, 1e5, out["pressure"] * f, out["shear_stress"] / f, e, 0.02 * out["pressure"] * f])
    paths["chialvo_e"] = tmp_path / "chialvo_e.csv"
    paths["chialvo_e"].write_text("nu,mu,kstar,p,tau,e,p_err\n" + "".join(",".join(repr(v) for v in r) + "\n" for r in che))
    paths["chialvo"] = tmp_path / "chialvo.csv"
    paths["chialvo"].write_text("nu,mu,kstar,p,tau\n" + "".join(",".join(repr(v) for v in r) + "\n" for r in ch))
    # mu_i: mu(I) and phi(I) of two frictions, 5 and 3 samples (the second too few for mu(I): its error key)
    mi = []
    for mu, n in ((0.1, 5), (0.5, 3)):
        for k in range(n):
            I = 0.02 * 2 ** k
            m = 0.3 + 0.4 * I / (0.3 + I) * (1 + 0.01 * math.sin(k))
            mi.append([mu, I, m, 0.6 - 0.3 * I + 0.001 * math.cos(k), 0.01 * m, 0.001])
    paths["mu_i"] = tmp_path / "mu_i.csv"
    paths["mu_i"].write_text("mu,I,mu_eff,phi,mu_eff_err,phi_err\n" + "".join(",".join(repr(v) for v in r) + "\n" for r in mi))
    # op_closure: committed training CSVs (three k*, three e), for fit_closures --model op-closure
    medium = DOC.parents[1] / "validation" / "medium"
    out = {k: str(v) for k, v in paths.items()}
    out["op_closure"] = ",".join(str(medium / f) for f in ("op_nu.csv", "op_kstar.csv", "op_e.csv"))
    return out


def test_every_program_has_a_table():
    s = schema()
    for prog in RUNS:
        assert prog in s and len(s[prog]) > 5, f"docs/output.md has no schema table for {prog}"


@pytest.mark.parametrize("prog", sorted(RUNS))
def test_output_matches_the_documented_schema(examples_dir, tmp_path, prog):
    table = schema()[prog]
    exe = example(examples_dir, prog)
    inputs = csv_inputs(examples_dir, tmp_path) if prog == "fit_closures" else {}
    seen = set()
    runs = [([], extra) for extra in RUNS[prog]]
    # Keys printed only by a run over MPI ranks ("mpi"): in an MPI build (RHEODEM_MPIRUN, set by
    # CMake) the two shear examples run on 2 ranks too; without MPI they cannot appear.
    mpirun = os.environ.get("RHEODEM_MPIRUN")
    mpi_only = {k for k, (_, when) in table.items() if "MPI ranks" in when}
    if prog in ("homogeneous_shear", "couette_slice") and mpirun:
        runs.append(([mpirun, "--oversubscribe", "-np", "2"], []))
    elif not mpirun:
        table = {k: v for k, v in table.items() if k not in mpi_only}
    for launcher, extra in runs:
        cmd = [*launcher, str(exe), *TINY[prog], *(a.format(**inputs) for a in extra), "--json"]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        assert p.returncode == 0, f"{' '.join(cmd)}: {p.stderr[-300:]}"
        out = json.loads(p.stdout)
        undocumented = [k for k in out if k not in table]
        assert not undocumented, f"{' '.join(cmd)} prints keys docs/output.md does not list: {undocumented}"
        for key, (kind, when) in table.items():
            if when == "always":
                assert key in out, f"{' '.join(cmd)}: '{key}' is documented as always present"
        for key, v in out.items():
            assert type_ok(table[key][0], v), f"{' '.join(cmd)}: '{key}' = {v!r} is not of type {table[key][0]}"
        seen.update(out)
    # every documented key appears in at least one of the runs: the runs cover the options
    assert set(table) <= seen, f"documented but never printed by these runs: {sorted(set(table) - seen)}"


def test_closure_table_default_model_is_chialvo(examples_dir):
    # --model default is the closure docs/validation.md section 9 names as the best on the held-out
    # states (today Chialvo-Sun-Sundaresan): the same numbers, flagged "default"
    exe = example(examples_dir, "closure_table")
    args = ["--nu", "0.6", "--mu", "0.2", "--kstar", "3e5", "--json"]
    d = json.loads(subprocess.run([str(exe), "--model", "default", *args], check=True, capture_output=True, text=True).stdout)
    c = json.loads(subprocess.run([str(exe), "--model", "chialvo", *args], check=True, capture_output=True, text=True).stdout)
    assert d.pop("default") is True
    assert d == c


def test_closure_table_op_closure_is_rop_with_the_closures_rho(examples_dir):
    # --op closure: the same stress as --op RHO with RHO the closure's (printed to 17 digits), and
    # "op_source" only then; without --op the ROP models keep rho = 0
    exe = example(examples_dir, "closure_table")
    for model, nu in (("rop-kt", "0.55"), ("rop-fsm", "0.58")):
        base = [str(exe), "--model", model, "--nu", nu, "--mu", "0.5", "--kstar", "3e5", "--e", "0.8", "--json"]
        got = json.loads(subprocess.run(base + ["--op", "closure"], capture_output=True, text=True, timeout=30).stdout)
        assert got["op_source"] == "closure" and 0 < got["op"] < 1
        want = json.loads(subprocess.run(base + ["--op", repr(got["op"])], capture_output=True, text=True,
                                         timeout=30).stdout)
        assert "op_source" not in want
        assert {k: v for k, v in got.items() if k != "op_source"} == want
    plain = json.loads(subprocess.run([str(exe), "--model", "rop-kt", "--nu", "0.55", "--json"], capture_output=True,
                                      text=True, timeout=30).stdout)
    assert plain["op"] == 0 and "op_source" not in plain
