"""Exception types: the library's messages reach Python unchanged, with the right classes."""
import numpy as np
import pytest

import rheodem


def test_hierarchy():
    assert issubclass(rheodem.Error, RuntimeError)
    assert issubclass(rheodem.DomainError, rheodem.Error) and issubclass(rheodem.DomainError, ValueError)
    for name in ("ConfigurationError", "InstabilityError", "FileError", "ConvergenceError"):
        assert issubclass(getattr(rheodem, name), rheodem.Error)
    assert issubclass(rheodem.FileError, OSError)
    assert rheodem.DomainError.__module__ == "rheodem"


def test_domain_error_message_unchanged_for_a_scalar():
    with pytest.raises(rheodem.DomainError) as info:
        rheodem.g0(0.7)
    assert str(info.value) == "invalid nu = 0.7: must be in [0, 0.650000) (g0 diverges at the packing limit)"
    assert info.value.parameter == "nu"


def test_domain_error_names_the_element():
    with pytest.raises(ValueError, match=r"invalid e = 1\.5: must be in \(0, 1\] \(at element 2 of an array of shape \(3,\)\)"):
        rheodem.ktgf_pressure(0.5, 1.0, e=np.array([0.7, 0.8, 1.5]))


def test_scene_domain_errors():
    with pytest.raises(rheodem.DomainError, match="invalid nu = 0.7"):
        rheodem.Simulation(nu=0.7, box=4)
    with pytest.raises(rheodem.DomainError, match="invalid box"):
        rheodem.homogeneous_shear(box=2)
    with pytest.raises(rheodem.DomainError, match="invalid dt_fraction"):
        rheodem.binary_collision(dt_fraction=1)
    with pytest.raises(ValueError, match="integrator = 'rk4'"):
        rheodem.binary_collision(integrator="rk4")


def test_file_error(tmp_path):
    with pytest.raises(rheodem.FileError, match="cannot open checkpoint"):
        rheodem.Simulation.load(str(tmp_path / "missing.ckpt"))
    bad = tmp_path / "bad.ckpt"
    bad.write_bytes(b"not a checkpoint at all, just some bytes")
    with pytest.raises(OSError, match="bad magic"):
        rheodem.Simulation.load(str(bad))


def test_convergence_error():
    with pytest.raises(rheodem.ConvergenceError, match="no convergence in 1 iterations"):
        rheodem.pte_steady_temperature(0.5, gdot=1.0, newton=rheodem.NewtonOptions(T0=1e3, max_iterations=1))


def test_instability_error():
    sim = rheodem.Simulation(nu=0.3, box=4, kstar=1e4)
    sim.velocities[0] = [1e6, 0, 0]  # a writeable view: the run blows up on the next step
    with pytest.raises(rheodem.InstabilityError, match="kinetic energy explosion"):
        sim.step(1)
