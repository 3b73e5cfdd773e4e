// rheodem/measure/oscillation.hpp — the first-harmonic response to an oscillatory strain
// γ(t) = γ0 sin(ω t) (the granular LAOS protocol, boundary::lees_edwards::oscillate):
//   τ(t) ≈ γ0 [G' sin(ω t) + G'' cos(ω t)],
//   G' = (2/(γ0 T)) ∫ τ sin(ω t) dt   (storage modulus: in phase with the strain),
//   G'' = (2/(γ0 T)) ∫ τ cos(ω t) dt  (loss modulus: in phase with the rate),
// over T a whole number of periods, from samples at equal intervals (the sums are then exact for
// any signal made of harmonics of ω up to half the sampling rate). The largest |γ| seen is kept
// as the measured strain amplitude.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "rheodem/core/error.hpp"

namespace rheodem::measure {

struct first_harmonic {
  double amplitude = 0, omega = 0;  // γ0, ω
  double sum_sin = 0, sum_cos = 0;  // Σ τ sin ωt, Σ τ cos ωt
  std::size_t samples = 0;
  double strain_max = 0;            // the largest |γ| seen

  first_harmonic() = default;
  first_harmonic(double gamma0, double w) : amplitude(gamma0), omega(w) {
    rheodem::detail::require_positive("oscillation amplitude", gamma0);
    rheodem::detail::require_positive("oscillation frequency", w);
  }
  /// One sample: the shear stress τ at time t (since the oscillation started), the strain then.
  void add(double t, double tau, double strain) noexcept {
    sum_sin += tau * std::sin(omega * t);
    sum_cos += tau * std::cos(omega * t);
    strain_max = std::max(strain_max, std::abs(strain));
    ++samples;
  }
  double storage_modulus() const noexcept { return samples ? 2 * sum_sin / (amplitude * samples) : 0.0; }
  double loss_modulus() const noexcept { return samples ? 2 * sum_cos / (amplitude * samples) : 0.0; }
};

}  // namespace rheodem::measure
