// rheodem/contact/spring_dashpot.hpp — the soft-sphere contact laws of Appendix A
// (Silbert et al. 2001), as small evaluator types (in the manner of HOOMD-blue's pair evaluators).
//
// This header is the annotated reference law. All forces are on particle i from j:
//
//   F_n = f(δ/d) ( k_n δ n − γ_n m_eff v_n )                                  (A.5)
//   F_t = f(δ/d) ( −k_t u_t − γ_t m_eff v_t ),   |F_t| ≤ μ |F_n|              (A.6)
//   du_t/dt = v_t − (u_t · v_ij) r_ij / r²        (u_t kept in the tangent plane)  (A.4)
//
// The increment of u_t over a step is dt · vt_step, the contact-point velocity over the step
// (geometry.hpp), while the damping term uses vt, the velocity at the evaluation.
//
// with f = 1 (linear spring–dashpot) or f = sqrt(δ/d) (Hertzian). Units: k_n, k_t are force per
// length [m/t0²], γ_n, γ_t are rates [1/t0] (they multiply m_eff), μ is dimensionless.
//
// Matching LAMMPS pair gran/hooke/history (the reference implementation of this model): u_t is
// advanced by v_t dt and then projected onto the current tangent plane (LAMMPS' discrete form of
// A.4's rotation term); the Coulomb cap uses |F_n| including its damping part; when the cap is hit,
// u_t is truncated so that k_t u_t + γ_t m_eff v_t lies exactly on the cone; the normal force is
// not clipped unless ClipAttractive is set (it turns slightly attractive at the end of a damped
// contact). LAMMPS' pair gran/hertz/history scales by sqrt(δ R_eff) instead of sqrt(δ/d): for
// equal spheres of diameter d, k_LAMMPS = k_here · 2/d and likewise for γ_n, γ_t.
#pragma once

#include <cmath>
#include <string>
#include <utility>

#include "rheodem/contact/collision.hpp"
#include "rheodem/contact/geometry.hpp"
#include "rheodem/contact/lanes.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::contact {

// Shapes and levers are templates on the number type R: double, or lanes::real (several
// contacts at once, lanes.hpp).

// Besides f, a shape knows what depends on it: the normal elastic energy (energy audit), the
// binary collision time (dt, the order parameter's t*) and the largest stiffness (the stability
// check), so nothing outside this header asks which shape a law has.

/// f(δ/d) = 1.
struct linear_shape {
  static constexpr const char* name = "linear";
  static constexpr bool constant_stiffness = true;  // f = 1: the contact is a linear oscillator
  template <class R>
  [[gnu::always_inline]] static R factor(const R& /*delta*/, const R& /*d*/) noexcept { return R(1.0); }
  /// ½ k_n δ².
  static double normal_energy(double kn, double delta, double /*d*/) noexcept { return 0.5 * kn * delta * delta; }
  /// A.10 (independent of the impact speed).
  static double collision_time(double kn, double gamma_n, double meff, double /*d*/, double /*speed*/) {
    return contact_time_linear(kn, gamma_n, meff);
  }
  /// dF_n/dδ: k_n.
  static double max_stiffness(double kn, double /*max_overlap_fraction*/) noexcept { return kn; }
  /// γ_n for restitution e (A.9–A.10 inverted).
  static double gamma_n_for_restitution(double e, double kn, double meff, double /*d*/, double /*speed*/) {
    return e == 1.0 ? 0.0 : gamma_n_from_restitution(e, kn, meff);
  }
};
/// f(δ/d) = sqrt(δ/d).
struct hertz_shape {
  static constexpr const char* name = "hertz";
  static constexpr bool constant_stiffness = false;
  template <class R>
  [[gnu::always_inline]] static R factor(const R& delta, const R& d) noexcept {
    using std::sqrt;
    return sqrt(delta / d);
  }
  /// ∫ k_n sqrt(δ/d) δ dδ = (2/5) k_n δ^{5/2} / sqrt(d).
  static double normal_energy(double kn, double delta, double d) noexcept {
    return 0.4 * kn * delta * delta * std::sqrt(delta) / std::sqrt(d);
  }
  /// The contact time at impact speed `speed` (∝ speed^{−1/5}; damped: by integration).
  static double collision_time(double kn, double gamma_n, double meff, double d, double speed) {
    return gamma_n == 0 ? contact_time_hertz(kn, d, meff, speed) : hertz_collision(kn, gamma_n, d, meff, speed).contact_time;
  }
  /// dF_n/dδ = (3/2) k_n sqrt(δ/d), at the largest overlap the guard allows.
  static double max_stiffness(double kn, double max_overlap_fraction) noexcept {
    return 1.5 * kn * std::sqrt(max_overlap_fraction);
  }
  /// γ_n for restitution e at impact speed `speed` (e depends on the speed for Hertz).
  static double gamma_n_for_restitution(double e, double kn, double meff, double d, double speed) {
    return gamma_n_hertz_from_restitution(e, kn, d, meff, speed);
  }
};

/// Lever arm of the tangential force for the torques. A.8 (and LAMMPS gran/hooke/history) use the
/// radius: τ_i = −a_i n × F_t. A pair then changes the total angular momentum at the rate
/// r_ij × F_t + τ_i + τ_j = (|r_ij| − a_i − a_j) n × F_t = −δ n × F_t: a small O(δ/d) violation. The contact-point lever a_i − δ/2 (LAMMPS pair granular) makes the
/// levers sum to |r_ij| and conserves angular momentum to round-off.
struct radius_lever {
  template <class R>
  [[gnu::always_inline]] static R arm(const R& a, const R& /*delta*/) noexcept { return a; }
};
struct contact_point_lever {
  template <class R>
  [[gnu::always_inline]] static R arm(const R& a, const R& delta) noexcept { return a - 0.5 * delta; }
};

/// Material/contact parameters of one kind of contact (particle–particle or particle–wall).
struct spring_dashpot_params {
  double kn = 0;       // normal stiffness
  double kt = 0;       // tangential stiffness (2/7 k_n by default, Silbert et al. 2001)
  double gamma_n = 0;  // normal damping rate (A.5)
  double gamma_t = 0;  // tangential damping rate (A.6)
  double mu = 0;       // Coulomb friction coefficient
  // The impact speed at which a Hertzian law's restitution and collision time are quoted: γ_n is
  // set from e at this speed, and t_c (hence dt = t_c/N and the order parameter's t* = 1.1 t_c) is
  // the contact time at this speed (t_c ∝ v^{−1/5}). The homogeneous-shear scene uses γ̇ d. The
  // linear law does not depend on it.
  double reference_speed = 1;

  /// Every parameter with its name, in a fixed order (checkpoints, parameter files, bindings).
  template <class F> void for_each_field(F&& f) {
    f("kn", kn); f("kt", kt); f("gamma_n", gamma_n); f("gamma_t", gamma_t); f("mu", mu);
    f("reference_speed", reference_speed);
  }
  template <class F> void for_each_field(F&& f) const {
    const_cast<spring_dashpot_params&>(*this).for_each_field([&](const char* name, double& v) { f(name, std::as_const(v)); });
  }

  /// Throws domain_error naming `who` (e.g. "wall 2") and the parameter.
  void validate(const char* who = "contact") const {
    const std::string w = std::string(who) + " ";
    detail::require_positive(w + "kn", kn);
    detail::require_non_negative(w + "kt", kt);
    detail::require_non_negative(w + "gamma_n", gamma_n);
    detail::require_non_negative(w + "gamma_t", gamma_t);
    detail::require_non_negative(w + "mu", mu);
    detail::require_positive(w + "reference_speed", reference_speed);
  }
};

/// A law's per-contact history. `reverse()` turns the state seen from (i, j) into the state seen
/// from (j, i): the pair-history table stores every contact in one canonical orientation.
struct no_history {
  void reverse() noexcept {}
};
/// Elastic tangential displacement u_t of i relative to j, reset to 0 at contact start (A.4).
struct tangential_history {
  vec3 ut;
  void reverse() noexcept { ut = -ut; }
};

/// The law. Shape: linear_shape or hertz_shape. Frictional = false gives a frictionless law with
/// no tangential force, no history and no torque (and nothing stored per contact).
template <class Shape, bool Frictional, bool ClipAttractive = false, class Lever = radius_lever>
struct spring_dashpot {
  using shape = Shape;
  using lever = Lever;
  using params = spring_dashpot_params;
  using history = std::conditional_t<Frictional, tangential_history, no_history>;
  static constexpr bool has_history = Frictional;
  static constexpr bool has_tangential = Frictional;
  static constexpr bool clips_attractive = ClipAttractive;

  /// Force on i for one step of length dt; updates the history in place.
  static force_pair evaluate(const params& p, const geometry& g, history& h, double dt) noexcept {
    const double f = Shape::factor(g.delta, g.d);
    double fn_mag = f * (p.kn * g.delta - p.gamma_n * g.meff * g.vn);
    if constexpr (ClipAttractive) fn_mag = fn_mag > 0 ? fn_mag : 0;
    force_pair out;
    out.fn = fn_mag * g.n;
    if constexpr (Frictional) {
      // (A.4): advance, then project onto the current tangent plane.
      h.ut += dt * g.vt_step;
      h.ut -= dot(h.ut, g.n) * g.n;
      vec3 ft = -f * (p.kt * h.ut + (p.gamma_t * g.meff) * g.vt);
      const double ft2 = norm2(ft);
      const double cap = p.mu * std::abs(fn_mag);
      out.stuck = ft2 < cap * cap;
      if (!out.stuck) {
        // Truncate u_t so that |F_t| = μ|F_n| with the damping part included (LAMMPS).
        const double scale = ft2 > 0 ? cap / std::sqrt(ft2) : 0.0;
        if (p.kt > 0) {
          const vec3 damp_disp = (p.gamma_t * g.meff / p.kt) * g.vt;
          h.ut = scale * (h.ut + damp_disp) - damp_disp;
        }
        ft *= scale;
      }
      out.ft = ft;
    }
    return out;
  }

#if RHEODEM_HAS_LANES
  /// The same law for W contacts at once (the batched force loop, lanes.hpp). Each lane performs
  /// exactly the operations of the scalar evaluate above, in the same order; the sliding branch
  /// becomes a blend. ut is the lanes' tangential history (unused by frictionless laws).
  template <int W>
  RHEODEM_LANES_INLINE static lanes::basic_force_pair<W> evaluate(const params& p, const lanes::basic_geometry<W>& g,
                                                                 lanes::basic_vec<W>& ut, double dt) noexcept {
    using real = lanes::basic_real<W>;
    using mask = lanes::basic_mask<W>;
    const real f = Shape::factor(g.delta, g.d);
    real fn_mag = f * (p.kn * g.delta - p.gamma_n * g.meff * g.vn);
    if constexpr (ClipAttractive) fn_mag = lanes::select(fn_mag > 0, fn_mag, real(0.0));
    lanes::basic_force_pair<W> out;
    out.fn = fn_mag * g.n;
    if constexpr (Frictional) {
      ut = ut + dt * g.vt_step;
      ut = ut - dot(ut, g.n) * g.n;
      const real neg_f = -f;
      const real gm = p.gamma_t * g.meff;
      lanes::basic_vec<W> ft = neg_f * (p.kt * ut + gm * g.vt);
      const real ft2 = norm2(ft);
      const real cap = p.mu * abs(fn_mag);
      out.stuck = ft2 < cap * cap;
      const mask sliding = !out.stuck;
      // Always evaluated, no any_of(sliding) test: in a dense flow a fifth of the contacts slide,
      // so that branch goes either way at random and its mispredictions cost more than the sqrt
      // and division (measured: the linear kernel 10 % faster without it).
      {
        const mask positive = ft2 > 0;
        const real scale = lanes::select(positive, cap / sqrt(lanes::select(positive, ft2, real(1.0))), real(0.0));
        if (p.kt > 0) {
          const lanes::basic_vec<W> damp_disp = (gm / p.kt) * g.vt;
          ut = lanes::select(sliding, scale * (ut + damp_disp) - damp_disp, ut);
        }
        ft = lanes::select(sliding, scale * ft, ft);
      }
      out.ft = ft;
    } else {
      out.ft = {real(0.0), real(0.0), real(0.0)};
      out.stuck = mask(false);
      (void)ut;
      (void)dt;
    }
    return out;
  }
#endif
};

using linear_spring_dashpot = spring_dashpot<linear_shape, true>;
using linear_frictionless = spring_dashpot<linear_shape, false>;
using hertz_mindlin = spring_dashpot<hertz_shape, true>;  // Silbert's Hertzian law with history
using hertz_frictionless = spring_dashpot<hertz_shape, false>;

}  // namespace rheodem::contact
