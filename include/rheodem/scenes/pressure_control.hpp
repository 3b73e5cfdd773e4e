// rheodem/scenes/pressure_control.hpp — homogeneous shear at imposed normal stress: the box height
// follows a target σ_yy (the protocol of the μ(I) literature, da Cruz et al. 2005, where a wall
// of imposed pressure confines the flow; here the Lees–Edwards box itself dilates or compacts).
//
// At every update (a sampling step, with the box stress measured there) the height is scaled by
//   f = 1 + clamp((σ_yy − P)/(P τ_p) Δt, ±max_step)
// about the box centre, the particles' heights with it (boundary::lees_edwards::scale_height):
// a first-order relaxation of ln L_y towards the height at which ⟨σ_yy⟩ = P, over τ_p. τ_p is in
// the scene's time unit (1/γ̇: strain units); the default, one strain unit, keeps the box
// quasi-static against the shear (its height changes slowly compared with the contact network),
// and max_step bounds a single update near jamming, where σ_yy changes by a factor with a small
// change of ν. The solid fraction is then a measurement (ν and its error), not a setting, and the
// inertial number I = γ̇ d sqrt(ρ_s/P) is set by the target.
#pragma once

#include <algorithm>
#include <cmath>

#include "rheodem/core/error.hpp"

namespace rheodem::scenes {

struct pressure_control {
  double target = 0;       // P: the σ_yy to hold (compression positive)
  double relaxation = 1;   // τ_p (scene time units)
  double max_step = 2e-3;  // largest relative height change of one update

  void validate() const {
    rheodem::detail::require_positive("target pressure", target);
    rheodem::detail::require_positive("pressure relaxation time", relaxation);
    rheodem::detail::require_open("pressure max_step", max_step, 0.0, 0.5);
  }
  /// The height factor for a measured σ_yy, interval Δt after the previous update.
  double factor(double sigma_yy, double interval) const {
    const double rate = (sigma_yy - target) / (target * relaxation);
    return 1 + std::clamp(rate * interval, -max_step, max_step);
  }
  /// Apply one update to a simulation whose boundary can scale its height (lees_edwards).
  template <class Sim>
  void update(Sim& s, double sigma_yy, double interval) const {
    s.box.scale_height(factor(sigma_yy, interval), s.parts);
  }
};

/// The inertial number I = γ̇ d sqrt(ρ_s / P), with its standard error from that of P.
struct inertial_number_estimate {
  double value, error;
};
inline inertial_number_estimate inertial_number(double gdot, double d, double rho_s, double p, double p_err) {
  const double I = std::abs(gdot) * d * std::sqrt(rho_s / p);
  return {I, 0.5 * I * p_err / p};
}

}  // namespace rheodem::scenes
