// Energy audit (measure/energy.hpp): the elastic frictionless gas conserves energy with an error
// ∝ dt² (velocity Verlet); with damping, friction, shear and walls the balance
// W_boundaries = ΔE + D closes with a residual ∝ dt² (the trapezoid rule against velocity
// Verlet's exact kinetic-energy identity, see energy.hpp).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rheodem/boundary/periodic_box.hpp"
#include "rheodem/core/packing.hpp"
#include "rheodem/core/parallel.hpp"
#include "rheodem/core/rng.hpp"
#include "rheodem/integrate/velocity_verlet.hpp"
#include "rheodem/measure/energy.hpp"
#include "reliability/scenes.hpp"

using namespace rheodem;

namespace {

template <class Law>
using gas_sim = simulation<Law, boundary::periodic_box, integrate::velocity_verlet, features<scene_features{.track_age = false}>>;

/// A granular gas at ν = 0.3 in a 6 d periodic box, unit-variance velocities, k_n = 1e4.
template <class Sim>
void setup_gas(Sim& s, double e, double dt_fraction) {
  const double L = 6;
  s.box = boundary::periodic_box({0, 0, 0}, {L, L, L});
  packing_params pp;
  pp.solid_fraction = 0.3;
  pp.seed = 11;
  s.parts = make_packing(s.box, pp);
  s.contact.kn = 1e4;
  s.contact.gamma_n = e < 1 ? contact::gamma_n_from_restitution(e, s.contact.kn, 0.5) : 0.0;
  const counter_rng rng(5, 2);
  for (std::size_t i = 0; i < s.parts.size(); ++i)
    s.parts.velocity[i] = {rng.normal(3 * i), rng.normal(3 * i + 1), rng.normal(3 * i + 2)};
  s.dt = s.collision_time() / dt_fraction;
}

/// Max |E(t) − E(0)| / E(0) of the elastic gas over a fixed time.
double elastic_drift(double dt_fraction, double t_end) {
  gas_sim<contact::linear_frictionless> s;
  setup_gas(s, 1.0, dt_fraction);
  s.initialize();
  const double e0 = measure::energy(s).mechanical();
  double sum = 0;
  const auto steps = static_cast<long>(std::lround(t_end / s.dt));
  for (long k = 0; k < steps; ++k) {
    s.advance();
    sum += std::abs(measure::energy(s).mechanical() - e0) / e0;
  }
  return sum / steps;
}

/// Run an audited simulation for a fixed time; returns the audit.
template <class Sim, class Setup>
measure::energy_audit<Sim> audited_run(Setup setup, double t_end) {
  Sim s;
  setup(s);
  s.template advance<true>();
  measure::energy_audit<Sim> audit;
  audit.start(s);
  const auto steps = static_cast<long>(std::lround(t_end / s.dt));
  for (long k = 1; k < steps; ++k) {
    s.template advance<true>();
    audit.after_step(s);
  }
  return audit;
}

}  // namespace

TEST_CASE("elastic frictionless gas: energy error shrinks with dt faster than first order (velocity Verlet)") {
  parallel::set_threads(1);
  const double e25 = elastic_drift(25, 0.5), e50 = elastic_drift(50, 0.5), e100 = elastic_drift(100, 0.5);
  MESSAGE("time-mean |dE|/E0 at dt = t_c/25, /50, /100: " << e25 << ", " << e50 << ", " << e100 << "; ratios "
                                                          << e25 / e50 << ", " << e50 / e100);
  CHECK(e25 < 1e-3);
  // Measured ratios 3.38 and 3.03 (order 1.6–1.75), not the 4 of smooth forces: the force has a
  // kink at each contact onset/end, which falls between steps, and the error made in that step
  // does not follow the smooth-force expansion. The bounds separate the scheme clearly from a
  // first-order one (ratio 2) and from an unexpectedly better one (> 4.4); see docs/reliability.md.
  CHECK(e25 / e50 > 2.6);
  CHECK(e25 / e50 < 4.4);
  CHECK(e50 / e100 > 2.6);
  CHECK(e50 / e100 < 4.4);
}

TEST_CASE("damped gas: the balance closes, residual ~ dt^2") {
  parallel::set_threads(1);
  using Sim = gas_sim<contact::linear_frictionless>;
  const auto run = [](double N) {
    return audited_run<Sim>([N](Sim& s) { setup_gas(s, 0.7, N); }, 0.5);
  };
  const auto a = run(25), b = run(50);
  const double lost = a.initial().kinetic - a.current().kinetic;
  MESSAGE("damped: D_n = " << a.dissipated_normal() << ", KE lost " << lost << ", residual " << a.residual() << " / "
                           << b.residual() << " ratio " << a.residual() / b.residual());
  CHECK(a.dissipated_normal() > 0.2 * a.initial().kinetic);  // the test must dissipate a lot
  // the residual is O((dt/t_c)²) relative to the energy turned over: measured 1.43 D_n (dt/t_c)²
  // (residual −0.191 at t_c/25); bound ~3× that (see the sheared test below)
  CHECK(std::abs(a.residual()) < 4 * a.dissipated_normal() / (25.0 * 25.0));
  // second order: a ratio of 4 for t_c/25 → t_c/50 (measured 3.58–3.94); the window 2.8–5.2 is
  // an order between 1.5 and 2.4 — contact onsets and ends fall differently on the two step grids,
  // which adds a little first-order noise. A first-order balance (ratio 2) fails it.
  CHECK(std::abs(a.residual() / b.residual()) == doctest::Approx(4.0).epsilon(0.3));
}

TEST_CASE("sheared frictional Lees-Edwards box: shear work = dE + dissipation") {
  parallel::set_threads(1);
  using Sim = testing::sheared_sim<integrate::velocity_verlet>;
  const auto run = [](double N) {
    return audited_run<Sim>(
        [N](Sim& s) {
          testing::setup_small_shear(s);
          s.dt = s.collision_time() / N;
        },
        0.3);
  };
  const auto a = run(25), b = run(50);
  MESSAGE("shear: W = " << a.shear_work() << ", D_n = " << a.dissipated_normal() << ", D_t = " << a.dissipated_tangential()
                        << ", residual " << a.residual() << " / " << b.residual() << " ratio " << a.residual() / b.residual());
  CHECK(a.shear_work() > 0);  // −γ̇ V σ_yx > 0: the shear feeds energy in
  CHECK(a.dissipated_normal() > 0);
  CHECK(a.dissipated_tangential() > 0);
  // measured |residual| = 0.094 W (dt/t_c)² (W = 3733, residual −0.561 at t_c/25). The bound is 3×
  // that: the run is deterministic, so the margin only covers builds that round differently
  // (FMA in a -march=native build; other compilers). A wrong sign of the SLLOD or streaming term
  // leaves the balance open by far more (mutation check: scripts/mutation_check.py).
  CHECK(std::abs(a.residual()) < 0.3 * a.shear_work() / (25.0 * 25.0));
  // second order: a ratio of 4 for t_c/25 → t_c/50 (measured 3.58–3.94); the window 2.8–5.2 is
  // an order between 1.5 and 2.4 — contact onsets and ends fall differently on the two step grids,
  // which adds a little first-order noise. A first-order balance (ratio 2) fails it.
  CHECK(std::abs(a.residual() / b.residual()) == doctest::Approx(4.0).epsilon(0.3));
}

TEST_CASE("walled box with gravity and a moving wall: wall work + potential energy balance") {
  parallel::set_threads(1);
  using Sim = testing::walled_sim<integrate::velocity_verlet>;
  const auto run = [](double N) {
    return audited_run<Sim>(
        [N](Sim& s) {
          testing::setup_walled(s);
          s.dt = s.collision_time() / N;
        },
        0.5);
  };
  const auto a = run(25), b = run(50);
  MESSAGE("walls: W = " << a.wall_work() << ", dE_grav = " << a.current().gravitational - a.initial().gravitational
                        << ", D_n = " << a.dissipated_normal() << ", D_t = " << a.dissipated_tangential() << ", residual "
                        << a.residual() << " / " << b.residual() << " ratio " << a.residual() / b.residual());
  CHECK(a.dissipated_normal() > 0);
  // measured |residual| = 0.50 D (dt/t_c)² (D = 1059, residual −0.846 at t_c/25); bound 3× that,
  // for the reason given in the sheared test above
  CHECK(std::abs(a.residual()) < 1.5 * a.dissipated() / (25.0 * 25.0));
  // second order: a ratio of 4 for t_c/25 → t_c/50 (measured 3.58–3.94); the window 2.8–5.2 is
  // an order between 1.5 and 2.4 — contact onsets and ends fall differently on the two step grids,
  // which adds a little first-order noise. A first-order balance (ratio 2) fails it.
  CHECK(std::abs(a.residual() / b.residual()) == doctest::Approx(4.0).epsilon(0.3));
}
