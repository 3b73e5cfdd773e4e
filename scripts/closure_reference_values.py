#!/usr/bin/python3
"""Reference values of tests/closure/test_reference_values.cpp, computed independently.

    /usr/bin/python3 scripts/closure_reference_values.py

Every formula is written out again here from its published form (thesis = Vidyapati, chapter 4,
by equation number, with the transcription errors corrected as listed in docs/physics.md,
"Corrections of the thesis transcription"); nothing calls or reads the C++ library. Python 3
standard library only.

Output: each value computed here (9 significant digits) beside the reference string the test
uses, and whether the two agree to the test's tolerance: half a unit of the string's last digit
(tests/closure/printed.hpp), or the tolerance stated in the line for the few numbers that other
closure tests assert. Exit status 0 when every value agrees, 1 otherwise.

Units and states: reduced shear units d = m = 1, so ρ_s = 6/π, and γ̇ = 1 (simple shear
u_x = γ̇ y, L_xy = γ̇); T is T/(dγ̇)², stresses are stress/(mγ̇²/d). Defaults as in the library:
ν_max = 0.65, α_visc = 1.3 (thesis 4.22). Stress is compression-positive, τ = −σ_xy,
p = tr σ/3.

Sources of the formulas:
  g0                thesis 4.21 (the Sinclair–Jackson form)
  KTGF              Lun et al. 1984 as written by Srivastava & Sundaresan 2003 and MFIX
                    (calc_mu_s.f, GT_PDE_LUN): thesis 4.16–4.26 with 4.16, 4.18, 4.24 corrected
  algebraic T       thesis 4.28–4.32 (MFIX GT_ALGEBRAIC, Syamlal, Rogers & O'Brien 1993 Eq. 82)
  ROP               thesis 4.12–4.15 with A = +0.96; Gao et al. 2005 α = (1−ρ)^1.8, β = (1−ρ)^2.5
  FSM               Johnson & Jackson 1987 p_c (thesis 4.34), Srivastava & Sundaresan 2003
                    constants as in MFIX (Fr = 0.05, r = 2, s = 5, ν_min = 0.5), φ = 28.5°
                    (OpenFOAM Johnson–Jackson tutorial)
  Losert            Losert et al. 2000 (thesis 4.35–4.36), viscosity scale η0 = 1
  μ(I)              Jop, Forterre & Pouliquen 2006 (thesis 4.37–4.39, 4.38 corrected), glass
                    beads μ_s = tan 20.9°, μ_2 = tan 32.76°, I0 = 0.279
"""
import math

PI = math.pi
RHO_S = 6.0 / PI  # d = m = 1
D = 1.0
GDOT = 1.0
NU_MAX = 0.65
ALPHA_VISC = 1.3


# ---------------------------------------------------------------- kinematics of simple shear
def simple_shear_invariants(gdot=GDOT):
    """tr D and D:D of D = ½(L + Lᵀ) for u_x = γ̇ y (L_xy = γ̇). Also S:S of the deviator."""
    L = [[0.0, gdot, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    Dm = [[0.5 * (L[i][j] + L[j][i]) for j in range(3)] for i in range(3)]
    trD = sum(Dm[i][i] for i in range(3))
    DD = sum(Dm[i][j] ** 2 for i in range(3) for j in range(3))
    S = [[Dm[i][j] - (trD / 3.0 if i == j else 0.0) for j in range(3)] for i in range(3)]
    SS = sum(S[i][j] ** 2 for i in range(3) for j in range(3))
    return Dm, S, trD, DD, SS


# ---------------------------------------------------------------- radial distribution (4.21)
def g0(nu, nu_max=NU_MAX):
    return 1.0 / (1.0 - (nu / nu_max) ** (1.0 / 3.0))


# ---------------------------------------------------------------- KTGF (Lun et al. 1984)
def ktgf(nu, e, T, alpha_visc=ALPHA_VISC, conductivity_typo=False):
    """Coefficients of the corrected thesis 4.16–4.26 at (ν, e, T)."""
    eta = 0.5 * (1.0 + e)                                            # 4.20
    g = g0(nu)
    p = RHO_S * nu * (1.0 + 4.0 * eta * nu * g) * T                  # 4.16, isotropic part
    mu = 5.0 * RHO_S * D * math.sqrt(PI * T) / 96.0                  # 4.18, (πT)^{1/2}
    mu_b = 256.0 * mu * nu ** 2 * g / (5.0 * PI)                     # 4.19
    # 4.16: the coefficient of S is 2μ_s, with ν in the last bracket
    mu_s = (2.0 + alpha_visc) / 3.0 * (
        mu / (eta * (2.0 - eta) * g) * (1.0 + 1.6 * eta * nu * g) * (1.0 + 1.6 * eta * (3.0 * eta - 2.0) * nu * g)
        + 0.6 * eta * mu_b)
    lam = 75.0 * RHO_S * D * math.sqrt(PI * T) / (48.0 * eta * (41.0 - 33.0 * eta))   # 4.26
    f41 = (41.0 * eta - 33.0) if conductivity_typo else (41.0 - 33.0 * eta)          # 4.24
    kappa = lam / g * ((1.0 + 2.4 * eta * nu * g) * (1.0 + 2.4 * eta ** 2 * (4.0 * eta - 3.0) * nu * g)
                       + 64.0 / (25.0 * PI) * f41 * (eta * nu * g) ** 2)
    J = 48.0 / math.sqrt(PI) * eta * (1.0 - eta) * RHO_S * nu ** 2 * g * T ** 1.5 / D   # 4.25
    return dict(g0=g, p=p, mu=mu, mu_b=mu_b, mu_s=mu_s, eta_mu_b=eta * mu_b, kappa=kappa, J=J)


def ktgf_stress(nu, e, T, alpha_visc=ALPHA_VISC):
    """σ^f = [p − ημ_b tr D] I − 2μ_s S (compression-positive), simple shear."""
    Dm, S, trD, _, _ = simple_shear_invariants()
    c = ktgf(nu, e, T, alpha_visc)
    iso = c["p"] - c["eta_mu_b"] * trD
    return [[(iso if i == j else 0.0) - 2.0 * c["mu_s"] * S[i][j] for j in range(3)] for i in range(3)]


def lun_steady_T(nu, e, SS=None, alpha_visc=ALPHA_VISC):
    """Steady state of thesis 4.27 in homogeneous simple shear with the Lun KTGF:
    production −σ^f:∇u = 2μ_s S:S (tr D = 0) equals J. Both μ_s ∝ √T and J ∝ T^{3/2}, so
    T = 2 μ_s(T=1) S:S / J(T=1). SS defaults to the consistent S:S = γ̇²/2; SS = γ̇² doubles it."""
    if SS is None:
        SS = simple_shear_invariants()[4]
    c1 = ktgf(nu, e, 1.0, alpha_visc)
    return 2.0 * c1["mu_s"] * SS / c1["J"]


def relaxation_rate(nu, e):
    """Linearised relaxation rate λ = −d(dT/dt)/dT at the steady T* of thesis 4.27 in simple
    shear, (3/2)ρ_sν dT/dt = 2μ_s(1) S:S √T − J(1) T^{3/2}; equals (2/3) J/(ρ_s ν T*)."""
    T = lun_steady_T(nu, e)
    SS = simple_shear_invariants()[4]
    c1 = ktgf(nu, e, 1.0)
    d = (2.0 * c1["mu_s"] * SS * 0.5 / math.sqrt(T) - c1["J"] * 1.5 * math.sqrt(T)) / (1.5 * RHO_S * nu)
    return -d


# ---------------------------------------------------------------- algebraic T (4.28–4.32)
def algebraic_T(nu, e, convention="consistent", k3_1993=False, nu_max=NU_MAX):
    """Thesis 4.28 with S_ii = tr D and S_ijS_ij = D:D of the full D (consistent), or with
    S_ijS_ij := γ̇² ("gdot2", the invariant that reproduces Table 4.1)."""
    _, _, trD, DD, _ = simple_shear_invariants()
    if convention == "gdot2":
        DD = GDOT ** 2
    g = g0(nu, nu_max)
    K1 = 2.0 * (1.0 + e) * RHO_S * g                                                    # 4.29
    first = 1.0 if k3_1993 else 0.5 * (3.0 * e + 1.0)
    K3 = D * RHO_S / 2.0 * (math.sqrt(PI) / (3.0 * (3.0 - e)) * (first + 0.4 * (1.0 + e) * (3.0 * e - 1.0) * nu * g)
                            + 8.0 * nu * g * (1.0 + e) / (5.0 * math.sqrt(PI)))          # 4.31
    K2 = 4.0 * D * RHO_S * (1.0 + e) * nu * g / (3.0 * math.sqrt(PI)) - 2.0 / 3.0 * K3   # 4.30
    K4 = 12.0 * (1.0 - e ** 2) * RHO_S * g / (D * math.sqrt(PI))                         # 4.32
    root = math.sqrt(K1 ** 2 * trD ** 2 * nu ** 2 + 4.0 * K4 * nu * (K2 * trD ** 2 + 2.0 * K3 * DD))
    return ((-K1 * nu * trD + root) / (2.0 * nu * K4)) ** 2                              # 4.28


# ---------------------------------------------------------------- ROP (4.12–4.15) and Gao
def rop_alpha(rho):
    return 0.97 - 1.23 * rho - 0.31 * rho ** 2 + 0.57 * rho ** 3      # 4.14


def rop_beta(rho):
    return 0.96 - 1.69 * rho + 0.75 * rho ** 2 - 0.07 * rho ** 3      # 4.15, A = +0.96


def total_from_fluid(sf, alpha, beta):
    """Invert σ^f = σ0(αI + βb), b = σ/σ0 − I: tr σ^f = 3ασ0, σ = (σ^f − (α − β)σ0 I)/β."""
    s0 = sum(sf[i][i] for i in range(3)) / (3.0 * alpha)
    return [[(sf[i][j] - ((alpha - beta) * s0 if i == j else 0.0)) / beta for j in range(3)] for i in range(3)]


def beta_root():
    lo, hi = 0.8, 0.95
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if rop_beta(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


# ---------------------------------------------------------------- FSM, Losert, μ(I)
def p_c_over_Fr(nu, nu_min=0.5, r=2.0, s=5.0, nu_max=NU_MAX):
    return (nu - nu_min) ** r / (nu_max - nu) ** s if nu > nu_min else 0.0   # 4.34


def fsm_full_ratio(nu, e, phi_deg=28.5):
    """τ/p_c of the full Srivastava & Sundaresan 2003 form in simple shear (∇·u = 0, so
    P_f = p_c): τ/p_c = sinφ √(S:S/(S:S + T/d²)), at the Lun steady T."""
    SS = simple_shear_invariants()[4]
    T = lun_steady_T(nu, e)
    return math.sin(math.radians(phi_deg)) * math.sqrt(SS / (SS + T / D ** 2))


def losert_tau(nu, eta0=1.0, nu_max=NU_MAX):
    return eta0 * (nu_max - nu) ** (-1.75) * GDOT                   # 4.35–4.36


MU_S = math.tan(math.radians(20.9))
MU_2 = math.tan(math.radians(32.76))
I0 = 0.279


def mu_of_I(P):
    """|γ̇| = √(½ γ̇_ij γ̇_ij) with γ̇_ij = 2 D_ij (= γ̇ in simple shear); I = |γ̇| d/√(P/ρ_s)."""
    Dm = simple_shear_invariants()[0]
    gabs = math.sqrt(0.5 * sum((2.0 * Dm[i][j]) ** 2 for i in range(3) for j in range(3)))
    I = gabs * D / math.sqrt(P / RHO_S)                              # 4.38, corrected
    mu = MU_S + (MU_2 - MU_S) / (I0 / I + 1.0)                       # 4.39
    return I, mu, mu * P


# ---------------------------------------------------------------- output and comparison
# The strings are the reference values exactly as tests/closure/test_reference_values.cpp
# writes them; that test's tolerance is ½ unit of the last printed digit (printed.hpp).
# Lines marked "other test" are numbers that another closure test asserts with its own
# tolerance, given in the line.
FAILURES = []


def half_unit(printed):
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    return 0.5 * 10.0 ** (-decimals)


def ref(label, value, printed):
    """One reference value: ours with 9 significant digits, the test's string, and whether
    they agree to ½ unit of the string's last digit."""
    ok = abs(value - float(printed)) <= half_unit(printed) + 1e-12 * abs(float(printed))
    if not ok:
        FAILURES.append(label)
    print(f"  {label:<34} {value:>16.9g}   test: {printed:<10} {'ok' if ok else 'DIFFERS'}")


def within(label, value, target, tol, what):
    ok = abs(value - target) <= tol
    if not ok:
        FAILURES.append(label)
    print(f"  {label:<34} {value:>16.9g}   {what}: {'ok' if ok else 'DIFFERS'}")


def main():
    print("Reference values of tests/closure/test_reference_values.cpp from the published formulas")
    print("(d = m = 1, rho_s = 6/pi, gdot = 1, nu_max = 0.65, alpha_visc = 1.3 unless stated).")
    print("Columns: label, value computed here, the value as the test prints it, agreement to")
    print("half a unit of its last digit.")

    print("\ng0, thesis 4.21")
    ref("g0(0.45)", g0(0.45), "8.66849")
    ref("g0(0.62)", g0(0.62), "63.989")

    print("\nKTGF at the Lun steady T (consistent S:S = gdot^2/2); T_alg = Eq. 4.28 with D:D,")
    print("T_alg2 = Eq. 4.28 with S_ijS_ij := gdot^2; tau/p of sigma^f = [p - eta mu_b trD] I - 2 mu_s S")
    rows = [
        (0.45, 0.7, "8.6685", "0.293287", "0.264827", "0.529654", "3.5951", "1.83859", "2.32182", "4.4792", "0.51142"),
        (0.5, 0.7, "11.942", "0.286517", "0.259703", "0.519405", "5.82803", "3.01934", "3.90299", "7.31408", "0.51807"),
        (0.53, 0.7, "15.205", "0.283385", "0.257201", "0.514402", "8.14618", "4.24885", "5.55305", "10.2628", "0.52158"),
        (0.55, 0.7, "18.463", "0.281588", "0.255724", "0.511448", "10.508", "5.50333", "7.23847", "13.2699", "0.52373"),
        (0.57, 0.7, "23.346", "0.279987", "0.254379", "0.508758", "14.0952", "7.41043", "9.80261", "17.8398", "0.52574"),
        (0.58, 0.7, "26.832", "0.279251", "0.253751", "0.507502", "16.6768", "8.78365", "11.6498", "21.1297", "0.5267"),
        (0.6, 0.7, "37.982", "0.277892", "0.252576", "0.505153", "24.9924", "13.2091", "17.605", "31.7304", "0.52853"),
        (0.62, 0.7, "63.989", "0.276669", "0.2515", "0.502999", "44.5185", "23.6053", "31.5999", "56.6289", "0.53024"),
        (0.45, 0.9, "8.6685", "0.951001", "0.859819", "1.71964", "12.9326", "3.99946", "4.67281", "11.9921", "0.30925"),
        (0.53, 0.9, "15.205", "0.917585", "0.83306", "1.66612", "29.3708", "9.22274", "11.1679", "27.2893", "0.31401"),
        (0.62, 0.9, "63.989", "0.89441", "0.813055", "1.62611", "160.726", "51.1162", "63.5008", "149.643", "0.31803"),
    ]
    for nu, e, *printed in rows:
        T = lun_steady_T(nu, e)
        c = ktgf(nu, e, T)
        sf = ktgf_stress(nu, e, T)
        tau, p = -sf[0][1], sum(sf[i][i] for i in range(3)) / 3.0
        values = [c["g0"], T, algebraic_T(nu, e), algebraic_T(nu, e, "gdot2"), c["p"], c["mu_s"], c["eta_mu_b"],
                  c["kappa"], tau / p]
        print(f" nu = {nu:g}, e = {e:g}")
        for name, v, s in zip(["g0", "T_steady", "T_alg", "T_alg2", "p", "mu_s", "eta mu_b", "kappa", "tau/p"], values, printed):
            ref(name, v, s)
        within("|mu_s - J|/J (steady: tau gdot = J)", abs(c["mu_s"] - c["J"]) / c["J"], 0.0, 1e-12, "test: < 1e-12")
    T45 = lun_steady_T(0.45, 0.7)
    print(f"  kappa(0.45, 0.7) with the printed (41 eta - 33) of 4.24: {ktgf(0.45, 0.7, T45, conductivity_typo=True)['kappa']:.4g}"
          f" (corrected {ktgf(0.45, 0.7, T45)['kappa']:.4g}); 41 eta - 33 < 0 for e < {2 * 33 / 41 - 1:.4f}")

    print("\nROP alpha, beta (4.14, 4.15 with A = +0.96); Gao (1 - rho)^1.8, (1 - rho)^2.5")
    for rho, a, b in [(0.0, "0.97000", "0.96000"), (0.2, "0.71616", "0.65144"), (0.5, "0.34875", "0.29375"),
                      (0.8, "0.07944", "0.05216"), (0.9, "0.02743", "-0.00453")]:
        ref(f"alpha({rho:g})", rop_alpha(rho), a)
        ref(f"beta({rho:g})", rop_beta(rho), b)
    within("alpha(1)", rop_alpha(1.0), 0.0, 1e-15, "test: |alpha(1)| < 1e-15")
    ref("beta(1)", rop_beta(1.0), "-0.05000")
    ref("root of beta", beta_root(), "0.891205")
    ref("Gao alpha(0.3)", (1 - 0.3) ** 1.8, "0.526")
    ref("Gao beta(0.3)", (1 - 0.3) ** 2.5, "0.410")
    print("  beta as printed in the thesis (A = -0.96) is 1.92 lower: beta(0) = -0.96, beta(1) = -1.97")

    print("\nROP-KT, nu = 0.62, e = 0.7: sigma^f = KTGF at the Lun steady T, total by the fluid-side inverse")
    sf = ktgf_stress(0.62, 0.7, lun_steady_T(0.62, 0.7))
    for rho, ps, ts in [(0.0, "45.895", "24.589"), (0.5, "127.65", "80.359"), (0.8, "560.40", "452.56")]:
        s = total_from_fluid(sf, rop_alpha(rho), rop_beta(rho))
        ref(f"p_total(rho = {rho:g})", sum(s[i][i] for i in range(3)) / 3.0, ps)
        ref(f"tau_total(rho = {rho:g})", -s[0][1], ts)
        if rho == 0.5:
            within("tau_total(0.5), other test", -s[0][1], 80.359, 80.359e-5, "test_api_snippet: 80.359 +- 1e-5 rel.")
            within("p_total(0.5), other test", sum(s[i][i] for i in range(3)) / 3.0, 127.65, 127.65e-4,
                   "test_api_snippet: 127.65 +- 1e-4 rel.")

    print("\nFSM critical pressure p_c/Fr, 4.34 (nu_min = 0.5, r = 2, s = 5, nu_max = 0.65)")
    for nu, s in [(0.53, "36.169"), (0.55, "250"), (0.57, "1495.36"), (0.58, "3807.94"), (0.60, "32000"), (0.62, "592593")]:
        ref(f"p_c/Fr({nu:g})", p_c_over_Fr(nu), s)
    within("p_c(0.5), p_c(0.3)", max(p_c_over_Fr(0.5), p_c_over_Fr(0.3)), 0.0, 0.0, "test: both 0")
    print(f"  reduced 4.33 in simple shear: tau/p_c = sin 28.5 deg = {math.sin(math.radians(28.5)):.6f}")
    ratios = [(nu, fsm_full_ratio(nu, 0.7)) for nu in [0.53, 0.55, 0.57, 0.58, 0.6, 0.62]]
    print("  full S&S form at the Lun T, e = 0.7: tau/p_c = "
          + ", ".join(f"{r:.4f} (nu = {nu:g})" for nu, r in ratios))
    within("full S&S tau/p_c at nu = 0.62", fsm_full_ratio(0.62, 0.7), 0.382, 0.001, "test_models: in (0.381, 0.383)")

    print("\nLosert, 4.35-4.36 with eta0 = 1")
    ref("tau(0.45)", losert_tau(0.45), "16.7185")
    ref("tau(0.62)", losert_tau(0.62), "462.421")

    print("\nmu(I), Jop et al. 2006 glass beads (I = |gdot| d / sqrt(P/rho_s))")
    ref("mu_s = tan 20.9 deg", MU_S, "0.381863")
    ref("mu_2 = tan 32.76 deg", MU_2, "0.643468")
    for P, Is, ms in [(0.01, "13.8198", "0.638291"), (0.1, "4.37019", "0.627769"), (1, "1.38198", "0.599526"),
                      (10, "0.437019", "0.541533"), (100, "0.138198", "0.468520")]:
        I, mu, _ = mu_of_I(P)
        ref(f"I(P = {P:g})", I, Is)
        ref(f"mu(P = {P:g})", mu, ms)

    print("\nJop-KT: P = Lun p at the steady T, e = 0.7")
    for nu, Is, ms, ts in [(0.45, "0.728862", "0.571050", "2.05298"), (0.62, "0.207124", "0.493326", "21.9621")]:
        P = ktgf(nu, 0.7, lun_steady_T(nu, 0.7))["p"]
        I, mu, tau = mu_of_I(P)
        ref(f"I(nu = {nu:g})", I, Is)
        ref(f"mu(nu = {nu:g})", mu, ms)
        ref(f"tau(nu = {nu:g})", tau, ts)

    print("\nPTE relaxation rate at the steady T (thesis 4.27 linearised), e = 0.7")
    for nu in [0.45, 0.62]:
        lam = relaxation_rate(nu, 0.7)
        print(f"  nu = {nu:g}: lambda/gdot = {lam:.4g}; explicit Euler stable for dt gdot < {2 / lam:.3f},"
              f" monotone for < {1 / lam:.3f}")
    within("lambda/gdot(0.62), other test", relaxation_rate(0.62, 0.7), 48.0, 0.02 * 48.0,
           "test_ktgf_pte: 48 +- 2 %")

    print("\nTable 4.1 (thesis, e = 0.7): 'PTE solution' vs Eq. 4.28 and the Lun steady state")
    print("  A = 4.28 with S_ijS_ij := gdot^2; B = 4.28 with D:D; C = A with the 1993 K3 (1 for (3e+1)/2);")
    print("  D = Lun steady T; E = D with S:S := gdot^2; D(1.6) = D with alpha_visc = 1.6")
    print("   nu   thesis  A        A - thesis  A/B             B        C          D        E        D(1.6)")
    for nu, Tt in [(0.45, 0.529), (0.53, 0.514), (0.58, 0.508), (0.60, 0.505), (0.62, 0.503)]:
        A, B = algebraic_T(nu, 0.7, "gdot2"), algebraic_T(nu, 0.7)
        C = algebraic_T(nu, 0.7, "gdot2", k3_1993=True)
        Dl, E = lun_steady_T(nu, 0.7), lun_steady_T(nu, 0.7, SS=GDOT ** 2)
        D16 = lun_steady_T(nu, 0.7, alpha_visc=1.6)
        print(f"  {nu:<5g} {Tt:<7g} {A:.5f}  {A - Tt:+.1e}    {A / B:.13f} {B:.5f}  {C:.7f}  {Dl:.5f}  {E:.5f}  {D16:.5f}")
        if abs(A - Tt) > 7e-4 or abs(A / B - 2.0) > 1e-14:
            FAILURES.append(f"Table 4.1 nu = {nu}")
    print("  (test: |A - thesis| <= 7e-4 and A = 2B to 1e-14 in every row)")
    thesis = {0.45: 0.529, 0.53: 0.514, 0.58: 0.508, 0.60: 0.505, 0.62: 0.503}
    worst, nm = min((max(abs(algebraic_T(nu, 0.7, "gdot2", nu_max=k / 1e4) - t) for nu, t in thesis.items()), k / 1e4)
                    for k in range(6300, 6700))
    print(f"  nu_max scanned 0.6300 ... 0.6699: the largest |A - thesis| is smallest at nu_max = {nm:.4f},"
          f" {worst:.1e} > 5e-4, so no nu_max rounds all five rows to the printed digits")
    C45 = algebraic_T(0.45, 0.7, "gdot2", k3_1993=True)
    ref("C(0.45)", C45, "0.51916")
    ref("E(0.45)", lun_steady_T(0.45, 0.7, SS=GDOT ** 2), "0.58657")
    ref("D(alpha_visc 1.6, 0.45)", lun_steady_T(0.45, 0.7, alpha_visc=1.6), "0.31995")

    print()
    if FAILURES:
        print("DIFFERS from the tests: " + "; ".join(FAILURES))
        return 1
    print("every value agrees with the tests to the tolerance they assert")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
