// rheodem/contact/jkr.hpp — adhesive elastic contact with hysteresis: Johnson–Kendall–Roberts
// (1971), as LAMMPS `pair granular … jkr` and MercuryDPM's adhesive species use it.
//
// With E* the effective modulus, R* = 1/(1/a_i + 1/a_j) (a wall: a_j = ∞) and w the work of
// adhesion (energy per unit area needed to separate the surfaces; twice the surface energy γ of
// identical solids, LAMMPS' `coh` = w/2), the contact radius a follows from the overlap δ through
//   δ = a²/R* − sqrt(2π w a / E*)                                      (Johnson, Contact Mechanics §5.5)
// on its loaded branch (the larger root), and the normal force is
//   F_ne = 4 E* a³/(3 R*) − sqrt(8π w E* a³).
// Hysteresis: a contact forms when the surfaces touch (δ ≥ 0), but once formed it holds — with a
// tensile force — until the overlap falls to −δ_c, δ_c = (3/4) (π² w² R*/E*²)^{1/3}, where the
// loaded branch ends (dδ/da = 0, a_c = (π w R*²/(8 E*))^{1/3}): the interaction range beyond
// contact (range(), reaches_beyond_contact). Under load control the largest tensile force, the
// pull-off force, is (3/2) π w R*, reached at a = (9π w R*²/(8 E*))^{1/3}.
// Damping −γ_n m* v_n along n; a tangential spring–dashpot with history as contact/spring_dashpot.hpp,
// whose Coulomb limit is measured from the adhesive state, μ |F_ne + 2 F_pulloff| (Thornton 1991,
// LAMMPS), so that an adhesive contact resists sliding even at zero net load.
// A scalar law (the contact radius is found by Newton's method on the quartic in sqrt(a)).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "rheodem/contact/collision.hpp"
#include "rheodem/contact/law.hpp"
#include "rheodem/contact/spring_dashpot.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::contact {

struct jkr_params {
  double E_star = 0;       // effective Young's modulus E*
  double w = 0;            // work of adhesion (energy/area)
  double gamma_n = 0;      // normal damping rate (−γ_n m* v_n)
  double kt = 0;           // tangential stiffness
  double gamma_t = 0;      // tangential damping rate
  double mu = 0;           // friction coefficient
  double reference_speed = 1;  // impact speed at which the (elastic, non-adhesive) t_c is quoted

  template <class F> void for_each_field(F&& f) { list_fields(*this, f); }
  template <class F> void for_each_field(F&& f) const { list_fields(*this, f); }
  /// (one list for both: the fields are const where the params are; core/fields.hpp)
  template <class Self, class F> static void list_fields(Self& s, F& f) {
    f("E_star", s.E_star); f("w", s.w); f("gamma_n", s.gamma_n); f("kt", s.kt); f("gamma_t", s.gamma_t);
    f("mu", s.mu); f("reference_speed", s.reference_speed);
  }
  void validate(const char* who = "contact") const {
    const std::string s = std::string(who) + " ";
    detail::require_positive(s + "E_star", E_star);
    detail::require_non_negative(s + "w", w);
    detail::require_non_negative(s + "gamma_n", gamma_n);
    detail::require_non_negative(s + "kt", kt);
    detail::require_non_negative(s + "gamma_t", gamma_t);
    detail::require_non_negative(s + "mu", mu);
    detail::require_positive(s + "reference_speed", reference_speed);
  }
};

/// The JKR relations for one pair (E*, w, R*): contact radius, force, the ends of the branch.
struct jkr_relations {
  double E, w, R;
  /// δ(a) on the loaded branch.
  double overlap(double a) const noexcept { return a * a / R - std::sqrt(2 * std::numbers::pi * w * a / E); }
  /// F(a), positive repulsive.
  double force(double a) const noexcept {
    return 4 * E * a * a * a / (3 * R) - std::sqrt(8 * std::numbers::pi * w * E * a * a * a);
  }
  /// The contact radius where the loaded branch ends, and the overlap there (−δ_c).
  double end_radius() const noexcept { return std::cbrt(std::numbers::pi * w * R * R / (8 * E)); }
  double separation_distance() const noexcept {
    return 0.75 * std::cbrt(std::numbers::pi * std::numbers::pi * w * w * R / (E * E));
  }
  /// (3/2) π w R*: the largest tensile force of the branch.
  double pull_off_force() const noexcept { return 1.5 * std::numbers::pi * w * R; }
  /// The contact radius at overlap δ ≥ −δ_c on the loaded branch: Newton on
  /// g(x) = x⁴/R − c x − δ, x = sqrt(a), c = sqrt(2π w/E*). g is convex for x > 0, so Newton from
  /// a start right of the largest root converges to it monotonically; x0 = max((2cR)^{1/3},
  /// (2 max(δ, 0) R)^{1/4}) is such a start (each half of x0⁴/R bounds one term).
  double contact_radius(double delta) const noexcept {
    if (w == 0) return std::sqrt(R * std::max(delta, 0.0));
    const double c = std::sqrt(2 * std::numbers::pi * w / E);
    const double xm = std::cbrt(c * R / 4);  // the minimum of g: the end of the branch
    double x = std::max(std::cbrt(2 * c * R), std::sqrt(std::sqrt(2 * std::max(delta, 0.0) * R)));
    for (int it = 0; it < 60; ++it) {
      const double g = x * x * x * x / R - c * x - delta;
      const double dg = 4 * x * x * x / R - c;
      if (!(dg > 0)) break;
      const double step = g / dg;
      x -= step;
      if (x < xm) { x = xm; break; }  // beyond the end of the branch (δ < −δ_c): clamp
      if (std::abs(step) <= 1e-15 * x) break;
    }
    return x * x;
  }
};

struct jkr {
  using params = jkr_params;
  template <class R>
  using history = tangential_history<R>;
  static constexpr const char* name = "jkr";
  static constexpr bool has_tangential = true;
  static constexpr bool reaches_beyond_contact = true;

  static jkr_relations relations(const params& p, double ai, double aj) noexcept {
    return {p.E_star, p.w, 1.0 / (1.0 / ai + 1.0 / aj)};
  }
  /// How far beyond contact a formed contact holds: δ_c.
  static double range(const params& p, double ai, double aj) noexcept { return relations(p, ai, aj).separation_distance(); }
  static double pull_off_force(const params& p, double ai, double aj) noexcept {
    return relations(p, ai, aj).pull_off_force();
  }

  static pair_result<double> evaluate(const params& p, const geometry& g, history<double>& h, double dt) noexcept {
    const jkr_relations j = relations(p, g.ai, g.aj);
    const double a = j.contact_radius(g.delta);
    const double fne = j.force(a);
    const double fn_mag = fne - p.gamma_n * g.meff * g.vn;
    pair_result<double> out;
    out.fn = fn_mag * g.n;
    vec3 ut = h.ut + dt * g.vt_step;
    ut -= dot(ut, g.n) * g.n;
    const double gm = p.gamma_t * g.meff;
    vec3 ft = -(p.kt * ut + gm * g.vt);
    const double ft2 = norm2(ft), cap = p.mu * std::abs(fne + 2 * j.pull_off_force());
    out.stuck = ft2 < cap * cap;
    if (!out.stuck) {
      const double scale = ft2 > 0 ? cap / std::sqrt(ft2) : 0.0;
      if (p.kt > 0) {
        const vec3 damp_disp = (gm / p.kt) * g.vt;
        ut = scale * (ut + damp_disp) - damp_disp;
      }
      ft *= scale;
    }
    h.ut = ut;
    out.ft = ft;
    out.lever_i = g.ai;
    out.lever_j = g.aj;
    return out;
  }

  /// The potential of F_ne along the loaded branch, zero at first touch (δ = 0):
  /// U(a) = 8E*a⁵/(15R²) − (4/(3R)) sqrt(2π w E*) a^{7/2} + π w a²  (∫ F dδ with δ(a) above).
  static double normal_energy(const params& p, const geometry& g) noexcept {
    const jkr_relations j = relations(p, g.ai, g.aj);
    auto U = [&](double a) {
      return 8 * j.E * std::pow(a, 5) / (15 * j.R * j.R) -
             4 / (3 * j.R) * std::sqrt(2 * std::numbers::pi * j.w * j.E) * std::pow(a, 3.5) + std::numbers::pi * j.w * a * a;
    };
    return U(j.contact_radius(g.delta)) - U(j.contact_radius(0.0));
  }
  static double normal_elastic_force(const params& p, const geometry& g) noexcept {
    const jkr_relations j = relations(p, g.ai, g.aj);
    return j.force(j.contact_radius(g.delta));
  }
  static double history_energy(const params& p, const geometry&, const history<double>& h) noexcept {
    return 0.5 * p.kt * norm2(h.ut);
  }
  /// The elastic Hertz contact time (adhesion neglected) at the reference speed, equal spheres.
  static double collision_time(const params& p, double meff, double d) {
    const double R = 0.25 * d;
    return contact_time_hertz(4.0 / 3.0 * p.E_star * std::sqrt(R) * std::sqrt(d), d, meff, p.reference_speed);
  }
  /// The Hertz stiffness 2E* a at δ = max_overlap_fraction · d (adhesion only softens it there).
  static double max_stiffness(const params& p, double d, double max_overlap_fraction) noexcept {
    return 2 * p.E_star * std::sqrt(0.25 * d * max_overlap_fraction * d);
  }
};

}  // namespace rheodem::contact
