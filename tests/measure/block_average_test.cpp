// Block averaging, ratio errors and the steady-state test on synthetic series with known answers.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "rheodem/core/rng.hpp"
#include "rheodem/measure/block_average.hpp"

using namespace rheodem;

namespace {
// x_t = φ x_{t−1} + ε_t, ε ~ N(0, 1), started from the stationary distribution.
std::vector<double> ar1(std::size_t n, double phi, std::uint64_t seed, double mean = 0) {
  const counter_rng rng(seed, 1);
  std::vector<double> x(n);
  double v = rng.normal(0) / std::sqrt(1 - phi * phi);
  for (std::size_t t = 0; t < n; ++t) {
    v = phi * v + rng.normal(t + 1);
    x[t] = mean + v;
  }
  return x;
}
}  // namespace

TEST_CASE("blocking recovers the analytic standard error of an AR(1) mean") {
  // Var(x̄) = σ_x² (1 + φ)/(1 − φ) / N with σ_x² = 1/(1 − φ²), i.e. SE = 1/((1 − φ) sqrt N) for
  // large N (the O(1/N²) correction is < 1e-4 relative here).
  const std::size_t N = 1 << 20;
  for (double phi : {0.0, 0.5, 0.9}) {
    CAPTURE(phi);
    double worst = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const auto r = measure::blocking(ar1(N, phi, seed));
      const double exact = 1 / ((1 - phi) * std::sqrt(double(N)));
      CHECK(r.converged);
      worst = std::max(worst, std::abs(r.error / exact - 1));
      // The estimate at the chosen level has relative error 1/sqrt(2(n_k − 1)) (χ² of n_k − 1
      // degrees of freedom) plus the truncation bias of blocks of finite length b,
      // ≈ φ/((1 − φ²)·... ) ~ τ/b; we allow 4 statistical σ plus 3 %.
      const auto& lv = r.levels[r.level];
      CHECK(std::abs(r.error / exact - 1) < 4 * lv.error_of_error / lv.error + 0.03);
      // the naive (level-0) error underestimates by sqrt((1 − φ)/(1 + φ))
      CHECK(r.levels[0].error / exact == doctest::Approx(std::sqrt(1 / (1 - phi * phi)) * (1 - phi)).epsilon(0.01));
    }
    CAPTURE(worst);
    CHECK(worst < 0.1);
  }
}

TEST_CASE("fixed blocks agree with blocking on a long AR(1) series") {
  const auto x = ar1(1 << 18, 0.8, 9);
  const double exact = 1 / (0.2 * std::sqrt(double(x.size())));
  const auto fb = measure::fixed_block(x, 64);  // blocks of 4096 ≫ τ ≈ 9: bias < 0.5 %
  // 64 blocks: relative statistical error 1/sqrt(126) ≈ 9 %; allow 3σ.
  CHECK(fb.error / exact == doctest::Approx(1).epsilon(0.27));
  CHECK_THROWS_AS(measure::fixed_block(x, 1), domain_error);
}

TEST_CASE("ratio of means: value and delta-method error") {
  // a_t = 2 b_t exactly: R = 2 with zero error; b_t = 3 + AR(1), a_t = R b_t + independent AR(1).
  auto b = ar1(1 << 16, 0.5, 2, 3.0);
  std::vector<double> a(b.size());
  for (std::size_t t = 0; t < b.size(); ++t) a[t] = 2 * b[t];
  const auto r0 = measure::ratio_of_means(a, b);
  CHECK(r0.value == doctest::Approx(2).epsilon(1e-14));
  CHECK(r0.error < 1e-12);
  const auto noise = ar1(b.size(), 0.5, 3);
  for (std::size_t t = 0; t < b.size(); ++t) a[t] = 2 * b[t] + noise[t];
  const auto r1 = measure::ratio_of_means(a, b);
  // SE(R) = SE(noise mean)/b̄ = 1/((1 − φ) sqrt N)/3
  const double exact = 1 / (0.5 * std::sqrt(double(b.size()))) / 3;
  CHECK(r1.error / exact == doctest::Approx(1).epsilon(0.15));
  CHECK(std::abs(r1.value - 2) < 4 * exact);
  // a ratio with no denominator (an order parameter with no contact in any sample) is undefined:
  // NaN with a NaN error (null in the JSON), never 0 ± 0
  const std::vector<double> zeros(100, 0.0);
  const auto r2 = measure::ratio_of_means(zeros, zeros);
  CHECK(std::isnan(r2.value));
  CHECK(std::isnan(r2.error));
  const auto r3 = measure::ratio_of_means(std::vector<double>{}, std::vector<double>{});
  CHECK(std::isnan(r3.value));
}

TEST_CASE("steady-state detector: flags a ramp and a relaxing transient, accepts a stationary series") {
  const auto x = ar1(20000, 0.9, 4, 1.0);
  CHECK(measure::steady_state(x).steady);
  CHECK(measure::steady_state_start(x) == 0);
  // a ramp of total rise 2 over AR(1) noise (SE of a half's mean ≈ 0.1): halves differ by 1 ≈ 7 SE of the difference
  auto ramp = x;
  for (std::size_t t = 0; t < ramp.size(); ++t) ramp[t] += 2.0 * t / ramp.size();
  const auto rr = measure::steady_state(ramp);
  CAPTURE(rr.z);
  CHECK_FALSE(rr.steady);
  CHECK(measure::steady_state_start(ramp) > 0);
  // an exponential transient (decay time 600 samples, 3 % of the series; mean excess of the first
  // half 1.2 ≈ 8 SE of the difference): steady once its first 1/8 (4 decay times) is discarded
  auto relax = x;
  for (std::size_t t = 0; t < relax.size(); ++t) relax[t] += 20.0 * std::exp(-double(t) / 600);
  CHECK_FALSE(measure::steady_state(relax).steady);
  const auto s0 = measure::steady_state_start(relax);
  CHECK(s0 == relax.size() / 8);
}
