// rheodem/contact/rolling_resistance.hpp — rolling resistance as a part of a law: any law of
// the contract plus a spring–dashpot–slider on the relative rolling of the two surfaces (LAMMPS
// `pair granular … rolling sds`; Luding 2008; Wang et al., Particuology 23, 2015, for the rolling
// velocity).
//
//   v_r = R* (ω_i − ω_j) × n                 the rolling velocity, R* = 1/(1/a_i + 1/a_j)
//   u_r ← u_r + dt v_r,step, kept in the tangent plane (its length preserved, as LAMMPS does)
//   F_r = −k_r u_r − γ_r v_r,   |F_r| ≤ μ_r |F_n|   (u_r truncated onto the cone, as u_t is)
//   τ_i = R* n × F_r,  τ_j = −τ_i               a pure torque pair: no force, no change of P or L
// The rolling torque is independent of the tangential force. With the cap reached it is
// μ_r |F_n| R*: a sphere rolling on a plane then decelerates at (5/7) μ_r g (tested).
// The composite keeps the base law's physics, its name (+ "+rolling") and its parameters, to which
// it adds k_roll, gamma_roll, mu_roll; its history is the base history plus u_r. It runs in the
// scalar loop.
#pragma once

#include <cmath>
#include <string>
#include <utility>

#include "rheodem/contact/law.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::contact {

template <class BaseParams>
struct rolling_params : BaseParams {
  double k_roll = 0;      // rolling stiffness (force/length, as k_t)
  double gamma_roll = 0;  // rolling damping coefficient (force·time/length)
  double mu_roll = 0;     // rolling friction coefficient (dimensionless: |F_r| ≤ μ_r |F_n|)

  template <class F> void for_each_field(F&& f) { list_fields(*this, f); }
  template <class F> void for_each_field(F&& f) const { list_fields(*this, f); }
  /// (one list for both: the fields are const where the params are; core/fields.hpp)
  template <class Self, class F> static void list_fields(Self& s, F& f) {
    s.BaseParams::for_each_field(f);
    f("k_roll", s.k_roll); f("gamma_roll", s.gamma_roll); f("mu_roll", s.mu_roll);
  }
  void validate(const char* who = "contact") const {
    BaseParams::validate(who);
    const std::string w = std::string(who) + " ";
    detail::require_non_negative(w + "k_roll", k_roll);
    detail::require_non_negative(w + "gamma_roll", gamma_roll);
    detail::require_non_negative(w + "mu_roll", mu_roll);
  }
};

template <class BaseHistory>
struct rolling_history_of : BaseHistory {
  vec3 ur{};  // elastic rolling displacement
  void reverse() noexcept {
    BaseHistory::reverse();
    // (ω_i − ω_j) × n is symmetric under i ↔ j (both factors change sign): u_r does not
  }
};

namespace law_detail {
inline constexpr char rolling_tag[] = "+rolling";
}

template <class Base>
struct with_rolling {
  using base = Base;
  using params = rolling_params<typename Base::params>;
  template <class R>
  using history = rolling_history_of<typename Base::template history<double>>;
  static constexpr bool has_tangential = true;
  static constexpr bool uses_spin = true;
  static constexpr bool extra_torques = true;
  static constexpr bool reaches_beyond_contact = law_detail::reaches_beyond_contact<Base>();
  static constexpr const char* name = Base::name;  // the base's; law_name() adds "+rolling"
  static std::string full_name() { return std::string(Base::name) + law_detail::rolling_tag; }

  static double range(const params& p, double ai, double aj) noexcept {
    if constexpr (reaches_beyond_contact) return Base::range(p, ai, aj);
    else return 0.0 * ai * aj;
  }

  static pair_result<double> evaluate(const params& p, const geometry& g, history<double>& h, double dt) noexcept {
    pair_result<double> out = Base::evaluate(p, g, h, dt);
    const double R = 1.0 / (1.0 / g.ai + 1.0 / g.aj);
    const vec3 vr = R * cross(g.wrel, g.n), vr_step = R * cross(g.wrel_step, g.n);
    vec3 ur = h.ur;
    // into the current tangent plane, length preserved (LAMMPS pair granular)
    const double len = norm(ur);
    ur -= dot(ur, g.n) * g.n;
    if (const double l2 = norm(ur); l2 > 0) ur *= len / l2;
    ur += dt * vr_step;
    vec3 fr = -(p.k_roll * ur + p.gamma_roll * vr);
    const double fr2 = norm2(fr), cap = p.mu_roll * norm(out.fn);
    if (fr2 > cap * cap) {
      const double scale = cap / std::sqrt(fr2);
      if (p.k_roll > 0) {
        const vec3 damp_disp = (p.gamma_roll / p.k_roll) * vr;
        ur = scale * (ur + damp_disp) - damp_disp;
      } else {
        ur = {};
      }
      fr *= scale;
    }
    h.ur = ur;
    // the pure torques of the rolling resistance, on top of the base law's (it may have none)
    const vec3 tau = R * cross(g.n, fr);
    if constexpr (law_detail::extra_torques<Base>()) {
      out.torque_i += tau;
      out.torque_j -= tau;
    } else {
      out.torque_i = tau;
      out.torque_j = -tau;
    }
    return out;
  }

  static double normal_energy(const params& p, const geometry& g) noexcept { return Base::normal_energy(p, g); }
  static double normal_elastic_force(const params& p, const geometry& g) noexcept {
    return Base::normal_elastic_force(p, g);
  }
  /// The base law's stored energy plus the rolling spring's ½ k_r |u_r|².
  static double history_energy(const params& p, const geometry& g, const history<double>& h) noexcept {
    return Base::history_energy(p, g, h) + 0.5 * p.k_roll * norm2(h.ur);
  }
  static double collision_time(const params& p, double meff, double d) { return Base::collision_time(p, meff, d); }
  static double max_stiffness(const params& p, double d, double f) noexcept { return Base::max_stiffness(p, d, f); }
  static params from_stiffness(double kn, double e, double mu, double meff, double d, double speed)
    requires requires { Base::from_stiffness(kn, e, mu, meff, d, speed); }
  {
    params c;
    static_cast<typename Base::params&>(c) = Base::from_stiffness(kn, e, mu, meff, d, speed);
    return c;
  }
};

}  // namespace rheodem::contact
