// rheodem/core/units.hpp — reduced units and the two scalings of the thesis (thesis Table 3.1; docs/physics.md Conventions).
//
// Inside the library every quantity is in reduced units: lengths in particle diameters d, masses
// in particle masses m. Time (and with it velocity, stress, stiffness) is scaled either by gravity
// (t0 = sqrt(d/g), stress m g / d²) or by the shear rate (t0 = 1/γ̇, stress m γ̇² / d). These
// helpers convert at the API edge; they never appear in hot loops.
#pragma once

#include <cmath>
#include <numbers>

#include "rheodem/core/error.hpp"

namespace rheodem::units {

/// Solid density of a sphere of unit diameter and unit mass: m / (π d³ / 6) = 6/π.
inline constexpr double unit_sphere_density = 6.0 / std::numbers::pi;

/// A time/stress scaling: the unit of time, and the derived units of velocity, force, stress and
/// stiffness, for particles of diameter d and mass m.
struct scaling {
  double d = 1, m = 1, t0 = 1;
  double velocity() const noexcept { return d / t0; }
  double force() const noexcept { return m * d / (t0 * t0); }
  double stress() const noexcept { return m / (d * t0 * t0); }
  double stiffness() const noexcept { return m / (t0 * t0); }
  double rate() const noexcept { return 1.0 / t0; }
};

/// Gravity scaling (Couette slice): t0 = sqrt(d/g), stress m g / d².
inline scaling gravity_scaling(double d, double m, double g) {
  detail::require_positive("d", d);
  detail::require_positive("m", m);
  detail::require_positive("g", g);
  return {d, m, std::sqrt(d / g)};
}

/// Shear scaling (homogeneous shear): t0 = 1/γ̇, stress m γ̇² / d.
inline scaling shear_scaling(double d, double m, double gdot) {
  detail::require_positive("d", d);
  detail::require_positive("m", m);
  detail::require_positive("shear rate", gdot);
  return {d, m, 1.0 / gdot};
}

/// Dimensionless stiffness k* = k_n / (ρ_s d³ γ̇²) (thesis §3–4; ρ_s the solid density).
inline double kstar(double kn, double rho_s, double d, double gdot) {
  detail::require_positive("kn", kn);
  detail::require_positive("rho_s", rho_s);
  detail::require_positive("d", d);
  detail::require_positive("shear rate", gdot);
  return kn / (rho_s * d * d * d * gdot * gdot);
}

/// Inverse of kstar: k_n = k* ρ_s d³ γ̇².
inline double kn_from_kstar(double kstar_value, double rho_s, double d, double gdot) {
  detail::require_positive("kstar", kstar_value);
  detail::require_positive("rho_s", rho_s);
  detail::require_positive("d", d);
  detail::require_positive("shear rate", gdot);
  return kstar_value * rho_s * d * d * d * gdot * gdot;
}

/// Shear rate that gives a chosen k* for a fixed k_n (what the homogeneous-shear sweeps vary).
inline double gdot_from_kstar(double kn, double kstar_value, double rho_s = unit_sphere_density,
                              double d = 1) {
  detail::require_positive("kn", kn);
  detail::require_positive("kstar", kstar_value);
  return std::sqrt(kn / (kstar_value * rho_s * d * d * d));
}

/// Sphere volume fraction of N spheres of diameter d in volume V.
inline double solid_fraction(double n, double d, double volume) {
  return n * std::numbers::pi * d * d * d / 6.0 / volume;
}

}  // namespace rheodem::units
