// The shear protocols beyond steady simple shear: a box whose height follows a target normal
// stress (scenes/pressure_control.hpp) and oscillatory shear γ(t) = γ0 sin ωt
// (boundary::lees_edwards::oscillate), with the first-harmonic moduli (measure/oscillation.hpp).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "rheodem/boundary/lees_edwards.hpp"
#include "rheodem/measure/block_average.hpp"
#include "rheodem/measure/oscillation.hpp"
#include "rheodem/measure/sampler.hpp"
#include "rheodem/neighbor/brute_force.hpp"
#include "rheodem/run.hpp"
#include "rheodem/scenes/homogeneous_shear.hpp"
#include "rheodem/scenes/pressure_control.hpp"

using namespace rheodem;

namespace {
using sim_t = simulation<contact::linear_spring_dashpot, boundary::lees_edwards>;
}

TEST_CASE("pressure-controlled shear reaches and holds the target sigma_yy, and the list stays complete") {
  scenes::homogeneous_shear_params hp;
  hp.box = 6;
  hp.nu = 0.55;  // a start away from the target's solid fraction: the box must compact
  hp.mu = 0.5;
  sim_t s;
  scenes::setup_homogeneous_shear(s, hp);
  s.initialize();
  const scenes::pressure_control pc{200.0, 0.5};
  measure::sampler<sim_t> sample;
  std::vector<double> syy, nu;
  const std::uint64_t every = 10;
  const double L0 = s.box.length().y;
  int checks = 0;
  auto observe = sample_every(every, [&](const sim_t& x) {
    const auto& snap = sample(x);
    if (x.box.strain > 4) {  // after the transient: the averaging window
      syy.push_back(snap.box.stress.total()(1, 1));
      nu.push_back(snap.box.solid_fraction());
    }
    if (x.step % 500 == 0) {  // the deforming box never hides a touching pair from the list
      std::size_t listed = 0;
      for (const auto& r : x.records) listed += r.touching;
      REQUIRE(listed == neighbor::brute_force_pairs(x.parts, x.box, 0.0).size());
      ++checks;
    }
    pc.update(s, snap.box.stress.total()(1, 1), static_cast<double>(every) * x.dt);
  });
  const auto steps = static_cast<std::uint64_t>(std::ceil(10.0 / s.dt));
  run(s, steps, observe);
  const auto mean = measure::mean_with_error(syy);
  MESSAGE("sigma_yy = " << mean.value << " +- " << mean.error << " (target 200), nu = "
                        << measure::mean_with_error(nu).value << ", height " << L0 << " -> " << s.box.length().y);
  CHECK(std::abs(mean.value - pc.target) < 3 * mean.error);  // held within its standard error
  CHECK(mean.error < 0.05 * pc.target);                      // and the test can fail
  CHECK(s.box.length().y < L0);                              // it compacted to get there
  CHECK(checks > 10);
  // the volume the sampler divides by is the current one: ν = N V_p / V(t)
  double vp = 0;
  for (double a : s.parts.radius) vp += 4.0 / 3.0 * std::numbers::pi * a * a * a;
  CHECK(sample(s).box.solid_fraction() == doctest::Approx(vp / s.box.volume()).epsilon(1e-12));
}

TEST_CASE("oscillatory shear: the strain is gamma0 sin(omega t), the images follow it, every rate is the step's") {
  scenes::homogeneous_shear_params hp;
  hp.box = 5;
  hp.nu = 0.5;
  sim_t s;
  scenes::setup_homogeneous_shear(s, hp);
  const double g0 = 0.3, w = 2.0;
  s.box.oscillate(g0, w, s.dt);
  s.initialize();
  double worst = 0, strain_max = 0, worst_rate = 0;
  const double Lx = s.box.length().x, Ly = s.box.length().y;
  double offset_unfolded = 0;
  for (int k = 0; k < 20000; ++k) {
    const double before = s.box.strain, rate = s.box.shear_rate();
    const double off0 = s.box.offset;
    s.advance();
    worst = std::max(worst, std::abs(s.box.strain - g0 * std::sin(w * s.time)));
    // the rate the step drifted with is the strain's increment over it (images and particles agree)
    worst_rate = std::max(worst_rate, std::abs(rate * s.dt - (s.box.strain - before)));
    double d = s.box.offset - off0;  // the offset moves with the strain (folded by multiples of L_x)
    d -= Lx * std::round(d / Lx);
    offset_unfolded += d;
    strain_max = std::max(strain_max, std::abs(s.box.strain));
  }
  CHECK(worst < 1e-14);
  CHECK(worst_rate < 1e-14);
  CHECK(offset_unfolded == doctest::Approx(s.box.strain * Ly).epsilon(1e-9));
  // 20000 steps of dt ≈ 1e-4 cover about a third of a period at ω = 2: the peak γ0 was passed
  CHECK(strain_max == doctest::Approx(g0).epsilon(1e-6));
}

TEST_CASE("first-harmonic moduli of a known response") {
  // τ(t) = γ0 [G' sin ωt + G'' cos ωt] + a third harmonic and a constant, sampled evenly over 4
  // whole periods: the sums return G' and G'' (the other parts are orthogonal over whole periods)
  const double g0 = 0.2, w = 3.0, Gs = 17.5, Gl = 4.25;
  measure::first_harmonic h(g0, w);
  const int per_period = 200, periods = 4;
  for (int k = 0; k < per_period * periods; ++k) {
    const double t = (k + 0.5) * 2 * std::numbers::pi / w / per_period;
    const double tau = g0 * (Gs * std::sin(w * t) + Gl * std::cos(w * t)) + 0.7 * std::sin(3 * w * t) + 2.0;
    h.add(t, tau, g0 * std::sin(w * t));
  }
  CHECK(h.storage_modulus() == doctest::Approx(Gs).epsilon(1e-10));
  CHECK(h.loss_modulus() == doctest::Approx(Gl).epsilon(1e-10));
  CHECK(h.strain_max == doctest::Approx(g0).epsilon(1e-4));
  CHECK_THROWS_AS(measure::first_harmonic(0.0, 1.0), domain_error);
}
