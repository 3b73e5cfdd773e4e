"""Closures over numpy arrays: broadcasting, agreement with the scalar calls, and physics checks."""
import math

import numpy as np
import pytest

import rheodem

RHO_S = 6 / math.pi


def lun_pressure(nu, T, e=0.7, nu_max=0.65):
    g0 = 1 / (1 - (nu / nu_max) ** (1 / 3))
    eta = (1 + e) / 2
    return RHO_S * nu * (1 + 4 * eta * nu * g0) * T


def test_g0_variants():
    nu = np.linspace(0.05, 0.6, 12)
    assert np.allclose(rheodem.g0(nu), 1 / (1 - np.cbrt(nu / 0.65)), rtol=1e-14)
    cs = rheodem.g0(nu, model=rheodem.G0Model.carnahan_starling)
    assert np.allclose(cs, (1 - nu / 2) / (1 - nu) ** 3, rtol=1e-14)
    g = rheodem.RadialDistribution(model=rheodem.G0Model.lun_savage, nu_max=0.64)
    assert g.nu_max == 0.64 and g.model == rheodem.G0Model.lun_savage
    assert np.allclose(g(nu), (1 - nu / 0.64) ** (-2.5 * 0.64), rtol=1e-14)


def test_ktgf_pressure_is_the_scalar_call_and_lun_formula():
    nu = np.array([0.1, 0.3, 0.5, 0.6])
    T = np.array([[0.5], [2.0]])  # broadcasts to (2, 4)
    p = rheodem.ktgf_pressure(nu, T)
    assert p.shape == (2, 4)
    for i in range(2):
        for j in range(4):
            assert p[i, j] == rheodem.ktgf_pressure(float(nu[j]), float(T[i, 0]))  # bit for bit
    assert np.allclose(p, lun_pressure(nu, T), rtol=1e-13)
    assert isinstance(rheodem.ktgf_pressure(0.5, 1.0), float)


def test_ktgf_evaluate_and_stress():
    c = rheodem.ktgf_evaluate([0.3, 0.55], 1.5, e=0.8)
    assert set(c) == {"g0", "pressure", "mu", "mu_b", "mu_s", "conductivity", "dissipation"}
    assert np.array_equal(c["pressure"], rheodem.ktgf_pressure([0.3, 0.55], 1.5, e=0.8))
    assert np.array_equal(c["mu_s"], rheodem.ktgf_shear_viscosity([0.3, 0.55], 1.5, e=0.8))
    # simple shear: sigma_xy = -mu_s gdot (compression-positive), isotropic part p
    s = rheodem.ktgf_stress([0.3, 0.55], 1.5, gdot=2.0, e=0.8)
    assert s.shape == (2, 3, 3)
    assert np.allclose(s[:, 0, 1], -c["mu_s"] * 2.0, rtol=1e-13)
    assert np.allclose(np.trace(s, axis1=1, axis2=2) / 3, c["pressure"], rtol=1e-13)
    # grad_u given as a tensor is the same as gdot
    L = np.zeros((3, 3))
    L[0, 1] = 2.0
    assert np.array_equal(rheodem.ktgf_stress([0.3, 0.55], 1.5, grad_u=L, e=0.8), s)


def test_pte_steady_temperature_simple_shear_closed_form():
    nu = np.array([0.2, 0.4, 0.58])
    r = rheodem.pte_steady_temperature(nu, gdot=1.0)
    k = rheodem.ktgf_scaled_coefficients(nu)
    assert np.all(r["converged"] == 1)
    assert np.allclose(r["T"], k["mu_s_T"] / k["J_T"], rtol=1e-12)  # T = mu_s,T gdot^2 / J_T
    eu = rheodem.pte_explicit_euler(nu, gdot=1.0)
    assert np.allclose(eu["T"], r["T"], rtol=1e-9)
    # the algebraic temperature is a different (MFIX) model but the same order of magnitude
    Ta = rheodem.pte_algebraic_temperature(nu, gdot=1.0)
    assert np.all((Ta > 0.1 * r["T"]) & (Ta < 10 * r["T"]))


def random_stresses(n, seed=3):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(n, 3, 3))
    return a + 5 * np.eye(3)  # compression-positive mean stress


def test_rop_forward_then_inverse_recovers_the_input():
    sigma = random_stresses(6)
    rho = np.linspace(0.0, 0.85, 6)
    parts = rheodem.rop_split(sigma, rho)
    assert np.allclose(parts["fluid"] + parts["solid"], sigma, rtol=0, atol=1e-13)
    assert np.allclose(rheodem.rop_total_from_fluid(parts["fluid"], rho), sigma, rtol=1e-12, atol=1e-12)
    assert np.allclose(rheodem.rop_total_from_solid(parts["solid"], rho), sigma, rtol=1e-12, atol=1e-12)
    # tr sigma^f = 3 alpha sigma0
    s0 = np.trace(sigma, axis1=1, axis2=2) / 3
    assert np.allclose(np.trace(parts["fluid"], axis1=1, axis2=2), 3 * rheodem.rop_alpha(rho) * s0, rtol=1e-12)
    assert rheodem.rop_alpha(1.0) == pytest.approx(0.0, abs=1e-15)
    with pytest.raises(rheodem.DomainError, match="rho"):
        rheodem.rop_total_from_fluid(sigma[0], 0.9)


def test_rop_kt_matches_the_documented_example():
    # docs/closures_api.md: nu = 0.62, e = 0.7, op = 0.5, gdot = 1 -> tau = 80.359, p = 127.65
    r = rheodem.rop_kt_steady(0.62, 0.5, gdot=1.0)
    assert -r["total"][0, 1] == pytest.approx(80.359, abs=1e-3)
    assert np.trace(r["total"]) / 3 == pytest.approx(127.65, abs=1e-2)
    # ROP-KT at that temperature gives the same
    r2 = rheodem.rop_kt(0.62, r["T"], 0.5, gdot=1.0)
    assert np.array_equal(r2["total"], r["total"])


def test_rop_fsm():
    r = rheodem.rop_fsm(0.6, 0.7, gdot=1.0)
    assert np.allclose(r["solid"], rheodem.fsm_stress(0.6, gdot=1.0), rtol=1e-14)
    assert np.allclose(rheodem.rop_split(r["total"], 0.7)["solid"], r["solid"], rtol=1e-12)


def test_gao():
    c = rheodem.gao_coefficients(np.array([0.0, 0.5]))
    assert np.allclose(c["alpha"], [1.0, 0.5 ** 1.8]) and np.allclose(c["beta"], [1.0, 0.5 ** 2.5])
    sigma = random_stresses(4)
    rho = 0.4
    f = rheodem.gao_fluid_stress(sigma, rho)
    s0 = np.trace(sigma, axis1=1, axis2=2) / 3
    assert np.allclose(np.trace(f, axis1=1, axis2=2), 3 * 0.6 ** 1.8 * s0, rtol=1e-12)
    # with gamma = 0 Gao is the linear split, inverted by the ROP inverse with Gao's coefficients
    sp = rheodem.gao_split(sigma, rho, gamma=0.0)
    assert np.allclose(sp["fluid"], f, rtol=1e-14)
    # the gamma term is traceless
    fg = rheodem.gao_fluid_stress(sigma, rho, gamma=0.3)
    assert np.allclose(np.trace(fg, axis1=1, axis2=2), np.trace(f, axis1=1, axis2=2), rtol=1e-12)


def test_fsm_rate_independent_shear():
    p = rheodem.FsmParams(phi_deg=30.0)
    assert p.phi_deg == 30.0 and p.Fr == 0.05
    nu = np.array([0.55, 0.6])
    pc = rheodem.fsm_critical_pressure(nu, params=p)
    assert np.allclose(pc, 0.05 * (nu - 0.5) ** 2 / (0.65 - nu) ** 5, rtol=1e-13)
    for gdot in (0.1, 10.0):
        s = rheodem.fsm_stress(nu, gdot=gdot, params=p)
        assert np.allclose(-s[:, 0, 1] / pc, 0.5, rtol=1e-10)  # tau / p_c = sin(30 deg)
    assert rheodem.fsm_critical_pressure(0.4) == 0.0
    full = rheodem.fsm_stress_full(nu, 0.1, gdot=1.0, params=p)
    assert full.shape == (2, 3, 3) and np.all(np.trace(full, axis1=1, axis2=2) > 0)


def test_losert():
    nu = np.array([0.3, 0.5, 0.6])
    eta = rheodem.losert_viscosity(nu)
    assert np.allclose(eta, (0.65 - nu) ** -1.75, rtol=1e-14)
    assert np.allclose(rheodem.losert_shear_stress(nu, gdot=3.0), 3.0 * eta, rtol=1e-14)
    assert np.allclose(-rheodem.losert_stress(nu, gdot=3.0)[:, 0, 1], 3.0 * eta, rtol=1e-14)
    assert rheodem.losert_viscosity(0.3, params=rheodem.LosertParams(eta0=2.0)) == pytest.approx(2 * 0.35 ** -1.75)


def test_mu_i():
    p = rheodem.MuIParams()
    assert rheodem.mu_i_friction(0.0) == p.mu_s
    assert rheodem.mu_i_friction(math.inf) == p.mu_2
    assert rheodem.mu_i_friction(p.I0) == pytest.approx(0.5 * (p.mu_s + p.mu_2), rel=1e-14)
    P = np.array([1.0, 10.0, 100.0])
    r = rheodem.mu_i_evaluate(P, gdot=1.0)
    assert np.allclose(r["inertial_number"], rheodem.mu_i_inertial_number(1.0, P), rtol=1e-14)
    assert np.allclose(r["shear_stress"] / r["pressure"], r["friction"], rtol=1e-12)
    assert np.allclose(-r["stress"][:, 0, 1], r["shear_stress"], rtol=1e-12)
    kt = rheodem.mu_i_evaluate_kt(0.55, gdot=1.0)
    T = rheodem.pte_steady_temperature(0.55, gdot=1.0)["T"]
    assert kt["pressure"] == pytest.approx(rheodem.ktgf_pressure(0.55, T), rel=1e-14)


def test_chialvo():
    p = rheodem.ChialvoParams(phi_c_override=0.6)
    assert p.phi_c_override == 0.6 and p.a_qs == pytest.approx(0.6090)  # the default, unchanged
    with pytest.raises(TypeError, match="no field"):
        rheodem.ChialvoParams(nonsense=1.0)
    assert rheodem.chialvo_jamming_fraction(0.5, params=p) == 0.6
    mu = np.array([0.0, 0.5, 5.0])
    phi = rheodem.chialvo_jamming_fraction(mu)
    assert np.all(np.diff(phi) < 0)  # more friction jams looser
    # the blend is continuous at delta_phi = 0
    ph = rheodem.chialvo_pressure_hat(np.array([-1e-9, 0.0, 1e-9]), 1e-3)
    assert np.allclose(ph["p_hat"], ph["p_hat"][1], rtol=1e-3)
    # the friction law of a_qs: a_qs(mu_p) = a_qs + (a_qs_0 - a_qs) exp(-mu_p/a_qs_mu_ref) in the
    # quasi-static asymptote (gamma_hat -> 0), as chialvo_evaluate applies it
    d = rheodem.ChialvoParams()
    a = d.a_qs + (d.a_qs_0 - d.a_qs) * np.exp(-0.3 / d.a_qs_mu_ref)
    assert rheodem.chialvo_pressure_hat(0.01, 1e-14, mu_p=0.3)["p_hat"] == pytest.approx(a * 0.01 ** d.exp_qs, rel=1e-5)
    assert rheodem.chialvo_pressure_hat(0.01, 1e-14)["p_hat"] == pytest.approx(d.a_qs * 0.01 ** d.exp_qs, rel=1e-5)
    with pytest.raises(rheodem.DomainError, match="mu_p"):
        rheodem.chialvo_pressure_hat(0.01, 1e-3, mu_p=-1.0)
    r = rheodem.chialvo_evaluate_kstar(np.array([0.5, 0.6, 0.64]), 1e5, gdot=1.0)
    assert np.all(np.diff(r["pressure"]) > 0)
    assert np.allclose(r["shear_stress"], r["friction"] * r["pressure"], rtol=1e-12)
    assert rheodem.CHIALVO_REGIMES[int(r["dominant"][2])] == "quasi-static"
    kn = 1e5 * RHO_S
    r2 = rheodem.chialvo_evaluate(np.array([0.5, 0.6, 0.64]), kn, gdot=1.0)
    assert np.allclose(r2["pressure"], r["pressure"], rtol=1e-12)


def test_broadcasting_rules():
    with pytest.raises(ValueError):
        rheodem.ktgf_pressure(np.zeros(3) + 0.3, np.ones(4))
    with pytest.raises(ValueError, match="gdot"):
        rheodem.ktgf_stress(0.3, 1.0)
    with pytest.raises(ValueError, match="3x3"):
        rheodem.rop_split(np.zeros((2, 3)), 0.5)
    out = rheodem.rop_split(random_stresses(1)[0], np.array([0.1, 0.2]))
    assert out["fluid"].shape == (2, 3, 3)
