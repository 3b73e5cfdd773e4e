// Built against the installed package by scripts/test.sh: a downstream program that finds
// rheodem with find_package, defines its own contact law (sticky_linear.hpp, outside the library)
// and runs it with walls and gravity, the energy audit and a checkpoint/resume — the library's
// promise that a law is one header in the user's code. Every check is against theory or against
// the uninterrupted run, and any failure exits non-zero.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>

#include <rheodem/rheodem.hpp>

#include "sticky_linear.hpp"

namespace {

int failures = 0;
void check(bool ok, const char* what, double got, double want) {
  std::printf("%s %s: %.10g (expected %.10g)\n", ok ? "ok  " : "FAIL", what, got, want);
  if (!ok) ++failures;
}

using namespace rheodem;
using floor_box = boundary::orthogonal_box<true, true, false>;  // periodic x, y; a floor at z = 0
using sim_t = simulation<user::sticky_linear, floor_box, integrate::velocity_verlet,
                         features<scene_features{.walls = 1, .gravity = true}>>;

/// A 6³ box with a floor wall of the same law and gravity g along −z (dt is set once there are
/// particles).
sim_t make(const user::sticky_params& p, double g) {
  sim_t s;
  s.box = floor_box({0, 0, 0}, {6, 6, 6});
  s.contact = p;
  s.walls[0] = {2, 0.0, +1, {}, p};
  s.gravity.g = {0, 0, -g};
  return s;
}

// 1. The law against a wall under gravity: a damped sphere settles where k_n δ − f_c = m g.
void settles_at_the_force_balance() {
  user::sticky_params p{1e5, 50, 0.5, 0.01};
  sim_t s = make(p, 1.0);
  const double a = 0.5, m = 1.0;
  s.parts.add({3, 3, a - 1e-6}, a, m);
  s.dt = s.collision_time() / 50;
  s.initialize();
  for (int k = 0; k < 40000; ++k) s.advance();
  const double delta = a - s.parts.position[0].z, want = (m * 1.0 + p.cohesion) / p.kn;
  // the damping time 2/γ_n is 0.04, the run 200 of them: converged to round-off
  check(std::abs(delta - want) < 1e-9 * want + 1e-15, "resting overlap on the sticky floor", delta, want);
}

// 2. The range beyond contact, and the energy audit: a sphere leaving the floor at v0 (elastic)
// is held by the well below v_esc = sqrt(2 f_c Δ / m) and turns at separation m v0²/(2 f_c);
// above it, it escapes with v² = v0² − v_esc². While held, the energy audit balances the stored
// energy (the law's normal_energy), the normal damping (its normal_elastic_force) and nothing
// else.
struct flight {
  double max_separation = 0, final_speed = 0, audit_residual = 0 /* largest |ΔE + D| */, dissipated = 0, stored = 0;
};
flight leave_the_floor(double v0, double gamma_n, double steps_per_collision, double duration) {
  user::sticky_params p{1e5, gamma_n, 0.5, 0.01};
  sim_t s = make(p, 0.0);
  const double a = 0.5, m = 1.0;
  s.parts.add({3, 3, a - 1e-9}, a, m, {0, 0, v0});
  s.dt = s.collision_time() / steps_per_collision;
  s.initialize();
  s.advance<true>();
  measure::energy_audit<sim_t> audit;
  audit.start(s);
  flight f;
  while (s.time < duration) {
    s.advance<true>();
    audit.after_step(s);
    // the balance holds at every step, not only at the end (where U may happen to be right)
    if (std::abs(audit.residual()) > std::abs(f.audit_residual)) f.audit_residual = audit.residual();
    f.max_separation = std::max(f.max_separation, s.parts.position[0].z - a);
  }
  f.final_speed = s.parts.velocity[0].z;
  f.dissipated = audit.dissipated_normal();
  f.stored = audit.current().mechanical();
  return f;
}

void held_or_escaping() {
  const double fc = 0.5, range = 0.01, m = 1.0, v_esc = std::sqrt(2 * fc * range / m);
  const double t_c = contact::contact_time_linear(1e5, 0, m);
  {
    const double v0 = 0.95 * v_esc;
    const flight f = leave_the_floor(v0, 0, 50, 2.0);
    const double want = m * v0 * v0 / (2 * fc);
    // a uniform deceleration: velocity Verlet is exact there; the turning point is sampled at
    // the steps, within v dt of the top, (v0 − f_c/m t) dt ≪ 1e-3 of it
    check(std::abs(f.max_separation - want) < 1e-3 * want, "turning separation of a held sphere", f.max_separation, want);
    // Elastic: the stored energy is kept, at every step, over five flights and bounces. In
    // contact the sphere is a harmonic oscillator of ω = π/t_c, on which velocity Verlet's
    // energy deviates from its initial value by up to (ω dt)²/4 of the energy in the spring (it
    // conserves ½ m v² + ½ k x² (1 − (ω dt)²/4) exactly); here (π/50)²/4 ≈ 9.9e-4 of ½ m v0²
    // (measured: 6.5e-4 f_c Δ = 7.2e-4 ½ m v0²). An error in the law's energy fails it by far
    // (a factor 2 in ½ k_n δ²: ~0.9 f_c Δ).
    const double bound = std::pow(std::numbers::pi / 50, 2) / 4 * 0.5 * m * v0 * v0;
    check(std::abs(f.audit_residual) < bound, "energy audit, largest residual / bound, elastic",
          f.audit_residual / bound, 0);
    // damped: the audit books what the dashpot takes, through the law's elastic/total split
    const flight d = leave_the_floor(v0, 5, 50, 2.0);
    check(d.dissipated > 0.1 * fc * range && std::abs(d.audit_residual) < 1e-3 * d.dissipated,
          "energy audit residual / dissipated, damped", d.audit_residual / d.dissipated, 0);
  }
  {
    const double v0 = 1.1 * v_esc;
    const flight f = leave_the_floor(v0, 0, 50, 1.0);
    const double want = std::sqrt(v0 * v0 - v_esc * v_esc);
    // the force switches off at δ = −Δ within one step: an energy error of at most f_c v dt
    const double dt = t_c / 50, tol = fc * v0 * dt / (m * want);
    check(std::abs(f.final_speed - want) < tol, "escape speed beyond the range", f.final_speed, want);
    check(f.max_separation > 2 * range, "escaped (separation / Δ)", f.max_separation / range, 2);
  }
}

// 3. Checkpoint and resume: a damped, sticky handful of spheres dropped on the floor, resumed
// from a checkpoint half way, ends bit-for-bit where the uninterrupted run ends.
void resume_bit_for_bit() {
  user::sticky_params p{1e5, 300, 0.3, 0.01};  // e ≈ 0.2: the spheres land and stay
  auto scene = [&] {
    sim_t s = make(p, 1.0);
    const counter_rng r(7);
    for (int i = 0; i < 8; ++i)
      s.parts.add({0.75 + 1.5 * (i % 4) + 0.2 * r.uniform(2 * i), 2.0 + 2 * (i / 4), 0.55 + 0.3 * r.uniform(2 * i + 1) + 0.1 * i},
                  0.5 - 0.02 * (i % 3), 1.0);
    s.dt = s.collision_time() / 50;
    s.initialize();
    return s;
  };
  const int n = 6000;  // 2.7 time units in all: every sphere lands and stays
  sim_t whole = scene();
  for (int k = 0; k < 2 * n; ++k) whole.advance();

  sim_t first = scene();
  for (int k = 0; k < n; ++k) first.advance();
  const std::string path = (std::filesystem::temp_directory_path() / "rheodem_consumer.ckpt").string();
  io::save_checkpoint(path, first);
  sim_t resumed;
  io::load_checkpoint(path, resumed);
  std::filesystem::remove(path);
  for (int k = 0; k < n; ++k) resumed.advance();

  bool same = whole.parts.size() == resumed.parts.size() && whole.time == resumed.time;
  for (std::size_t i = 0; same && i < whole.parts.size(); ++i)
    same = std::memcmp(&whole.parts.position[i], &resumed.parts.position[i], sizeof(vec3)) == 0 &&
           std::memcmp(&whole.parts.velocity[i], &resumed.parts.velocity[i], sizeof(vec3)) == 0;
  check(same, "resumed run bit-identical (1 = yes)", same, 1);
  // the spheres have landed and stuck: the cohesion formed contacts with the floor
  double lowest = 1e9;
  for (std::size_t i = 0; i < whole.parts.size(); ++i) lowest = std::min(lowest, whole.parts.position[i].z - whole.parts.radius[i]);
  check(lowest < 0 && lowest > -1e-3, "lowest sphere's gap to the floor (in contact)", lowest, 0);
}

// 4. Bad input: the user's validate() names the parameter, and the library reports it.
void bad_input_is_named() {
  user::sticky_params p{1e5, 0, -1, 0.01};
  sim_t s = make(p, 1.0);
  s.parts.add({3, 3, 1}, 0.5, 1.0);
  s.dt = 1e-4;
  std::string what;
  try {
    s.initialize();
  } catch (const rheodem::domain_error& e) {
    what = e.what();
  }
  const bool ok = what.find("cohesion") != std::string::npos;
  std::printf("%s negative cohesion refused: \"%s\"\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

}  // namespace

int main() {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  // the find_package smoke test of the installed headers: a built-in law through a scene
  scenes::binary_collision_params bp;
  const auto r = scenes::binary_collision<contact::linear_spring_dashpot, integrate::leapfrog>(bp);
  check(std::abs(r.restitution - r.restitution_analytic) < 5e-3, "built-in law: restitution", r.restitution,
        r.restitution_analytic);

  settles_at_the_force_balance();
  held_or_escaping();
  resume_bit_for_bit();
  bad_input_is_named();
  std::printf("consumer: %d failure(s)\n", failures);
  return failures == 0 ? 0 : 1;
}
