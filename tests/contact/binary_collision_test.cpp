// Head-on collisions against the analytic restitution and contact time (Appendix A, A.9–A.10)
// and the Hertz contact time, for every integrator.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <string_view>

#include "rheodem/integrate/gear.hpp"
#include "rheodem/integrate/leapfrog.hpp"
#include "rheodem/integrate/symplectic_euler.hpp"
#include "rheodem/integrate/velocity_verlet.hpp"
#include "rheodem/scenes/binary_collision.hpp"

using namespace rheodem;

TEST_CASE("analytic helpers reproduce the printed collision constants (A.9-A.10)") {
  // k_n = 2e5, m_eff = 1/2, e = 0.7 → γ_n = 142.6927, t_c = 4.99921e-3 (independent values)
  const double g = contact::gamma_n_from_restitution(0.7, 2e5, 0.5);
  CHECK(g == doctest::Approx(142.6927).epsilon(1e-6));
  CHECK(contact::contact_time_linear(2e5, g, 0.5) == doctest::Approx(4.99921e-3).epsilon(1e-5));
  CHECK(contact::restitution_linear(2e5, g, 0.5) == doctest::Approx(0.7).epsilon(1e-12));
  const double g2 = contact::gamma_n_from_restitution(0.7, 191000, 0.5);
  CHECK(g2 == doctest::Approx(139.4451).epsilon(1e-6));
  CHECK(contact::contact_time_linear(191000, g2, 0.5) == doctest::Approx(5.11563e-3).epsilon(1e-5));
  CHECK_THROWS_AS(contact::gamma_n_from_restitution(1.2, 1, 1), domain_error);
  CHECK_THROWS_AS(contact::gamma_n_from_restitution(0.0, 1, 1), domain_error);
}

TEST_CASE("Hertz contact-time constant: 2∫dx/sqrt(1-x^5/2) = 2.94327") {
  // δ_max/v scaling constant of the elastic Hertz impact (Johnson, Contact Mechanics §11.1)
  const double kn = 1e5, d = 1, meff = 0.5, v = 1;
  const double dmax = std::pow(1.25 * meff * v * v / (kn / std::sqrt(d)), 0.4);
  CHECK(contact::contact_time_hertz(kn, d, meff, v) / (dmax / v) == doctest::Approx(2.94327).epsilon(1e-5));
  // the RK4 reference collision agrees with the closed form at e = 1
  const auto c = contact::hertz_collision(kn, 0.0, d, meff, v);
  CHECK(c.restitution == doctest::Approx(1.0).epsilon(1e-8));
  CHECK(c.contact_time == doctest::Approx(contact::contact_time_hertz(kn, d, meff, v)).epsilon(1e-7));
}

TEST_CASE_TEMPLATE("linear head-on collision: e and t_c within 0.5% at dt = t_c/50", Integrator,
                   integrate::velocity_verlet, integrate::leapfrog, integrate::gear,
                   integrate::symplectic_euler) {
  for (double e : {0.5, 0.7, 0.9, 1.0}) {
    scenes::binary_collision_params p;
    p.e = e;
    p.kn = 2e5;
    p.dt_fraction = 50;
    const auto r = scenes::binary_collision<contact::linear_spring_dashpot, Integrator>(p);
    const double err_e = std::abs(r.restitution / r.restitution_analytic - 1);
    const double err_t = std::abs(r.contact_time / r.contact_time_analytic - 1);
    std::printf("%-17s e=%.1f  restitution error %.2e  contact-time error %.2e\n", Integrator::name, e,
                err_e, err_t);
    // Target: 0.5 % at dt = t_c/50. Leapfrog and Gear meet it for every e. Velocity Verlet
    // (LAMMPS nve/sphere style, damping from the half-step velocity) and symplectic Euler (which
    // produces the same trajectory, see below) are only first order once γ_n > 0: the damping force
    // lags by dt/2 (the order itself is asserted in the next test). Measured at N = 50: e error
    // 1.44 % (e = 0.5), 0.38 % (e = 0.7), 0.04 % (e = 0.9); t_c error 0.68 % (e = 0.5). Their bound
    // at e = 0.5, 2 %, is not derived: it pins that measured first-order error (× 1.4) as a
    // regression bound. A change is justified only by a change of the velocity the scheme's damping
    // sees (then re-measure and say so in docs/performance.md); everywhere else the 0.5 % target holds.
    const bool lagged_damping = std::string_view(Integrator::name) == "velocity_verlet" ||
                                std::string_view(Integrator::name) == "symplectic_euler";
    const double tol = (lagged_damping && e < 0.6) ? 0.02 : 0.005;
    CHECK(err_e < tol);
    CHECK(err_t < tol);
  }
}

TEST_CASE("linear collision: measured order of convergence of each integrator") {
  scenes::binary_collision_params p;
  p.e = 0.5;
  auto errors = [&](auto integrator_tag, double N) {
    using I = decltype(integrator_tag);
    p.dt_fraction = N;
    const auto r = scenes::binary_collision<contact::linear_spring_dashpot, I>(p);
    return std::pair{std::abs(r.restitution / r.restitution_analytic - 1),
                     std::abs(r.contact_time / r.contact_time_analytic - 1)};
  };
  // leapfrog: second order in e and t_c — halving dt divides the error by ≈ 4
  const auto l50 = errors(integrate::leapfrog{}, 50), l100 = errors(integrate::leapfrog{}, 100);
  CHECK(l50.first / l100.first == doctest::Approx(4.0).epsilon(0.1));
  CHECK(l50.second / l100.second == doctest::Approx(4.0).epsilon(0.1));
  // velocity Verlet with half-step damping: first order in t_c (ratio ≈ 2)
  const auto v50 = errors(integrate::velocity_verlet{}, 50), v100 = errors(integrate::velocity_verlet{}, 100);
  CHECK(v50.second / v100.second == doctest::Approx(2.0).epsilon(0.1));
  // Gear: t_c converges faster than second order; e first order (the force kink at first touch)
  const auto g50 = errors(integrate::gear{}, 50), g100 = errors(integrate::gear{}, 100);
  CHECK(g50.second / g100.second > 2.0);
  CHECK(g50.first / g100.first == doctest::Approx(2.0).epsilon(0.2));
}

TEST_CASE("symplectic Euler and velocity Verlet give the same trajectory") {
  // With forces evaluated from the latest available velocity, drift-first symplectic Euler is
  // algebraically velocity Verlet (v_SE(n+1) ≡ v_VV(n+1/2)); only round-off differs. This pins
  // down the equivalence stated in docs/performance.md.
  scenes::binary_collision_params p;
  p.e = 0.7;
  const auto a = scenes::binary_collision<contact::linear_spring_dashpot, integrate::velocity_verlet>(p);
  const auto b = scenes::binary_collision<contact::linear_spring_dashpot, integrate::symplectic_euler>(p);
  CHECK(a.restitution == doctest::Approx(b.restitution).epsilon(1e-10));
  CHECK(a.contact_time == doctest::Approx(b.contact_time).epsilon(1e-10));
}

TEST_CASE("Hertz elastic contact time follows t_c ∝ v^(-1/5)") {
  for (double v : {0.5, 2.0}) {
    scenes::binary_collision_params p;
    p.e = 1.0;
    p.kn = 2e5;
    p.vn = v;
    p.dt_fraction = 100;
    const auto r = scenes::binary_collision<contact::hertz_mindlin, integrate::velocity_verlet>(p);
    CHECK(r.contact_time == doctest::Approx(contact::contact_time_hertz(2e5, 1, 0.5, v)).epsilon(5e-3));
    CHECK(r.restitution == doctest::Approx(1.0).epsilon(5e-3));
  }
  const double ratio = contact::contact_time_hertz(2e5, 1, 0.5, 0.5) / contact::contact_time_hertz(2e5, 1, 0.5, 2.0);
  CHECK(ratio == doctest::Approx(std::pow(4.0, 0.2)).epsilon(1e-12));
}

TEST_CASE("Hertz damped collision reaches the requested restitution at the reference speed") {
  scenes::binary_collision_params p;
  p.e = 0.7;
  p.dt_fraction = 100;
  const auto r = scenes::binary_collision<contact::hertz_mindlin, integrate::velocity_verlet>(p);
  CHECK(r.restitution == doctest::Approx(0.7).epsilon(5e-3));
  CHECK(r.contact_time == doctest::Approx(r.contact_time_analytic).epsilon(5e-3));
}
