// rheodem/contact/wall_loop.hpp — particle–wall forces: the simulation's own law against each
// plane wall (boundary/plane_wall.hpp), with a_j = ∞, m_eff = m_i and d = 2 a_i in the pair
// geometry, the wall's parameters and its velocity. The same two kinds of evaluation as the pair
// loop (Commit, contact/force_loop.hpp), and the wall's own records per particle.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "rheodem/boundary/plane_wall.hpp"
#include "rheodem/contact/contact_sample.hpp"
#include "rheodem/contact/law.hpp"
#include "rheodem/contact/touching.hpp"
#include "rheodem/core/parallel.hpp"
#include "rheodem/core/particles.hpp"

namespace rheodem::contact {

/// Particle–wall forces for NW walls, added to force_out / torque_out; the force the particles
/// exert on each wall is returned in wall_force. Commit and SeparateStep as for pair_forces.
/// Returns the largest δ/(2a) seen.
template <bool Sample, bool Commit, bool SeparateStep, class Law, class Boundary, class Record, std::size_t NW>
double wall_forces(particles& p, const std::array<boundary::basic_plane_wall<typename Law::params>, NW>& walls,
                   std::vector<std::array<Record, NW>>& records,
                   std::vector<std::array<contact_sample, NW>>& samples, const Boundary& box,
                   std::array<vec3, NW>& wall_force, double dt, step_motion step, vec3* force_out,
                   vec3* torque_out) {
  constexpr bool keep_records = Record::stores;
  constexpr bool write_records = keep_records && Commit;
  constexpr bool tangential = Law::has_tangential;
  constexpr bool spin = law_detail::uses_spin<Law>();
  const double dt_history = Commit ? dt : 0.0;
  using Flow = typename Boundary::streaming_type;
  const Flow flow = box.streaming();
  const std::size_t n = p.n_owned();  // ghosts (MPI domains) meet the walls on their own ranks
  const int nt = std::min<int>(parallel::max_threads(), static_cast<int>(std::max<std::size_t>(n / 256, 1)));
  // Per-thread partial wall forces over static blocks, summed in thread order (reproducible).
  std::array<std::array<vec3, NW>, 64> partial{};
  std::array<double, 64> partial_ov{};
  const int nthreads = std::min(nt, 64);
#pragma omp parallel num_threads(nthreads)
  {
    const int t = parallel::thread_id();
    const int T = parallel::num_threads();
    const std::size_t i_begin = n * t / T, i_end = n * (t + 1) / T;
    double mo = 0;
    for (std::size_t i = i_begin; i < i_end; ++i) {
      const double ai = p.radius[i];
      for (std::size_t w = 0; w < NW; ++w) {
        const auto& wall = walls[w];
        const double delta = ai - wall.gap(p.position[i]);
        if (!wall_interacts<Law>(delta, wall.params, ai, [&] { return records[i][w].touching; })) {
          if constexpr (write_records) records[i][w] = Record{};
          if constexpr (Sample) samples[i][w] = {};
          continue;
        }
        geometry g = wall_geometry(wall, ai, p.mass[i], delta);
        const vec3 vij = flow.to_lab(p.velocity[i], p.position[i]) - wall.velocity;  // lab, relative to the wall
        g.vn = dot(vij, g.n);
        if constexpr (tangential) {
          g.vt = vij - g.vn * g.n - cross(ai * p.omega[i], g.n);
          if constexpr (SeparateStep) {
            // the drift velocity; under a streaming field its velocity at the mid-step position
            const vec3& c = step.velocity[i];
            const vec3 cs = flow.to_lab(c, p.position[i] - (0.5 * dt) * c) - wall.velocity;
            g.vt_step = cs - dot(cs, g.n) * g.n - cross(ai * step.omega[i], g.n);
          } else if constexpr (Flow::active) {
            const vec3 dv = flow.relative_velocity((0.5 * dt) * p.velocity[i]);
            g.vt_step = g.vt - (dv - dot(dv, g.n) * g.n);
          } else {
            g.vt_step = g.vt;
          }
        }
        if constexpr (spin) {
          g.wrel = p.omega[i];
          g.wrel_step = SeparateStep ? step.omega[i] : p.omega[i];
        }
        typename Law::template history<double> scratch_history{};
        auto& h = [&]() -> typename Law::template history<double>& {
          if constexpr (write_records) return records[i][w].history();
          else if constexpr (keep_records) return scratch_history = records[i][w].history();
          else return scratch_history;
        }();
        const force_pair fp = Law::evaluate(wall.params, g, h, dt_history);
        if constexpr (write_records) {
          records[i][w].touching = true;
          if constexpr (Record::tracked) {
            records[i][w].age += dt;
            records[i][w].stuck = fp.stuck;
          }
        }
        const vec3 f = fp.fn + fp.ft;
        force_out[i] += f;
        [[maybe_unused]] vec3 tqi{};
        if constexpr (tangential) {
          tqi = fp.total_torque_i(g.n, law_detail::extra_torques<Law>());
          torque_out[i] += tqi;
        }
        partial[t][w] -= f;
        // lever arm from the particle centre to the contact point, (a − δ) along −n
        if constexpr (Sample) samples[i][w] = {(ai - delta) * g.n, fp.fn, fp.ft, tqi, {}};
        mo = std::max(mo, delta / (2 * ai));
      }
    }
    partial_ov[t] = mo;
  }
  double max_ov = 0;
  for (std::size_t w = 0; w < NW; ++w) {
    wall_force[w] = {};
    for (int t = 0; t < nthreads; ++t) wall_force[w] += partial[t][w];
  }
  for (int t = 0; t < nthreads; ++t) max_ov = std::max(max_ov, partial_ov[t]);
  return max_ov;
}

}  // namespace rheodem::contact
