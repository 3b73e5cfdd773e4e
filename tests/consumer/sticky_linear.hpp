// A user's contact law, written outside the library against the contract of
// rheodem/contact/law.hpp (docs/extending.md walks through it): linear spring–dashpot repulsion
// and a constant cohesive force f_c that holds a formed contact up to a separation Δ (a
// square-well cohesion with hysteresis: contacts still form at touching, δ ≥ 0, and break at
// δ = −Δ). Frictionless, so it keeps no history.
//
//   F_n = (k_n max(δ, 0) − f_c − γ_n m_eff v_n) n   for −Δ ≤ δ, the contact formed
//   U(δ) = ½ k_n max(δ, 0)² − f_c δ                  (zero at first touch)
//
// A pair released at rest from δ = 0 is held if it cannot climb the well: it escapes only with
// ½ m_eff v² > f_c Δ at δ = 0 (elastic, γ_n = 0). A contact that breaks loses f_c Δ (the
// hysteresis), which no energy term holds.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include <rheodem/dem.hpp>

namespace user {

struct sticky_params {
  double kn = 1e5;       // normal stiffness (force/length)
  double gamma_n = 0;    // normal damping (1/time, multiplies m_eff)
  double cohesion = 0;   // f_c (force)
  double range = 0;      // Δ (length): how far beyond touching a formed contact holds

  /// Names `who` (e.g. "wall 0") and the parameter in the error.
  void validate(const char* who = "contact") const {
    const std::string w = std::string(who) + " ";
    if (!(kn > 0) || !std::isfinite(kn)) throw rheodem::domain_error(w + "kn", kn, "finite and > 0");
    if (!(gamma_n >= 0) || !std::isfinite(gamma_n)) throw rheodem::domain_error(w + "gamma_n", gamma_n, "finite and >= 0");
    if (!(cohesion >= 0) || !std::isfinite(cohesion)) throw rheodem::domain_error(w + "cohesion", cohesion, "finite and >= 0");
    if (!(range >= 0) || !std::isfinite(range)) throw rheodem::domain_error(w + "range", range, "finite and >= 0");
  }
  /// Every parameter by name, for checkpoints (and bindings).
  template <class F>
  void for_each_field(F&& f) {
    f("kn", kn);
    f("gamma_n", gamma_n);
    f("cohesion", cohesion);
    f("range", range);
  }
};

struct sticky_linear {
  using params = sticky_params;
  template <class R>
  using history = rheodem::contact::no_history<R>;
  static constexpr const char* name = "user-sticky-linear";
  static constexpr bool has_tangential = false;
  static constexpr bool reaches_beyond_contact = true;

  static double range(const params& p, double, double) noexcept { return p.range; }

  static rheodem::contact::force_pair evaluate(const params& p, const rheodem::contact::geometry& g, history<double>&,
                                               double) noexcept {
    rheodem::contact::force_pair out{};
    out.fn = (normal_elastic_force(p, g) - p.gamma_n * g.meff * g.vn) * g.n;
    out.stuck = false;  // frictionless: never an enduring contact
    return out;
  }

  // The energy audit (rheodem/measure/energy.hpp): the potential of the conservative force, the
  // force, and the energy the history holds.
  static double normal_energy(const params& p, const rheodem::contact::geometry& g) noexcept {
    const double d = std::max(g.delta, 0.0);
    return 0.5 * p.kn * d * d - p.cohesion * g.delta;
  }
  static double normal_elastic_force(const params& p, const rheodem::contact::geometry& g) noexcept {
    return p.kn * std::max(g.delta, 0.0) - p.cohesion;
  }
  static double history_energy(const params&, const rheodem::contact::geometry&, const history<double>&) noexcept {
    return 0;
  }

  // The time step (dt = t_c/N) and the stability check.
  static double collision_time(const params& p, double meff, double) {
    return rheodem::contact::contact_time_linear(p.kn, p.gamma_n, meff);
  }
  static double max_stiffness(const params& p, double, double) noexcept { return p.kn; }
};

static_assert(rheodem::contact::contact_law<sticky_linear>);

}  // namespace user
