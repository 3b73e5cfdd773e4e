// rheodem/contact/hertz_mindlin_material.hpp — Hertz–Mindlin with material parameters: the
// engineering community's default law (EDEM, LIGGGHTS `hertz` with `tangential history`, LAMMPS
// `pair granular hertz/material … tangential mindlin_rescale`). The damping has the form of
// LAMMPS' `damping tsuji`, but its coefficient comes from e exactly (β below); LAMMPS' tsuji
// coefficient is a polynomial fit in e that gives e = 0.778 when asked for 0.7 (the two laws are
// identical when LAMMPS is given the e that yields the same coefficient: docs/validation.md §8;
// LAMMPS' exact counterpart is `damping coeff_restitution`, newer than Debian 12's LAMMPS).
//
// From Young's modulus E, Poisson's ratio ν and the restitution e of the contact (Di Renzo & Di
// Maio 2004; Tsuji et al. 1992 for the damping form):
//   E* = 1/((1 − ν_i²)/E_i + (1 − ν_j²)/E_j),   G* = 1/(2(2 − ν_i)(1 + ν_i)/E_i + 2(2 − ν_j)(1 + ν_j)/E_j)
//   R* = 1/(1/a_i + 1/a_j) (a wall: a_j = ∞),   m* = m_i m_j/(m_i + m_j),   a = sqrt(R* δ)
//   F_n = (4/3) E* sqrt(R*) δ^{3/2} − 2 sqrt(5/6) β sqrt(S_n m*) v_n,    S_n = 2 E* a
//   F_t = −S_t u_t − 2 sqrt(5/6) β sqrt(S_t m*) v_t,  |F_t| ≤ μ |F_n|,      S_t = 8 G* a
//   β = ln e / sqrt(ln² e + π²)   (≤ 0: the damping terms oppose the motion)
// The damping ∝ sqrt(S m*) makes the restitution independent of the impact speed (the point of
// the Tsuji form), and the factor 2 sqrt(5/6) makes it the stated e (measured 0.4994 for e = 0.5
// and 0.7998 for 0.8 at t_c/200, tests/contact/new_laws_test.cpp). The tangential stiffness grows with the contact
// radius (Mindlin's no-slip solution); on unloading (a shrinking) the stored displacement is
// rescaled by a_new/a_old, so that the elastic tangential force S_t u_t does not exceed what the
// smaller contact can carry — LAMMPS' `mindlin_rescale` (Walton 1993). The elastic u_t is kept in
// the tangent plane and truncated on the Coulomb cone as in contact/spring_dashpot.hpp.
//
// A scalar law (vectorizable = false): the batched lanes are kept for the spring–dashpot laws of
// the thesis; this one runs in the scalar loop.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "rheodem/contact/collision.hpp"
#include "rheodem/contact/law.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::contact {

/// The effective parameters of one kind of Hertz–Mindlin contact (particle–particle or wall).
struct hertz_mindlin_params {
  double E_star = 0;       // effective Young's modulus E*
  double G_star = 0;       // effective shear modulus G*
  double restitution = 1;  // e ∈ (0, 1]: the damping coefficient β = ln e / sqrt(ln² e + π²)
  double mu = 0;           // Coulomb friction coefficient
  double reference_speed = 1;  // impact speed at which the collision time is quoted (t_c ∝ v^{−1/5})

  /// The effective moduli of two materials (E, ν each; identical materials: pass the same twice).
  static hertz_mindlin_params from_materials(double E_i, double nu_i, double E_j, double nu_j, double e, double mu) {
    detail::require_positive("Young's modulus E_i", E_i);
    detail::require_positive("Young's modulus E_j", E_j);
    detail::require_half_open("Poisson ratio nu_i", nu_i, -1.0, 0.5);
    detail::require_half_open("Poisson ratio nu_j", nu_j, -1.0, 0.5);
    hertz_mindlin_params p;
    p.E_star = 1.0 / ((1 - nu_i * nu_i) / E_i + (1 - nu_j * nu_j) / E_j);
    p.G_star = 1.0 / (2 * (2 - nu_i) * (1 + nu_i) / E_i + 2 * (2 - nu_j) * (1 + nu_j) / E_j);
    p.restitution = e;
    p.mu = mu;
    return p;
  }
  /// Against a rigid wall (E_wall → ∞): only the particle's material deforms.
  static hertz_mindlin_params against_rigid_wall(double E, double nu, double e, double mu) {
    hertz_mindlin_params p = from_materials(E, nu, E, nu, e, mu);
    p.E_star *= 2;  // one compliance instead of two
    p.G_star *= 2;
    return p;
  }
  /// β = ln e / sqrt(ln² e + π²).
  double beta() const noexcept {
    const double le = std::log(restitution);
    return le / std::sqrt(le * le + std::numbers::pi * std::numbers::pi);
  }

  template <class F> void for_each_field(F&& f) { list_fields(*this, f); }
  template <class F> void for_each_field(F&& f) const { list_fields(*this, f); }
  /// (one list for both: the fields are const where the params are; core/fields.hpp)
  template <class Self, class F> static void list_fields(Self& s, F& f) {
    f("E_star", s.E_star); f("G_star", s.G_star); f("restitution", s.restitution); f("mu", s.mu);
    f("reference_speed", s.reference_speed);
  }
  void validate(const char* who = "contact") const {
    const std::string w = std::string(who) + " ";
    detail::require_positive(w + "E_star", E_star);
    detail::require_positive(w + "G_star", G_star);
    detail::require_half_open(w + "restitution", restitution, 0.0, 1.0);
    detail::require_non_negative(w + "mu", mu);
    detail::require_positive(w + "reference_speed", reference_speed);
  }
};

/// The per-contact history: the elastic tangential displacement and the contact radius it was
/// built with (for the rescaling on unloading).
template <class R>
struct mindlin_history {
  vec_t<R> ut{};
  R a{};
  void reverse() noexcept { ut = -ut; }
  template <class F, class... H>
  static void zip(F&& f, H&... h) noexcept {
    f(h.ut...);
    f(h.a...);
  }
};

struct hertz_mindlin_material {
  using params = hertz_mindlin_params;
  template <class R>
  using history = mindlin_history<R>;
  static constexpr const char* name = "hertz-mindlin-material";
  static constexpr bool has_tangential = true;

  static double effective_radius(double ai, double aj) noexcept { return 1.0 / (1.0 / ai + 1.0 / aj); }

  static pair_result<double> evaluate(const params& p, const geometry& g, history<double>& h, double dt) noexcept {
    const double R = effective_radius(g.ai, g.aj);
    const double delta = g.delta > 0 ? g.delta : 0.0;
    const double a = std::sqrt(R * delta);
    const double Sn = 2 * p.E_star * a, St = 8 * p.G_star * a;
    const double damp = -2 * std::sqrt(5.0 / 6.0) * p.beta();  // ≥ 0
    const double fn_el = 2.0 / 3.0 * Sn * delta;               // (4/3) E* sqrt(R*) δ^{3/2}
    const double fn_mag = fn_el - damp * std::sqrt(Sn * g.meff) * g.vn;
    pair_result<double> out;
    out.fn = fn_mag * g.n;
    // Mindlin: rescale on unloading, advance, keep in the tangent plane
    vec3 ut = h.ut;
    if (a < h.a && h.a > 0) ut *= a / h.a;
    ut += dt * g.vt_step;
    ut -= dot(ut, g.n) * g.n;
    const double gt = damp * std::sqrt(St * g.meff);
    vec3 ft = -(St * ut + gt * g.vt);
    const double ft2 = norm2(ft), cap = p.mu * std::abs(fn_mag);
    out.stuck = ft2 < cap * cap;
    if (!out.stuck) {
      const double scale = ft2 > 0 ? cap / std::sqrt(ft2) : 0.0;
      if (St > 0) {  // u_t such that S_t u_t + damping lies on the cone
        const vec3 damp_disp = (gt / St) * g.vt;
        ut = scale * (ut + damp_disp) - damp_disp;
      } else {
        ut = {};
      }
      ft *= scale;
    }
    h.ut = ut;
    h.a = a;
    out.ft = ft;
    out.lever_i = g.ai;
    out.lever_j = g.aj;
    return out;
  }

  /// ∫ (4/3) E* sqrt(R*) δ^{3/2} dδ = (8/15) E* sqrt(R*) δ^{5/2}, and the force itself.
  static double normal_energy(const params& p, const geometry& g) noexcept {
    const double d = g.delta > 0 ? g.delta : 0.0;
    return 8.0 / 15.0 * p.E_star * std::sqrt(effective_radius(g.ai, g.aj)) * d * d * std::sqrt(d);
  }
  static double normal_elastic_force(const params& p, const geometry& g) noexcept {
    const double d = g.delta > 0 ? g.delta : 0.0;
    return 4.0 / 3.0 * p.E_star * std::sqrt(effective_radius(g.ai, g.aj)) * d * std::sqrt(d);
  }
  static double history_energy(const params& p, const geometry& g, const history<double>& h) noexcept {
    const double a = std::sqrt(effective_radius(g.ai, g.aj) * (g.delta > 0 ? g.delta : 0.0));
    return 0.5 * 8 * p.G_star * a * norm2(h.ut);
  }
  /// The elastic Hertz contact time of two particles of effective mass meff and contact length
  /// d = a_i + a_j (equal spheres: R* = d/4) at the reference speed (the damping form leaves e,
  /// not t_c, independent of the speed; t_c is quoted elastic).
  static double collision_time(const params& p, double meff, double d) {
    const double R = 0.25 * d;
    // F = K δ^{3/2} with K = (4/3) E* sqrt(R*) = k_n/sqrt(d) in contact_time_hertz's terms
    return contact_time_hertz(4.0 / 3.0 * p.E_star * std::sqrt(R) * std::sqrt(d), d, meff, p.reference_speed);
  }
  /// S_n = 2 E* sqrt(R* δ) at δ = max_overlap_fraction · d (equal spheres).
  static double max_stiffness(const params& p, double d, double max_overlap_fraction) noexcept {
    return 2 * p.E_star * std::sqrt(0.25 * d * max_overlap_fraction * d);
  }
};

}  // namespace rheodem::contact
