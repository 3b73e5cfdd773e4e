// rheodem/contact/law.hpp — what a contact law is.
//
// A law is a small type (in the manner of HOOMD-blue's pair evaluators): nothing else in the
// library knows which law it is. It provides
//   params                         its parameters: validate(who) naming `who` in errors, and
//                                  for_each_field(f) (name, double&) for checkpoints and bindings;
//   history<R>                     its per-contact state for number type R (an empty struct for a
//                                  law without memory); history<double> is stored per contact, is
//                                  trivially copyable, and has reverse() (the same contact seen
//                                  from the other particle); zip(f, h...) visits its fields in step;
//   name                           e.g. "linear+friction", part of a checkpoint's layout;
//   has_tangential, uses_spin      which velocities the loop must compute (vt, vt_step; wrel);
//   evaluate(params, pair_geometry<R>, history<R>&, dt) → pair_result<R>
//                                  forces and torques on both bodies (the tangential force's lever
//                                  arms, and with extra_torques pure torques), the history advanced
//                                  over a step of dt (dt = 0: evaluate-only, the history as stored);
//   normal_energy(params, geometry), normal_elastic_force(params, geometry), history_energy
//                                  for the energy audit (measure/energy.hpp): the potential of the
//                                  conservative normal force, that force, the energy stored in the
//                                  history (springs) — geometry with δ, d, a_i, a_j set;
//   collision_time(params, meff, d), max_stiffness(params, d, max overlap fraction)
//                                  for dt = t_c/N, the order parameter's t* and the stability check;
// and optionally
//   vectorizable = true            evaluate is a template on R that also accepts the SIMD lanes'
//                                  number type (contact/lanes.hpp): the batched loop evaluates W
//                                  contacts at once; otherwise the scalar loop runs it;
//   range(params, a_i, a_j) > 0    with reaches_beyond_contact: the law still acts on a touching
//                                  pair that has separated by less than the range (cohesion with
//                                  hysteresis); new contacts still form only on overlap, δ > 0.
// The same law serves particle–particle and particle–wall contacts (boundary/plane_wall.hpp):
// against a wall a_j = +∞ and ω_j = 0.
//
// One law, several instruction sets: evaluate is written once as a template on its number type,
// and the scalar loop (R = double), the lanes (R = lanes::basic_real<W>) and the walls instantiate
// it. The helpers below give double the lane helpers' names (select, vec_t, mask_t), so a law
// reads the same for both.
#pragma once

#include <concepts>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include "rheodem/contact/lanes.hpp"
#include "rheodem/core/vec3.hpp"

namespace rheodem::contact {

/// The vector and mask types that go with a number type: vec3 and bool for double, the lane
/// types for lanes::basic_real<W>.
template <class R>
struct number_traits {
  using vec = vec3;
  using mask = bool;
};
#if RHEODEM_HAS_LANES
template <int W>
struct number_traits<lanes::basic_real<W>> {
  using vec = lanes::basic_vec<W>;
  using mask = lanes::basic_mask<W>;
};
#endif
template <class R>
using vec_t = typename number_traits<R>::vec;
template <class R>
using mask_t = typename number_traits<R>::mask;

/// a where m, else b — the scalar form of lanes::select.
[[gnu::always_inline]] inline double select(bool m, double a, double b) noexcept { return m ? a : b; }
[[gnu::always_inline]] inline vec3 select(bool m, const vec3& a, const vec3& b) noexcept { return m ? a : b; }

/// What the loop computes for one interacting pair and hands to the law. All vectors in the lab
/// frame, relative to j; "i" is the particle whose force the law returns first.
template <class R>
struct pair_geometry {
  vec_t<R> n;        // unit normal n = r_ij/|r_ij|, pointing from j to i (A.1)
  R delta;           // overlap a_i + a_j − |r_ij| (negative only for laws that reach beyond contact)
  R d;               // a_i + a_j (2 a_i against a wall): the length in f(δ/d)
  R ai, aj;          // radii; against a wall a_j = +∞
  R meff;            // m_i m_j / (m_i + m_j); m_i against a wall
  R vn;              // v_ij · n (negative while approaching)
  vec_t<R> vt;       // relative tangential velocity of the contact points (A.3), as the damping sees it
  vec_t<R> vt_step;  // the same over the step: the tangential history advances by dt · vt_step
  vec_t<R> wrel;     // ω_i − ω_j (ω_i against a wall), laws with uses_spin only
  vec_t<R> wrel_step;  // the same over the step
};
// vt and vt_step differ where the integrator's force evaluation sees other velocities than its
// drift (leapfrog and Gear see predicted end-of-step velocities; the history must follow the
// relative displacement over the step, i.e. the drift velocities), and under shear, where the
// relative streaming velocity over the step is that of the mid-step separation.

/// What a law returns: the force on i in its normal and tangential parts (j receives −(fn + ft);
/// the stress split and the energy audit need the parts), the torques on both bodies, and whether
/// the contact is stuck (its untruncated tangential force inside the Coulomb cone).
/// The torques are the moments of the tangential force about the two centres, given by its lever
/// arms (τ_i = −lever_i n × F_t, τ_j = −lever_j n × F_t: the force acts at the contact point), plus,
/// for laws with `extra_torques`, the pure torques in torque_i/torque_j (rolling resistance,
/// twisting). The loop forms the moments itself, where it stores them: computed inside the law
/// they would stay live across its other results (measured: the batched loop 5 % slower).
template <class R>
struct pair_result {
  vec_t<R> fn, ft;
  R lever_i, lever_j;
  vec_t<R> torque_i, torque_j;  // the pure torques (laws with extra_torques only)
  mask_t<R> stuck;
  /// The total torques on i and j.
  [[gnu::always_inline]] vec_t<R> total_torque_i(const vec_t<R>& n, bool extra) const noexcept {
    const vec_t<R> m = (-lever_i) * cross(n, ft);
    return extra ? m + torque_i : m;
  }
  [[gnu::always_inline]] vec_t<R> total_torque_j(const vec_t<R>& n, bool extra) const noexcept {
    const vec_t<R> m = (-lever_j) * cross(n, ft);
    return extra ? m + torque_j : m;
  }
};

// The scalar names used throughout the library.
using geometry = pair_geometry<double>;
using force_pair = pair_result<double>;

/// The empty history of a law without memory.
template <class R>
struct no_history {
  void reverse() noexcept {}
  template <class F, class... H>
  static void zip(F&&, H&...) noexcept {}
};

namespace law_detail {
template <class Law>
constexpr bool vectorizable() {
  if constexpr (requires { Law::vectorizable; }) return Law::vectorizable;
  else return false;
}
template <class Law>
constexpr bool uses_spin() {
  if constexpr (requires { Law::uses_spin; }) return Law::uses_spin;
  else return false;
}
template <class Law>
constexpr bool extra_torques() {
  if constexpr (requires { Law::extra_torques; }) return Law::extra_torques;
  else return false;
}
template <class Law>
constexpr bool reaches_beyond_contact() {
  if constexpr (requires { Law::reaches_beyond_contact; }) return Law::reaches_beyond_contact;
  else return false;
}
}  // namespace law_detail

/// The contract, checked at compile time where a simulation is composed.
template <class L>
concept contact_law =
    requires { typename L::params; typename L::template history<double>; } &&
    std::is_trivially_copyable_v<typename L::template history<double>> &&
    requires(const typename L::params& p, typename L::params& q, const pair_geometry<double>& g,
             typename L::template history<double>& h, double x) {
      { L::name } -> std::convertible_to<const char*>;
      { L::has_tangential } -> std::convertible_to<bool>;
      { L::evaluate(p, g, h, x) } -> std::same_as<pair_result<double>>;
      p.validate("contact");
      q.for_each_field([](const char*, double&) {});
      h.reverse();
      { L::normal_energy(p, g) } -> std::convertible_to<double>;
      { L::normal_elastic_force(p, g) } -> std::convertible_to<double>;
      { L::history_energy(p, g, h) } -> std::convertible_to<double>;
      { L::collision_time(p, x, x) } -> std::convertible_to<double>;
      { L::max_stiffness(p, x, x) } -> std::convertible_to<double>;
    };

/// Visit the parameters of a const params object read-only, f(name, const double&): a law writes
/// one non-const for_each_field (the contract); readers such as checkpoints need no second one.
template <class Params, class F>
void for_each_param(const Params& p, F&& f) {
  if constexpr (requires { p.for_each_field([](const char*, const double&) {}); }) {
    p.for_each_field(f);
  } else {
    // for_each_field only hands out references; nothing is written through them here
    const_cast<Params&>(p).for_each_field([&](const char* name, double& v) { f(name, std::as_const(v)); });
  }
}

/// A law's full name (its `name`, or `full_name()` for a composite such as with_rolling<Law>).
template <class L>
std::string law_name() {
  if constexpr (requires { L::full_name(); }) return L::full_name();
  else return L::name;
}

/// +∞: a wall's radius in pair_geometry::aj.
inline constexpr double wall_radius = std::numeric_limits<double>::infinity();

}  // namespace rheodem::contact
