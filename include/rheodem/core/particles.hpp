// rheodem/core/particles.hpp — structure-of-arrays particle storage.
//
// Each field is one contiguous array (Cabana-style named fields); a vec3 field stores its three
// components together, as LAMMPS' x[i][3] does, because every kernel reads all three at once.
// Indices [0, n_owned) are the particles this process integrates; [n_owned, size()) are ghost
// copies of other processes' particles under MPI domain decomposition (parallel/grid_domain.hpp):
// the neighbour list pairs them with owned particles only, the integrators never move them, and
// the domain refreshes them every step. With a single domain there are none (periodic images are
// the neighbour list's image shifts). Every particle carries a global `id` that never changes, so
// that contact history is keyed by ids and survives re-sorting, rebuilds and migration.
#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

#include "rheodem/core/error.hpp"
#include "rheodem/core/vec3.hpp"

namespace rheodem {

struct particles {
  std::vector<vec3> position;
  std::vector<vec3> velocity;       // peculiar velocity under Lees–Edwards/SLLOD, lab otherwise
  std::vector<vec3> omega;          // angular velocity
  std::vector<vec3> force;
  std::vector<vec3> torque;
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<double> inv_mass;
  std::vector<double> inv_inertia;  // 1 / (2/5 m a²), solid spheres
  std::vector<std::uint32_t> id;    // global, permanent

  std::size_t ghosts = 0;            // trailing ghost copies (MPI domains); 0 in a single domain

  std::size_t size() const noexcept { return position.size(); }
  std::size_t n_owned() const noexcept { return position.size() - ghosts; }

  /// Append a solid sphere of radius a and mass m; returns its local index.
  std::size_t add(const vec3& x, double a, double m, const vec3& v = {}, const vec3& w = {}) {
    detail::require_positive("radius", a);
    detail::require_positive("mass", m);
    position.push_back(x);
    velocity.push_back(v);
    omega.push_back(w);
    force.push_back({});
    torque.push_back({});
    radius.push_back(a);
    mass.push_back(m);
    inv_mass.push_back(1.0 / m);
    inv_inertia.push_back(1.0 / (0.4 * m * a * a));
    id.push_back(static_cast<std::uint32_t>(id.size()));
    return position.size() - 1;
  }

  void reserve(std::size_t n) {
    for_each_array([n](auto& a) { a.reserve(n); });
  }

  /// Reorder every field so that new index k holds old index order[k] (order is a permutation).
  void permute(const std::vector<std::uint32_t>& order) {
    for_each_array([&order](auto& a) {
      auto copy = a;
      for (std::size_t k = 0; k < order.size(); ++k) a[k] = copy[order[k]];
    });
  }

  /// Every per-particle array by name (core/fields.hpp): checkpoints, bindings.
  template <class F>
  void for_each_field(F&& f) {
    list(*this, f);
  }
  template <class F>
  void for_each_field(F&& f) const {
    list(*this, f);
  }
  /// Apply f to every per-particle array (storage-agnostic code: permutation, I/O).
  template <class F>
  void for_each_array(F&& f) {
    list(*this, [&](const char*, auto& a) { f(a); });
  }
  template <class F>
  void for_each_array(F&& f) const {
    list(*this, [&](const char*, auto& a) { f(a); });
  }

  /// Largest radius held here, ghosts included (so that a neighbour grid built over owned and
  /// ghost particles is wide enough for every pair; a distributed simulation's law reach takes
  /// the maximum over ranks).
  double max_radius() const noexcept {
    double r = 0;
    for (double a : radius) r = a > r ? a : r;
    return r;
  }
  double total_mass() const noexcept { return std::accumulate(mass.begin(), mass.end(), 0.0); }

private:
  template <class Self, class F>
  static void list(Self& s, F&& f) {
    f("position", s.position); f("velocity", s.velocity); f("omega", s.omega); f("force", s.force);
    f("torque", s.torque); f("radius", s.radius); f("mass", s.mass); f("inv_mass", s.inv_mass);
    f("inv_inertia", s.inv_inertia); f("id", s.id);
  }
};

}  // namespace rheodem
