"""The scenes: physics of binary_collision, and both scenes against the example programs' --json."""
import json
import subprocess

import pytest

import rheodem
from conftest import example

INTEGRATORS = ["velocity_verlet", "leapfrog", "gear", "symplectic_euler"]
WALL_CLOCK = {"wall_seconds", "particle_steps_per_second"}


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_linear_restitution_and_contact_time(integrator):
    # tests/contact/binary_collision_test.cpp: within 0.5 % at dt = t_c/50 for e >= 0.6
    for e in (0.7, 0.9):
        r = rheodem.binary_collision(integrator=integrator, e=e)
        assert r["restitution_analytic"] == e
        assert abs(r["restitution"] / e - 1) < 0.005
        assert abs(r["contact_time"] / r["contact_time_analytic"] - 1) < 0.005


def test_hertz_restitution():
    # tests/contact/binary_collision_test.cpp: Hertz at dt = t_c/100 within 0.5 %
    r = rheodem.binary_collision(contact="hertz", e=0.7, dt_fraction=100)
    assert r["restitution"] == pytest.approx(0.7, rel=5e-3)
    assert r["contact_time"] == pytest.approx(r["contact_time_analytic"], rel=5e-3)


def test_oblique_sliding_tangential_restitution():
    # gross sliding (small mu): beta_t = -1 + 7/2 mu (1 + e) vn/vt (Walton); the analytic value is reported
    r = rheodem.binary_collision(vt=2.0, mu=0.1, e=0.7)
    assert r["tangential_restitution_analytic"] == pytest.approx(-1 + 3.5 * 0.1 * 1.7 / 2.0, rel=1e-12)
    assert r["tangential_restitution"] == pytest.approx(r["tangential_restitution_analytic"], abs=0.02)


def run_json(program, *flags):
    out = subprocess.run([str(program), *flags, "--json"], check=True, capture_output=True, text=True, timeout=120)
    return json.loads(out.stdout)


CASES = [("linear", i, []) for i in INTEGRATORS] + [("hertz", i, []) for i in INTEGRATORS] + [
    ("linear", "velocity_verlet", ["--vt", "0.5", "--mu", "0.3"]),
    ("hertz", "gear", ["--e", "0.9", "--kn", "1e5", "--dt-fraction", "80", "--vn", "2"]),
]


@pytest.mark.parametrize("contact,integrator,flags", CASES)
def test_binary_collision_matches_the_example(examples_dir, contact, integrator, flags):
    prog = example(examples_dir, "binary_collision")
    want = run_json(prog, "--contact", contact, "--integrator", integrator, *flags)
    kw = {f[2:].replace("-", "_"): float(v) for f, v in zip(flags[::2], flags[1::2])}
    got = rheodem.binary_collision(contact=contact, integrator=integrator, **kw)
    assert got == want  # same keys, same values to the last digit


SHEAR = dict(nu=0.5, mu=0.5, e=0.7, kstar=1e4, box=3.5, strain=0.6, warmup=0.2, seed=3, sample_every=5)


def shear_flags(p):
    flags = []
    for k, v in p.items():
        flags += ["--" + k.replace("_", "-"), str(v)]
    return flags


@pytest.mark.parametrize("extra,flags", [
    ({}, []),
    ({"integrator": "leapfrog", "slabs": 2}, ["--integrator", "leapfrog", "--slabs", "2"]),
    ({"pressure": 20.0}, ["--pressure", "20"]),
    ({"oscillate": (0.1, 2.0)}, ["--oscillate", "0.1:2"]),
])
def test_homogeneous_shear_matches_the_example(examples_dir, extra, flags):
    prog = example(examples_dir, "homogeneous_shear")
    want = run_json(prog, *shear_flags(SHEAR), *flags)
    got = rheodem.homogeneous_shear(**SHEAR, **extra)
    assert set(got) == set(want)
    for k in WALL_CLOCK:
        del got[k], want[k]
    assert got == want


def test_homogeneous_shear_physics():
    r = rheodem.homogeneous_shear(**SHEAR)
    assert r["samples"] > 0 and r["n_particles"] > 10
    assert r["shear_stress"] > 0 and r["pressure"] > 0
    # the parts add up, and mu_eff is the ratio of the means
    for c in ("xx", "yy", "xy"):
        assert r["stress_solidlike"][c] + r["stress_fluidlike"][c] == pytest.approx(r["stress"][c], rel=1e-9, abs=1e-12)
        assert r["stress_kinetic"][c] + r["stress_contact"][c] == pytest.approx(r["stress"][c], rel=1e-9, abs=1e-12)
    assert r["mu_eff"] == pytest.approx(r["shear_stress"] / r["stress"]["yy"], rel=1e-12)
    assert r["solid_fraction"] == pytest.approx(0.5, abs=0.02)
    assert 0 <= r["order_parameter"] <= 1
