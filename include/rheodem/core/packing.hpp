// rheodem/core/packing.hpp — dense random packings of spheres at a target solid fraction,
// reproducible from a seed (docs/design.md, Packings).
//
// Protocol: (1) insert N centres uniformly at random in the box (overlaps allowed) with radii at
// 30 % of their target; (2) grow all radii geometrically to their target while minimising the
// harmonic overlap energy of frictionless soft spheres (FIRE, below: fictitious dynamics, not a
// time integration); (3) keep relaxing at the final radius until max δ/d is below the bound.
// Friction is switched on by the caller afterwards. The solid fraction is exact by construction
// (N π d³/6 / V with the target radii); what the protocol controls is the residual overlap, which
// it reports. Monodisperse frictionless spheres jam near random close packing (φ_J ≈ 0.64),
// so at ν = 0.64 a residual max δ/d of a few 1e-3 remains (measured: 3–6e-3); below ν ≈ 0.63
// the 1e-3 bound is reached. Works for any orthogonal box, periodic or with walls along non-periodic axes
// (positions are kept at least one radius inside a non-periodic face). A packing depends on its
// parameters and seed only: the same particles, bit for bit, for every thread count.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

#include "rheodem/boundary/periodic_box.hpp"
#include "rheodem/contact/spring_dashpot.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/core/particles.hpp"
#include "rheodem/core/rng.hpp"
#include "rheodem/contact/detail/pair_kinematics.hpp"
#include "rheodem/neighbor/verlet_list.hpp"

namespace rheodem {

struct packing_params {
  double solid_fraction = 0.62;   // target ν
  double diameter = 1;            // mean diameter
  double polydispersity = 0;      // diameters uniform in d (1 ± p); 0 = monodisperse
  double density = 6 / std::numbers::pi;  // solid density ρ_s (m = ρ_s π d³/6; 1 for d = 1)
  std::uint64_t seed = 1;
  double max_overlap = 1e-3;      // stop when max δ/d is below this
  int growth_iterations = 4000;
  int max_relax_iterations = 20000;
};

struct packing_report {
  std::size_t n = 0;
  double solid_fraction = 0;      // achieved (nominal) ν
  double max_overlap = 0;         // achieved max δ/d
  int iterations = 0;
};

namespace detail {
/// The harmonic overlap forces of the packing's fictitious dynamics (frictionless linear springs,
/// kn = 1, γ_n = 0: no velocity enters) into p.force, each pair once
/// from its listed i; returns the largest δ/d. The packing's own loop rather than a simulation of
/// its own: that would compile a second copy of the engine's force loop, rebuild and state, for
/// this one-off use, in every TU that builds a scene (docs/performance.md, Compile time).
///
/// The pairs' forces are computed in parallel, each into its slot, and added to the particles
/// serially in list order: the packing is the same for every thread count, and its forces are the
/// bits of the engine's scalar loop on one thread (the same branch vector, law and order of sums).
template <class Box>
double packing_overlap_forces(particles& p, const neighbor::verlet_list& nl, const Box& box,
                              const contact::spring_dashpot_params& prm, std::vector<vec3>& pair_force,
                              std::vector<unsigned char>& touching) {
  using law = contact::linear_frictionless;
  const auto shift = contact::loop_detail::image_shifts(box);
  const vec3* const x = p.position.data();
  const double* const radius = p.radius.data();
  const double* const mass = p.mass.data();
  const std::uint32_t* const offsets = nl.offsets.data();
  const std::uint32_t* const partner = nl.partner.data();
  const pair_image* const image = nl.image.data();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  pair_force.resize(nl.size());
  touching.resize(nl.size());
  vec3* const pf = pair_force.data();
  unsigned char* const touch = touching.data();
  double max_ov = 0;
  // (threads only where there is work for them: a small packing runs its 10⁴ passes faster alone)
#pragma omp parallel for schedule(static) reduction(max : max_ov) if (n >= 2048)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const vec3 xi = x[i];
    const double ai = radius[i], mi = mass[i];
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      const std::uint32_t j = partner[k];
      const auto pair = contact::loop_detail::branch(xi, ai, x, radius, shift.data(), image, j, k);
      touch[k] = pair.touching();
      if (!touch[k]) continue;
      const contact::geometry g = contact::loop_detail::normal_geometry(pair, ai, radius[j], mi, mass[j], vec3{});
      law::history<double> h{};
      const contact::force_pair fp = law::evaluate(prm, g, h, 0.0);
      pf[k] = fp.fn + fp.ft;
      max_ov = std::max(max_ov, g.delta / pair.rsum);
    }
  }
  vec3* const F = p.force.data();
  for (std::ptrdiff_t i = 0; i < n; ++i) F[i] = {};
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    vec3 fi{};
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k)
      if (touch[k]) {
        fi += pf[k];
        F[partner[k]] -= pf[k];
      }
    F[i] += fi;
  }
  return max_ov;
}
}  // namespace detail

/// Fill `box` with spheres at the target solid fraction. Returns the particles and a report.
template <class Box>
particles make_packing(const Box& box, const packing_params& in, packing_report* report = nullptr) {
  detail::require_open("solid fraction", in.solid_fraction, 0.0, 0.66);
  detail::require_positive("diameter", in.diameter);
  detail::require_closed("polydispersity", in.polydispersity, 0.0, 0.5);
  detail::require_positive("density", in.density);
  const counter_rng rng(in.seed, 0x9ac3);
  auto cur = rng.make_cursor();
  const double V = box.volume();
  const vec3 L = box.length();

  // Diameters: draw until the target volume is reached (exact ν by rescaling at the end).
  std::vector<double> diam;
  double vol = 0;
  const double target_vol = in.solid_fraction * V;
  while (vol < target_vol) {
    const double d = in.diameter * (1 + in.polydispersity * (2 * cur.uniform() - 1));
    const double v = std::numbers::pi * d * d * d / 6;
    if (vol + 0.5 * v > target_vol) break;
    diam.push_back(d);
    vol += v;
  }
  if (diam.size() < 2) throw configuration_error("packing: the box is too small for two particles");
  const double scale = std::cbrt(target_vol / vol);
  for (double& d : diam) d *= scale;

  // The fictitious dynamics' state: the particles, a copy of the box (a rebuild updates a
  // sliding box's bookkeeping), the neighbour list and the pair forces' scratch.
  particles parts;
  Box b = box;
  neighbor::verlet_list nlist;
  contact::spring_dashpot_params law_params;
  law_params.kn = 1.0;
  std::vector<vec3> pair_force;
  std::vector<unsigned char> touching;
  std::vector<std::uint32_t> order;
  double max_overlap = 0;
  const double g0 = 0.3;   // start radii at 30 % of the target
  for (double d : diam) {
    vec3 x;
    for (int a = 0; a < 3; ++a) {
      const double margin = Box::periodic[a] ? 0.0 : 0.5 * d;
      x[a] = box.lo[a] + margin + (L[a] - 2 * margin) * cur.uniform();
    }
    parts.add(x, 0.5 * d * g0, in.density * std::numbers::pi * d * d * d / 6);
  }
  const std::size_t n = parts.size();
  std::vector<double> target_radius(n);
  for (std::size_t i = 0; i < n; ++i) target_radius[i] = parts.radius[i] / g0;
  nlist.skin = 0.25 * in.diameter;
  if constexpr (Box::tilted_images) {
    // Sliding (Lees–Edwards) images need a box at least two list cutoffs long along x
    // (neighbor/verlet_list.hpp); a box that short (a scene with a thin skin) packs with a thinner
    // skin, 90 % of the room. A box of 2 (d_max + 0.28 d) and more keeps d/4 and packs as the
    // periodic box does.
    const double d_max = *std::max_element(diam.begin(), diam.end());
    const double room = 0.5 * L.x - d_max;
    if (!(room > 0)) throw domain_error("packing box length along x (sliding images)", L.x, "> 2 d_max");
    nlist.skin = std::min(nlist.skin, 0.9 * room);
  }
  // A rebuild as the engine's: wrap, sort spatially, list; the fictitious velocities v (by id)
  // follow the sort.
  std::vector<vec3> v(n), by_id(n);
  auto rebuild = [&]() {
    for (std::size_t i = 0; i < n; ++i) by_id[parts.id[i]] = v[i];
    for (std::size_t i = 0; i < n; ++i) b.wrap(parts.position[i], parts.velocity[i]);
    b.on_rebuild();
    if (nlist.spatial_order(parts, b, order)) parts.permute(order);
    nlist.build(parts, b, 0.0);
    for (std::size_t i = 0; i < n; ++i) v[i] = by_id[parts.id[i]];
  };
  auto compute_forces = [&]() {
    max_overlap = detail::packing_overlap_forces(parts, nlist, b, law_params, pair_force, touching);
  };
  rebuild();

  auto set_radii = [&](double g) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto id = parts.id[i];
      parts.radius[i] = target_radius[id] * g;
    }
  };
  // FIRE minimisation (Bitzek et al., PRL 97, 170201, 2006) of the harmonic overlap energy with
  // unit masses: inertial steepest descent with velocity mixing and an adaptive step; far faster
  // than plain gradient descent near jamming, where the energy landscape is flat.
  double h = 0.1, alpha = 0.1;
  int positive = 0;
  // A face of a non-periodic axis is a hard wall for the fictitious dynamics: a clamped particle
  // also loses its velocity into the face (else it keeps pushing, its velocity grows and spreads).
  auto clamp_into_box = [&](std::size_t i) {
    for (int a = 0; a < 3; ++a)
      if (!Box::periodic[a]) {
        const double r = parts.radius[i];
        double& x = parts.position[i][a];
        if (x < box.lo[a] + r) {
          x = box.lo[a] + r;
          v[i][a] = std::max(v[i][a], 0.0);
        } else if (x > box.hi[a] - r) {
          x = box.hi[a] - r;
          v[i][a] = std::min(v[i][a], 0.0);
        }
      }
  };
  auto relax_step = [&]() {
    compute_forces();
    double P = 0, fn2 = 0, vn2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      P += dot(parts.force[i], v[i]);
      fn2 += norm2(parts.force[i]);
      vn2 += norm2(v[i]);
    }
    const double mix = fn2 > 0 ? alpha * std::sqrt(vn2 / fn2) : 0;
    for (std::size_t i = 0; i < n; ++i) v[i] = (1 - alpha) * v[i] + mix * parts.force[i];
    if (P > 0) {
      if (++positive > 5) { h = std::min(1.1 * h, 0.5); alpha *= 0.99; }
    } else {
      positive = 0;
      h *= 0.5;
      alpha = 0.1;
      for (auto& vi : v) vi = {};
    }
    for (std::size_t i = 0; i < n; ++i) {  // semi-implicit Euler step of the fictitious dynamics
      v[i] += h * parts.force[i];
      parts.position[i] += h * v[i];
      clamp_into_box(i);
    }
    if (nlist.needs_rebuild(parts, b, 0.0)) rebuild();
  };
  int it = 0;
  double g_built = g0;
  for (; it < in.growth_iterations; ++it) {
    const double g = g0 * std::pow(1.0 / g0, double(it + 1) / in.growth_iterations);
    set_radii(g);
    if ((g - g_built) * in.diameter > 0.2 * nlist.skin) {  // radius growth eats the skin too
      rebuild();
      g_built = g;
    }
    relax_step();
  }
  set_radii(1.0);
  for (int r = 0; r < in.max_relax_iterations; ++r, ++it) {
    relax_step();
    if (max_overlap < 0.9 * in.max_overlap) break;  // margin: the last step moves a little
  }
  compute_forces();
  particles out = std::move(parts);
  for (std::size_t i = 0; i < n; ++i) {
    out.force[i] = {};
    out.torque[i] = {};
    box.wrap(out.position[i], out.velocity[i]);
    out.inv_inertia[i] = 1.0 / (0.4 * out.mass[i] * out.radius[i] * out.radius[i]);
  }
  if (report) {
    double v = 0;
    for (double a : out.radius) v += 4.0 / 3.0 * std::numbers::pi * a * a * a;
    *report = {n, v / V, max_overlap, it};
  }
  return out;
}

}  // namespace rheodem
