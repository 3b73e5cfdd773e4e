// rheodem/core/packing.hpp — dense random packings of spheres at a target solid fraction,
// reproducible from a seed (docs/design.md, Packings).
//
// Protocol: (1) insert N centres uniformly at random in the box (overlaps allowed) with tiny
// radii; (2) grow all radii geometrically to their target while relaxing overlaps by overdamped,
// frictionless soft-sphere steps (each particle moves by α F_i / k along the net repulsion, a
// Jacobi step of the harmonic overlap energy — no inertia, so no waiting for oscillations to
// decay); (3) keep relaxing at the final radius until max δ/d is below the bound. Friction is
// switched on by the caller afterwards. The solid fraction is exact by construction
// (N π d³/6 / V with the target radii); what the protocol controls is the residual overlap, which
// it reports. Monodisperse frictionless spheres jam near random close packing (φ_J ≈ 0.64),
// so at ν = 0.64 a residual max δ/d of a few 1e-3 remains (measured: 3–6e-3); below ν ≈ 0.63
// the 1e-3 bound is reached. Works for any orthogonal box, periodic or with walls along non-periodic axes
// (positions are kept at least one radius inside a non-periodic face).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "rheodem/boundary/periodic_box.hpp"
#include "rheodem/contact/spring_dashpot.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/core/particles.hpp"
#include "rheodem/core/rng.hpp"
#include "rheodem/integrate/velocity_verlet.hpp"
#include "rheodem/simulation.hpp"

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
template <class Box>
double box_volume_for_packing(const Box& b) { return b.volume(); }
// The packing's law: frictionless linear springs through the scalar loop. Packing runs once per
// scene, so the batched copies (about a second of compile time each, per instruction set, in
// every TU that builds a scene) would buy a few per cent of a one-off cost.
struct packing_law : contact::linear_frictionless {
  static constexpr bool vectorizable = false;
};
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

  using sys_t = simulation<detail::packing_law, Box, integrate::velocity_verlet, features<scene_features{.track_age = false}>>;
  sys_t s;
  s.box = box;
  s.contact.kn = 1.0;
  s.dt = 1e-3;
  s.force_dt = true;       // the packing relaxation is not a time integration
  s.overlap_limit = 1e9;   // overlaps are large on purpose during growth
  s.guard_every = 0;
  const double g0 = 0.3;   // start radii at 30 % of the target
  for (double d : diam) {
    vec3 x;
    for (int a = 0; a < 3; ++a) {
      const double margin = Box::periodic[a] ? 0.0 : 0.5 * d;
      x[a] = box.lo[a] + margin + (L[a] - 2 * margin) * cur.uniform();
    }
    s.parts.add(x, 0.5 * d * g0, in.density * std::numbers::pi * d * d * d / 6);
  }
  const std::size_t n = s.parts.size();
  std::vector<double> target_radius(n);
  for (std::size_t i = 0; i < n; ++i) target_radius[i] = s.parts.radius[i] / g0;
  s.nlist.skin = 0.25 * in.diameter;
  if constexpr (Box::tilted_images) {
    // Sliding (Lees–Edwards) images need a box at least two list cutoffs long along x
    // (neighbor/verlet_list.hpp); a box that short (a scene with a thin skin) packs with a thinner
    // skin, 90 % of the room. A box of 2 (d_max + 0.28 d) and more keeps d/4 and packs as the
    // periodic box does.
    const double d_max = *std::max_element(diam.begin(), diam.end());
    const double room = 0.5 * L.x - d_max;
    if (!(room > 0)) throw domain_error("packing box length along x (sliding images)", L.x, "> 2 d_max");
    s.nlist.skin = std::min(s.nlist.skin, 0.9 * room);
  }
  s.rebuild();

  auto set_radii = [&](double g) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto id = s.parts.id[i];
      s.parts.radius[i] = target_radius[id] * g;
    }
  };
  // FIRE minimisation (Bitzek et al., PRL 97, 170201, 2006) of the harmonic overlap energy with
  // unit masses: inertial steepest descent with velocity mixing and an adaptive step; far faster
  // than plain gradient descent near jamming, where the energy landscape is flat.
  std::vector<vec3> v(n);
  double h = 0.1, alpha = 0.1;
  int positive = 0;
  // A face of a non-periodic axis is a hard wall for the fictitious dynamics: a clamped particle
  // also loses its velocity into the face (else it keeps pushing, its velocity grows and spreads).
  auto clamp_into_box = [&](std::size_t i) {
    for (int a = 0; a < 3; ++a)
      if (!Box::periodic[a]) {
        const double r = s.parts.radius[i];
        double& x = s.parts.position[i][a];
        if (x < box.lo[a] + r) {
          x = box.lo[a] + r;
          v[i][a] = std::max(v[i][a], 0.0);
        } else if (x > box.hi[a] - r) {
          x = box.hi[a] - r;
          v[i][a] = std::min(v[i][a], 0.0);
        }
      }
  };
  // The rebuild re-sorts particles: carry the fictitious velocities along (by id).
  std::vector<vec3> by_id(n);
  auto rebuild = [&]() {
    for (std::size_t i = 0; i < n; ++i) by_id[s.parts.id[i]] = v[i];
    s.rebuild();
    for (std::size_t i = 0; i < n; ++i) v[i] = by_id[s.parts.id[i]];
  };
  auto relax_step = [&]() {
    s.template compute_forces<false>();
    double P = 0, fn2 = 0, vn2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      P += dot(s.parts.force[i], v[i]);
      fn2 += norm2(s.parts.force[i]);
      vn2 += norm2(v[i]);
    }
    const double mix = fn2 > 0 ? alpha * std::sqrt(vn2 / fn2) : 0;
    for (std::size_t i = 0; i < n; ++i) v[i] = (1 - alpha) * v[i] + mix * s.parts.force[i];
    if (P > 0) {
      if (++positive > 5) { h = std::min(1.1 * h, 0.5); alpha *= 0.99; }
    } else {
      positive = 0;
      h *= 0.5;
      alpha = 0.1;
      for (auto& vi : v) vi = {};
    }
    for (std::size_t i = 0; i < n; ++i) {  // semi-implicit Euler step of the fictitious dynamics
      v[i] += h * s.parts.force[i];
      s.parts.position[i] += h * v[i];
      clamp_into_box(i);
    }
    if (s.nlist.needs_rebuild(s.parts, s.box, 0.0)) rebuild();
  };
  int it = 0;
  double g_built = g0;
  for (; it < in.growth_iterations; ++it) {
    const double g = g0 * std::pow(1.0 / g0, double(it + 1) / in.growth_iterations);
    set_radii(g);
    if ((g - g_built) * in.diameter > 0.2 * s.nlist.skin) {  // radius growth eats the skin too
      rebuild();
      g_built = g;
    }
    relax_step();
  }
  set_radii(1.0);
  for (int r = 0; r < in.max_relax_iterations; ++r, ++it) {
    relax_step();
    if (s.max_overlap < 0.9 * in.max_overlap) break;  // margin: the last step moves a little
  }
  s.template compute_forces<false>();
  particles out = s.parts;
  for (std::size_t i = 0; i < n; ++i) {
    out.force[i] = {};
    out.torque[i] = {};
    box.wrap(out.position[i], out.velocity[i]);
    out.inv_inertia[i] = 1.0 / (0.4 * out.mass[i] * out.radius[i] * out.radius[i]);
  }
  if (report) {
    double v = 0;
    for (double a : out.radius) v += 4.0 / 3.0 * std::numbers::pi * a * a * a;
    *report = {n, v / V, s.max_overlap, it};
  }
  return out;
}

}  // namespace rheodem
