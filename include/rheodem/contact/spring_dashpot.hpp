// rheodem/contact/spring_dashpot.hpp — the soft-sphere contact laws of Appendix A
// (Silbert et al. 2001), as small evaluator types (in the manner of HOOMD-blue's pair evaluators).
//
// This header is the annotated reference law. All forces are on particle i from j:
//
//   F_n = f(δ/d) ( k_n δ n − γ_n m_eff v_n )                                  (A.5)
//   F_t = f(δ/d) ( −k_t u_t − γ_t m_eff v_t ),   |F_t| ≤ μ |F_n|              (A.6)
//   du_t/dt = v_t − (u_t · v_ij) r_ij / r²        (u_t kept in the tangent plane)  (A.4)
//
// with f = 1 (linear spring–dashpot) or f = sqrt(δ/d) (Hertzian). Units: k_n, k_t are force per
// length [m/t0²], γ_n, γ_t are rates [1/t0] (they multiply m_eff), μ is dimensionless. The
// increment of u_t over a step is dt · vt_step, the contact-point velocity over the step
// (contact/law.hpp), while the damping term uses vt, the velocity at the evaluation.
//
// Matching LAMMPS pair gran/hooke/history (the reference implementation of this model): u_t is
// advanced by v_t dt and then projected onto the current tangent plane (LAMMPS' discrete form of
// A.4's rotation term); the Coulomb cap uses |F_n| including its damping part; when the cap is hit,
// u_t is truncated so that k_t u_t + γ_t m_eff v_t lies exactly on the cone; the normal force is
// not clipped unless ClipAttractive is set (it turns slightly attractive at the end of a damped
// contact). LAMMPS' pair gran/hertz/history scales by sqrt(δ R_eff) instead of sqrt(δ/d): for
// equal spheres of diameter d, k_LAMMPS = k_here · 2/d and likewise for γ_n, γ_t.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "rheodem/contact/collision.hpp"
#include "rheodem/contact/law.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::contact {

// Shapes and levers are templates on the number type R: double, or lanes::real (several
// contacts at once, lanes.hpp).

// Besides f, a shape knows what depends on it: the normal elastic energy (energy audit), the
// binary collision time (dt, the order parameter's t*) and the largest stiffness (the stability
// check), so nothing outside this header asks which shape a law has.

/// f(δ/d) = 1.
struct linear_shape {
  static constexpr char name[] = "linear";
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
  static constexpr char name[] = "hertz";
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
/// r_ij × F_t + τ_i + τ_j = (|r_ij| − a_i − a_j) n × F_t = −δ n × F_t: a small O(δ/d) violation.
/// The contact-point lever (LAMMPS pair granular) measures from the centre to the contact point,
/// a_i − δ a_j/(a_i + a_j) (a_i − δ/2 for equal spheres, a_i − δ against a wall, where a_j = ∞):
/// the levers sum to |r_ij| and angular momentum is conserved to round-off.
struct radius_lever {
  static constexpr char name[] = "";
  template <class R>
  [[gnu::always_inline]] static R arm_i(const pair_geometry<R>& g) noexcept { return g.ai; }
  template <class R>
  [[gnu::always_inline]] static R arm_j(const pair_geometry<R>& g) noexcept { return g.aj; }
};
struct contact_point_lever {
  static constexpr char name[] = "+contact-point";
  // the share of the overlap on i's side, (1/a_i)/(1/a_i + 1/a_j): ½ for equal spheres, 1 at a wall
  template <class R>
  [[gnu::always_inline]] static R arm_i(const pair_geometry<R>& g) noexcept {
    const R ii = 1.0 / g.ai, ij = 1.0 / g.aj;
    return g.ai - g.delta * (ii / (ii + ij));
  }
  template <class R>
  [[gnu::always_inline]] static R arm_j(const pair_geometry<R>& g) noexcept {
    const R ii = 1.0 / g.ai, ij = 1.0 / g.aj;
    return g.aj - g.delta * (ij / (ii + ij));
  }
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
  template <class F> void for_each_field(F&& f) { list_fields(*this, f); }
  template <class F> void for_each_field(F&& f) const { list_fields(*this, f); }
  /// (one list for both: the fields are const where the params are; core/fields.hpp)
  template <class Self, class F> static void list_fields(Self& s, F& f) {
    f("kn", s.kn); f("kt", s.kt); f("gamma_n", s.gamma_n); f("gamma_t", s.gamma_t); f("mu", s.mu);
    f("reference_speed", s.reference_speed);
  }

  /// Throws domain_error naming `who` (e.g. "wall 2") and the parameter.
  [[gnu::cold]] void validate(const char* who = "contact") const {  // (cold: run once, compiled for size)
    const std::string w = std::string(who) + " ";
    detail::require_positive(w + "kn", kn);
    detail::require_non_negative(w + "kt", kt);
    detail::require_non_negative(w + "gamma_n", gamma_n);
    detail::require_non_negative(w + "gamma_t", gamma_t);
    detail::require_non_negative(w + "mu", mu);
    detail::require_positive(w + "reference_speed", reference_speed);
  }
};

/// Elastic tangential displacement u_t of i relative to j, reset to 0 at contact start (A.4).
/// `reverse()` turns the state seen from (i, j) into the state seen from (j, i): the pair-history
/// table stores every contact in one canonical orientation.
template <class R>
struct tangential_history {
  vec_t<R> ut{};
  void reverse() noexcept { ut = -ut; }
  template <class F, class... H>
  [[gnu::always_inline]] static void zip(F&& f, H&... h) noexcept { f(h.ut...); }
};

namespace law_detail {
/// Concatenate string literals at compile time (a law's name from its parts).
template <const char*... S>
struct concat {
  static constexpr auto value = [] {
    constexpr std::size_t n = (std::char_traits<char>::length(S) + ... + 0);
    std::array<char, n + 1> out{};
    std::size_t k = 0;
    for (const char* p : {S...})
      for (; *p; ++p) out[k++] = *p;
    return out;
  }();
};
inline constexpr char friction_tag[] = "+friction", frictionless_tag[] = "+frictionless", clip_tag[] = "+clip",
                      no_tag[] = "";
}  // namespace law_detail

/// The law. Shape: linear_shape or hertz_shape. Frictional = false gives a frictionless law with
/// no tangential force, no history and no torque (and nothing stored per contact). One evaluate,
/// a template on the number type: the scalar loop, the walls and the SIMD lanes run the same code
/// (for a lane that slides the truncation is a blend, so every lane performs exactly the
/// operations of the scalar law, in the same order).
template <class Shape, bool Frictional, bool ClipAttractive = false, class Lever = radius_lever>
struct spring_dashpot {
  using shape = Shape;
  using lever = Lever;
  using params = spring_dashpot_params;
  template <class R>
  using history = std::conditional_t<Frictional, tangential_history<R>, no_history<R>>;
  static constexpr bool has_history = Frictional;
  static constexpr bool has_tangential = Frictional;
  static constexpr bool clips_attractive = ClipAttractive;
  static constexpr bool vectorizable = true;
  static constexpr const char* name =
      law_detail::concat<Shape::name, Frictional ? law_detail::friction_tag : law_detail::frictionless_tag,
                         ClipAttractive ? law_detail::clip_tag : law_detail::no_tag, Lever::name>::value.data();

  /// Forces and torques on i and j for one step of length dt; advances the history in place
  /// (dt = 0: the force of the stored history, evaluate-only).
  template <class R>
  [[gnu::always_inline]] static pair_result<R> evaluate(const params& p, const pair_geometry<R>& g, history<R>& h,
                                                        double dt) noexcept {
    using std::abs;
    using std::sqrt;
    const R f = Shape::factor(g.delta, g.d);
    R fn_mag = f * (p.kn * g.delta - p.gamma_n * g.meff * g.vn);
    if constexpr (ClipAttractive) fn_mag = select(fn_mag > 0, fn_mag, R(0.0));
    pair_result<R> out;
    out.fn = fn_mag * g.n;
    if constexpr (Frictional) {
      // (A.4): advance, then project onto the current tangent plane.
      vec_t<R> ut = h.ut + dt * g.vt_step;
      ut = ut - dot(ut, g.n) * g.n;
      const R neg_f = -f;
      const R gm = p.gamma_t * g.meff;
      vec_t<R> ft = neg_f * (p.kt * ut + gm * g.vt);
      const R ft2 = norm2(ft);
      const R cap = p.mu * abs(fn_mag);
      out.stuck = ft2 < cap * cap;
      const mask_t<R> sliding = !out.stuck;
      // Truncate u_t so that |F_t| = μ|F_n| with the damping part included (LAMMPS). Always
      // evaluated and blended, no branch on sliding: in a dense flow a fifth of the contacts
      // slide, so that branch goes either way at random and its mispredictions cost more than the
      // sqrt and division (measured: the linear kernel 10 % faster without it).
      const mask_t<R> positive = ft2 > 0;
      const R scale = select(positive, cap / sqrt(select(positive, ft2, R(1.0))), R(0.0));
      if (p.kt > 0) {
        const vec_t<R> damp_disp = (gm / p.kt) * g.vt;
        ut = select(sliding, scale * (ut + damp_disp) - damp_disp, ut);
      }
      ft = select(sliding, scale * ft, ft);
      h.ut = ut;
      out.ft = ft;
      // (A.8): τ_i = −ℓ_i n × F_t, τ_j = −ℓ_j n × F_t
      out.lever_i = Lever::arm_i(g);
      out.lever_j = Lever::arm_j(g);
    } else {
      out.ft = vec_t<R>{R(0.0), R(0.0), R(0.0)};  // (no torques: the loop reads them only with has_tangential)
      out.stuck = mask_t<R>(false);
      (void)h;
      (void)dt;
    }
    return out;
  }

  // ---- what the rest of the library asks of a law ----
  /// Normal spring energy of an overlap δ (length scale d in f(δ/d)), and the elastic normal force.
  static double normal_energy(const params& p, const geometry& g) noexcept {
    return Shape::normal_energy(p.kn, g.delta, g.d);
  }
  static double normal_elastic_force(const params& p, const geometry& g) noexcept {
    return Shape::factor(g.delta, g.d) * p.kn * g.delta;
  }
  /// The tangential spring's energy ½ f k_t |u_t|² (not a potential of the tangential force when f
  /// varies or u_t is rotated: measure/energy.hpp).
  static double history_energy(const params& p, const geometry& g, const history<double>& h) noexcept {
    if constexpr (Frictional) return 0.5 * Shape::factor(g.delta, g.d) * p.kt * norm2(h.ut);
    else return 0.0;
  }
  /// Binary collision time of particles of effective mass meff and contact length d (A.10; Hertz:
  /// at p.reference_speed).
  static double collision_time(const params& p, double meff, double d) {
    return Shape::collision_time(p.kn, p.gamma_n, meff, d, p.reference_speed);
  }
  /// The largest dF_n/dδ up to an overlap δ/d = max_overlap_fraction (the stability check).
  static double max_stiffness(const params& p, double /*d*/, double max_overlap_fraction) noexcept {
    return Shape::max_stiffness(p.kn, max_overlap_fraction);
  }
  /// The parameters of a contact with normal stiffness k_n, restitution e (at impact speed
  /// `speed`), friction μ, k_t = 2/7 k_n and γ_t = 0, between particles of effective mass meff and
  /// contact length d: how the scenes state their contacts.
  static params from_stiffness(double kn, double e, double mu, double meff, double d, double speed) {
    params c;
    c.kn = kn;
    c.kt = default_kt(kn);
    c.reference_speed = speed;
    c.gamma_n = Shape::gamma_n_for_restitution(e, kn, meff, d, speed);
    c.gamma_t = 0;
    c.mu = mu;
    return c;
  }
};

using linear_spring_dashpot = spring_dashpot<linear_shape, true>;
using linear_frictionless = spring_dashpot<linear_shape, false>;
using hertz_mindlin = spring_dashpot<hertz_shape, true>;  // Silbert's Hertzian law with history (k_t ∝ sqrt(δ/d))
using hertz_frictionless = spring_dashpot<hertz_shape, false>;

}  // namespace rheodem::contact
