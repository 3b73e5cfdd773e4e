// rheodem/measure/snapshot.hpp — what one sampling step measures, for the whole box and per slab.
//
// Stress convention (docs/physics.md Conventions: pressure tensor, compression positive):
//   σ = (1/V) [ Σ_i m_i v'_i ⊗ v'_i  +  Σ_contacts r_ij ⊗ F_ij ],
// r_ij = x_i − x_j(image) as used by the force loop (Lees–Edwards image offset included), F_ij the
// force on i from j. Shear stress τ = −σ_xy, effective friction μ_eff = τ/σ_yy.
// Only particle–particle contacts enter the bulk virial: a particle–wall contact is an external
// force on the granular body; it is measured as the wall force (simulation::wall_force), and the
// wall stress is that force over the wall area.
//
// Solidlike/fluidlike split: a contact's virial goes to the solidlike part if it is enduring
// (measure/order_parameter.hpp), to the fluidlike part otherwise; the kinetic part is split by the
// rule of sampler_options::kinetic (see measure/sampler.hpp). The parts are accumulated
// independently of the totals, so "solidlike + fluidlike = total" is a real check (to round-off).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "rheodem/core/vec3.hpp"

namespace rheodem::measure {

/// Stress parts of one region (already divided by the region's volume).
struct stress_parts {
  mat3 kinetic, contact;
  mat3 kinetic_solid, kinetic_fluid;
  mat3 contact_solid, contact_fluid;

  mat3 total() const noexcept { return kinetic + contact; }
  mat3 solidlike() const noexcept { return kinetic_solid + contact_solid; }
  mat3 fluidlike() const noexcept { return kinetic_fluid + contact_fluid; }
  stress_parts& operator+=(const stress_parts& o) noexcept {
    kinetic += o.kinetic; contact += o.contact;
    kinetic_solid += o.kinetic_solid; kinetic_fluid += o.kinetic_fluid;
    contact_solid += o.contact_solid; contact_fluid += o.contact_fluid;
    return *this;
  }
  stress_parts& operator*=(double s) noexcept {
    kinetic *= s; contact *= s; kinetic_solid *= s; kinetic_fluid *= s; contact_solid *= s; contact_fluid *= s;
    return *this;
  }
};

/// Pressure p = tr σ / 3 and shear stress τ = −σ_xy of a stress tensor (docs/physics.md Conventions).
constexpr double pressure(const mat3& s) noexcept { return s.trace() / 3.0; }
constexpr double shear_stress(const mat3& s) noexcept { return -s(0, 1); }

/// Sums over one region (a slab or the whole box) at one sampling step. Everything is additive
/// over regions and samples, so profiles are averaged by summing these and dividing at the end.
struct region_state {
  double volume = 0;
  double particles = 0;     // particles whose centre is in the region
  double mass = 0;
  double solid_volume = 0;  // sphere volume inside the region (exact intersection)
  double contacts = 0;      // particle–particle contacts with overlap > 0 (½ per partner in region)
  double enduring = 0;      // of which enduring (same counting)
  vec3 momentum;            // Σ m v (stored velocity: peculiar under Lees–Edwards)
  double kinetic_sum = 0;   // Σ m |v'|²
  double rotational_sum = 0;  // Σ I |ω'|²
  stress_parts stress;

  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  /// Translational granular temperature T = Σ m|v'|² / (3 Σ m) (= ⟨|v'|²⟩/3 for equal masses).
  double temperature() const noexcept { return mass > 0 ? kinetic_sum / (3 * mass) : nan; }
  /// Rotational temperature Σ I|ω'|² / (3 Σ m): equals T at equipartition.
  double rotational_temperature() const noexcept { return mass > 0 ? rotational_sum / (3 * mass) : nan; }
  /// Z = 2 × contacts / N (rattlers included).
  double coordination() const noexcept { return particles > 0 ? 2 * contacts / particles : nan; }
  /// ρ = Z_s / Z (4.1); NaN where there are no contacts.
  double order_parameter() const noexcept { return contacts > 0 ? enduring / contacts : nan; }
  double solid_fraction() const noexcept { return volume > 0 ? solid_volume / volume : nan; }
  double number_density() const noexcept { return volume > 0 ? particles / volume : nan; }
  vec3 mean_velocity() const noexcept { return mass > 0 ? (1.0 / mass) * momentum : vec3{}; }

  region_state& operator+=(const region_state& o) noexcept {
    volume += o.volume; particles += o.particles; mass += o.mass; solid_volume += o.solid_volume;
    contacts += o.contacts; enduring += o.enduring; momentum += o.momentum;
    kinetic_sum += o.kinetic_sum; rotational_sum += o.rotational_sum; stress += o.stress;
    return *this;
  }
  region_state& operator*=(double s) noexcept {
    volume *= s; particles *= s; mass *= s; solid_volume *= s; contacts *= s; enduring *= s;
    momentum *= s; kinetic_sum *= s; rotational_sum *= s; stress *= s;
    return *this;
  }
};

/// One sampling step: the whole box and the slabs.
struct snapshot {
  std::uint64_t step = 0;
  double time = 0;
  double strain = 0;          // γ̇ t of a sheared box (0 otherwise)
  bool order_parameter_tracked = false;  // false: no contact ages, every contact fluidlike
  region_state box;
  std::vector<region_state> slab;
};

}  // namespace rheodem::measure
