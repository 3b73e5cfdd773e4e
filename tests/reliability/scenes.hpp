// tests/reliability/scenes.hpp — small scenes shared by the reliability tests: a sheared
// Lees–Edwards box with friction and a walled box under gravity (a miniature Couette slice).
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "rheodem/boundary/lees_edwards.hpp"
#include "rheodem/boundary/periodic_box.hpp"
#include "rheodem/contact/collision.hpp"
#include "rheodem/core/rng.hpp"
#include "rheodem/scenes/homogeneous_shear.hpp"
#include "rheodem/simulation.hpp"

namespace rheodem::testing {

template <class Integrator>
using sheared_sim = simulation<contact::linear_spring_dashpot, boundary::lees_edwards, Integrator>;

/// Homogeneous shear in a 6 d box at ν = 0.6, μ = 0.5, k* = 1e4 (≈ 250 particles).
template <class Sim>
void setup_small_shear(Sim& s, std::uint64_t seed = 7, double nu = 0.6) {
  scenes::homogeneous_shear_params p;
  p.nu = nu;
  p.box = 6;
  p.kstar = 1e4;
  p.seed = seed;
  p.initial_temperature = 0.1;
  scenes::setup_homogeneous_shear(s, p);
}

using walled_box = boundary::orthogonal_box<true, false, false>;
template <class Integrator>
using walled_sim = simulation<contact::linear_spring_dashpot, walled_box, Integrator, features<scene_features{.walls = 3, .gravity = true}>>;

/// A miniature Couette slice: periodic in x, walls at y = 0 (moving in x) and y = 6, a floor at
/// z = 0, gravity −z; particles start on a loose lattice with random velocities and rain down.
template <class Sim>
void setup_walled(Sim& s, std::uint64_t seed = 3) {
  const double L = 6, H = 8;
  s.box = walled_box({0, 0, 0}, {L, L, H});
  const double kn = 2e4, meff = 0.5;
  s.contact.kn = kn;
  s.contact.kt = contact::default_kt(kn);
  s.contact.gamma_n = contact::gamma_n_from_restitution(0.7, kn, meff);
  s.contact.mu = 0.5;
  auto wall_params = s.contact;
  wall_params.gamma_n = contact::gamma_n_from_restitution(0.7, kn, 1.0);
  wall_params.gamma_t = 20;
  s.walls[0] = {1, 0.0, +1, {0.5, 0, 0}, wall_params};
  s.walls[1] = {1, L, -1, {0, 0, 0}, wall_params};
  s.walls[2] = {2, 0.0, +1, {0, 0, 0}, wall_params};
  s.gravity.g = {0, 0, -1};
  const counter_rng rng(seed, 1);
  std::uint64_t c = 0;
  for (double z = 0.6; z < H - 0.5; z += 1.05)
    for (double y = 0.6; y < L - 0.5; y += 1.05)
      for (double x = 0.5; x < L; x += 1.0) {
        const vec3 v{rng.normal(c), rng.normal(c + 1), rng.normal(c + 2)};
        c += 3;
        s.parts.add({x, y, z}, 0.5, 1.0, 2.0 * v);
      }
  s.nlist.skin = 0.3;
  s.dt = s.collision_time() / 50;
}

/// Byte-for-byte equality of two vectors of trivially copyable values.
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

}  // namespace rheodem::testing
