// rheodem/closure/flow_state.hpp — the local flow state every closure is a function of, and the
// strain-rate kinematics shared by all of them (docs/physics.md, Conventions).
//
// Conventions: L_ij = ∂u_i/∂x_j; D = ½(L + Lᵀ) is the rate of strain; S = D − ⅓ tr(D) I its
// deviator (thesis 4.17, with the δ_ij the thesis left out). Simple shear u_x = γ̇ y gives
// L_xy = γ̇ and D:D = S:S = γ̇²/2, |γ̇| = √(2 D:D) = γ̇. Stresses are compression-positive, so
// in simple shear σ_xy < 0 and the reported shear stress is τ = −σ_xy.
//
// Lazy instantiation: the closures' functions whose signature or body uses Eigen are templates
// (template <int Lazy = 0>, called as f(x)), with their Eigen types written as the aliases of
// closure/detail/lazy.hpp, only so that a translation unit instantiates the Eigen expressions of
// the functions it calls: GCC instantiates what a non-template inline body uses at the end of
// every TU, called or not, and the non-dependent expressions of a template where it is defined;
// header-only code pays its compile time in every user's TU (docs/performance.md, Compile time).
// A function that calls one of them is a template too; pure double arithmetic stays plain inline.
// The other closure headers refer here.
#pragma once

#include <Eigen/Core>

#include "rheodem/closure/detail/lazy.hpp"

#include <cmath>
#include <numbers>
#include <string_view>

#include "rheodem/core/error.hpp"

namespace rheodem::closure {

/// Local state of a granular flow. Units are the caller's (SI or reduced); with the shear
/// scaling d = m = 1, ρ_s = 6/π (docs/physics.md, Conventions).
struct flow_state {
  double nu = 0.0;                                    ///< solid volume fraction ν
  double T = 0.0;                                     ///< granular temperature [m²/s²]
  Eigen::Matrix3d grad_u = Eigen::Matrix3d::Zero();   ///< L_ij = ∂u_i/∂x_j [1/s]
  double op = 0.0;                                    ///< order parameter ρ (Eq. 4.1), in [0, 1]
  double e = 0.7;                                     ///< normal restitution coefficient, (0, 1]
  double mu_p = 0.5;                                  ///< interparticle friction coefficient
  double d = 1.0;                                     ///< particle diameter
  double rho_s = 6.0 / std::numbers::pi;              ///< particle material density
};

/// D = ½(L + Lᵀ).
template <int Lazy = 0>
inline lazy::mat3<Lazy> rate_of_strain(const lazy::mat3<Lazy>& L) noexcept {
  return 0.5 * (L + L.transpose());
}

/// Deviator A − ⅓ tr(A) I of any tensor (for D this is S of Eq. 4.17).
template <int Lazy = 0>
inline lazy::mat3<Lazy> deviator(const lazy::mat3<Lazy>& A) noexcept {
  return A - (A.trace() / 3.0) * lazy::mat3<Lazy>::Identity();
}

/// A:B = A_ij B_ij.
template <int Lazy = 0>
inline double double_dot(const lazy::mat3<Lazy>& A, const lazy::mat3<Lazy>& B) noexcept {
  return (A.array() * B.array()).sum();
}

/// |γ̇| = √(½ γ̇_ij γ̇_ij) with γ̇_ij = 2 D_ij, i.e. √(2 D:D) (thesis 4.38).
template <int Lazy = 0>
inline double shear_rate_magnitude(const lazy::mat3<Lazy>& L) noexcept {
  const lazy::mat3<Lazy> D = rate_of_strain(L);
  return std::sqrt(2.0 * double_dot(D, D));
}

/// Velocity gradient of simple shear u_x = γ̇ y: L_xy = γ̇, all else 0.
template <int Lazy = 0>
inline lazy::mat3<Lazy> simple_shear(double gdot) noexcept {
  lazy::mat3<Lazy> L = lazy::mat3<Lazy>::Zero();
  L(0, 1) = gdot;
  return L;
}

/// Reported shear stress of a compression-positive stress in simple shear: τ = −σ_xy.
template <int Lazy = 0>
inline double shear_stress(const lazy::mat3<Lazy>& sigma) noexcept { return -sigma(0, 1); }

/// Mean normal stress p = tr σ / 3.
template <int Lazy = 0>
inline double mean_stress(const lazy::mat3<Lazy>& sigma) noexcept { return sigma.trace() / 3.0; }

namespace detail {
template <int Lazy = 0>
inline void require_finite(std::string_view name, const lazy::mat3<Lazy>& A) {
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(A.data()[i])) throw domain_error(name, A.data()[i], "finite (every component)");
}
/// Checks shared by every closure: e ∈ (0, 1], d > 0, ρ_s > 0, finite ∇u.
template <int Lazy = 0>
inline void require_material(const lazy::type<flow_state, Lazy>& s) {
  rheodem::detail::require_half_open("e", s.e, 0.0, 1.0);
  rheodem::detail::require_positive("d", s.d);
  rheodem::detail::require_positive("rho_s", s.rho_s);
  require_finite("grad_u", s.grad_u);
}
}  // namespace detail

}  // namespace rheodem::closure
