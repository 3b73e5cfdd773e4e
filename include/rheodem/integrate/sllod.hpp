// rheodem/integrate/sllod.hpp — the kick and drift sub-steps shared by the integrators, with the
// SLLOD streaming terms of homogeneous shear (boundary/lees_edwards.hpp) compiled in only for a
// sheared boundary:
//   ṙ = c + γ̇ (y − y_c) x̂,   ċ = F/m − γ̇ c_y x̂.
// Both sub-steps are exact for constant force over the sub-step: in the kick, c_y changes
// linearly, so the −γ̇ c_y term uses the mean of its old and new values; in the drift, y changes
// linearly, so the streaming term uses the mid-point y.
#pragma once

#include <vector>

#include "rheodem/core/particles.hpp"

namespace rheodem::integrate::detail {

// Per-particle sub-steps, and the passes over all particles built from them. The fused passes
// (kick_spin, kick_spin_drift) do the same per-particle operations in one sweep instead of two or
// three: the same bits, less memory traffic.

/// Velocity kick of one particle by h·a, with the SLLOD term (g = γ̇).
template <class Boundary>
inline void kick_one(vec3& c, const vec3& a, double h, [[maybe_unused]] double g) noexcept {
  if constexpr (Boundary::sheared) {
    const double cy_new = c.y + h * a.y;
    c.x += h * (a.x - 0.5 * g * (c.y + cy_new));
    c.y = cy_new;
    c.z += h * a.z;
  } else {
    c += h * a;
  }
}
/// Position drift of one particle by h·(c + streaming velocity at the mid-point y).
template <class Boundary>
inline void drift_one(vec3& x, const vec3& c, const Boundary& b, double h) noexcept {
  if constexpr (Boundary::sheared) x.x += h * b.streaming_velocity(x.y + 0.5 * h * c.y).x;
  x += h * c;
}

/// Peculiar (or lab) velocity kick by h·F/m, with the SLLOD term.
template <class Boundary>
inline void kick(particles& p, const Boundary& b, double h) noexcept {
  const std::size_t n = p.n_owned();
  const double g = b.shear_rate();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) kick_one<Boundary>(p.velocity[i], p.inv_mass[i] * p.force[i], h, g);
}

/// Angular velocity kick by h·τ/I.
inline void spin_kick(particles& p, double h) noexcept {
  const std::size_t n = p.n_owned();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) p.omega[i] += (h * p.inv_inertia[i]) * p.torque[i];
}

/// Position drift by h·(c + streaming velocity).
template <class Boundary>
inline void drift(particles& p, const Boundary& b, double h) noexcept {
  const std::size_t n = p.n_owned();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) drift_one(p.position[i], p.velocity[i], b, h);
}

/// kick(h) and spin_kick(h), then, if Drift, drift(h_drift): one pass over the particles.
template <bool Drift, class Boundary>
inline void kick_spin_pass(particles& p, const Boundary& b, double h, [[maybe_unused]] double h_drift) noexcept {
  const std::size_t n = p.n_owned();
  const double g = b.shear_rate();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    kick_one<Boundary>(p.velocity[i], p.inv_mass[i] * p.force[i], h, g);
    p.omega[i] += (h * p.inv_inertia[i]) * p.torque[i];
    if constexpr (Drift) drift_one(p.position[i], p.velocity[i], b, h_drift);
  }
}
/// kick(h) and spin_kick(h) in one pass.
template <class Boundary>
inline void kick_spin(particles& p, const Boundary& b, double h) noexcept {
  kick_spin_pass<false>(p, b, h, 0.0);
}
/// kick(h), spin_kick(h), then drift(h_drift), in one pass.
template <class Boundary>
inline void kick_spin_drift(particles& p, const Boundary& b, double h, double h_drift) noexcept {
  kick_spin_pass<true>(p, b, h, h_drift);
}

/// Lab velocity of particle i (peculiar + streaming when sheared).
template <class Boundary>
inline vec3 lab_velocity(const particles& p, const Boundary& b, std::size_t i) noexcept {
  if constexpr (Boundary::sheared) return p.velocity[i] + b.streaming_velocity(p.position[i].y);
  else return p.velocity[i];
}

/// Reorder a per-particle state array with the particle permutation.
template <class T>
inline void permute_array(std::vector<T>& a, const std::vector<std::uint32_t>& order) {
  if (a.empty()) return;
  auto copy = a;
  for (std::size_t k = 0; k < order.size(); ++k) a[k] = copy[order[k]];
}

}  // namespace rheodem::integrate::detail
