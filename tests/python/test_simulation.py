"""rheodem.Simulation: numpy views without copies, observers, measurements, checkpoints."""
import math

import numpy as np
import pytest

import rheodem

SMALL = dict(nu=0.5, mu=0.5, kstar=1e4, box=3.5, seed=2)


def address(a):
    return a.__array_interface__["data"][0]


def test_views_are_views():
    sim = rheodem.Simulation(**SMALL)
    n = len(sim)
    x = sim.positions
    assert x.shape == (n, 3) and x.dtype == np.float64 and x.flags.writeable
    assert address(x) == address(sim.positions)  # the library's storage, not a copy
    assert not x.flags.owndata
    assert sim.velocities.shape == (n, 3) and sim.omegas.shape == (n, 3)
    assert sim.radii.shape == (n,) and not sim.radii.flags.writeable
    assert sim.ids.dtype == np.uint32 and sorted(sim.ids) == list(range(n))
    assert not sim.forces.flags.writeable
    # writing through a view changes the simulation
    v = sim.velocities
    v[0] = [0.25, -0.5, 0.125]
    assert list(sim.velocities[0]) == [0.25, -0.5, 0.125]
    # the view keeps the simulation alive
    del sim
    assert v.shape == (n, 3) and v[0, 0] == 0.25


def test_same_setup_as_the_scene():
    sim = rheodem.Simulation(**SMALL)
    r = rheodem.homogeneous_shear(**SMALL, strain=0.01, warmup=0)
    assert len(sim) == r["n_particles"] and sim.dt == r["dt"] and sim.t_star == r["t_star"]
    assert sim.packing_max_overlap == r["packing_max_overlap"]
    # the packing scales the radii so that the solid fraction is nu exactly
    vol = 4 / 3 * math.pi * np.sum(sim.radii ** 3)
    assert vol / 3.5 ** 3 == pytest.approx(0.5, rel=1e-12) and sim.params["nu"] == 0.5


def test_averages_equal_the_scene():
    """Warm-up, then steps sampled every 5: the averages are the scene's, to the bit."""
    p = dict(SMALL, warmup=0.2, strain=0.4, sample_every=5)
    want = rheodem.homogeneous_shear(**p)
    sim = rheodem.Simulation(**SMALL)
    per = sim.dt * 1.0
    nw = math.ceil(0.2 / per - 1e-9)
    npr = math.ceil(0.4 / per - 1e-9)
    sim.step(nw)
    sim.step(npr, sample_every=5)
    got = sim.averages()
    assert got["samples"] == want["samples"]
    for k in ("stress", "stress_solidlike", "pressure", "pressure_err", "shear_stress", "temperature",
              "order_parameter", "coordination", "mu_eff", "solid_fraction", "steady_state"):
        assert got[k] == want[k], k


def test_observer_and_measure():
    sim = rheodem.Simulation(**SMALL)
    seen = []

    def obs(s):
        m = s.measure()
        seen.append((s.step_count, m["temperature"]))
        assert m["step"] == s.step_count
        assert np.allclose(m["stress_solidlike"] + m["stress_fluidlike"], m["stress"], rtol=1e-10, atol=1e-12)
        assert m["pressure"] == pytest.approx(np.trace(m["stress"]) / 3)
        assert m["shear_stress"] == -m["stress"][0, 1]

    sim.step(30, observer=obs, every=10)
    assert [s for s, _ in seen] == [10, 20, 30]
    assert all(t > 0 for _, t in seen)
    assert sim.strain == pytest.approx(30 * sim.dt)


def test_measure_changes_nothing():
    a, b = rheodem.Simulation(**SMALL), rheodem.Simulation(**SMALL)
    a.step(40, observer=lambda s: s.measure(), every=3)
    b.step(40)
    assert np.array_equal(a.positions, b.positions) and np.array_equal(a.velocities, b.velocities)


def test_observer_exception_propagates():
    sim = rheodem.Simulation(**SMALL)

    def boom(s):
        raise KeyError("stop")

    with pytest.raises(KeyError):
        sim.step(5, observer=boom)
    assert sim.step_count == 1


def test_checkpoint_round_trip_bit_for_bit(tmp_path):
    sim = rheodem.Simulation(**SMALL)
    sim.step(50, sample_every=10)
    path = str(tmp_path / "shear.ckpt")
    sim.save(path)
    other = rheodem.Simulation.load(path)
    assert other.step_count == sim.step_count and other.time == sim.time and other.strain == sim.strain
    assert other.averages() == sim.averages() and other.params == sim.params
    assert np.array_equal(other.positions, sim.positions)
    sim.step(200, sample_every=10)
    other.step(200, sample_every=10)
    assert np.array_equal(other.ids, sim.ids)
    assert np.array_equal(other.positions, sim.positions)  # bit for bit
    assert np.array_equal(other.velocities, sim.velocities)
    assert np.array_equal(other.omegas, sim.omegas)
    assert other.averages() == sim.averages()
