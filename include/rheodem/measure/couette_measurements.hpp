// rheodem/measure/couette_measurements.hpp — the measurements of the Couette slice
// (scenes/couette_slice.hpp): wall stresses, bed height and the profiles across the gap
// (couette_sampler), and the moving wall's stress series (couette_series). They stay in
// rheodem::scenes, where the scene's API has always named them.
//
// couette_sampler:
//   wall stresses   the moving wall's force averaged over each sampling interval (it is summed
//                   every step, so no contact event is missed) divided by L_x H of that sample;
//   bed height H    the highest z at which the cross-section averaged solid fraction ν(z) — exact
//                   sphere–slab volumes in slabs of width bed_bin — is at least bed_threshold
//                   (0.3 ≈ half the bulk value), linearly interpolated between slab centres.
//                   It ignores the few particles saltating above the surface, which would make
//                   "highest particle top" (LAMMPS' shrink-wrapped box; reported as bed_top) noisy
//                   and biased high in fast or continuous-mode flow;
//   profiles in y   ν(y): exact sphere–slab volumes / (L_x Δy H); v_x(y): mean of the particles
//                   whose centres are in the slab; OP ρ(y) = Σ Z_s / Σ Z (4.1) over the
//                   particle–particle contacts whose midpoint is in the slab, a contact enduring
//                   when stuck and older than t* = enduring_factor × t_c (docs/measurements.md);
//   errors          standard errors of the time means by blocking (measure/block_average.hpp),
//                   ratios (stress ratio, global OP) by the delta method on a_t − R b_t.
// couette_series keeps the moving wall's stresses as block means from the start of the shear,
// warm-up included (Fig. 3.3: the start-up transient and the plateau).
// Slab volumes come from measure/slabs.hpp, the enduring test from measure/order_parameter.hpp.
//
// Over MPI ranks (parallel/grid_domain.hpp) each rank counts its owned particles and, for a
// contact with a ghost, half of it (its owner across counts the other half), and every sample's
// sums are reduced over the ranks before they are accumulated: every rank holds the whole
// system's measurements, the same ones a single process has, to round-off.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "rheodem/boundary/couette_slice.hpp"
#include "rheodem/contact/for_each_contact.hpp"
#include "rheodem/core/domain.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/core/particles.hpp"
#include "rheodem/measure/block_average.hpp"
#include "rheodem/measure/order_parameter.hpp"
#include "rheodem/measure/slabs.hpp"
#include "rheodem/scenes/couette_slice_params.hpp"

namespace rheodem::scenes {

namespace detail {
/// Exact sphere volumes in `bins` slabs of width w from 0 along `axis` (not periodic: the
/// slice's y and z are walled), accumulated into `vol` (bins clamped at the ends); this
/// process's owned particles.
inline void deposit_volume(const particles& p, int axis, double w, std::vector<double>& vol) {
  measure::slabs sl;
  sl.axis = axis;
  sl.count = vol.size();
  sl.lo = 0;
  sl.hi = w * static_cast<double>(vol.size());
  sl.periodic = false;
  for (std::size_t i = 0; i < p.n_owned(); ++i) sl.add_sphere_volume(p.position[i][axis], p.radius[i], vol);
}
}  // namespace detail

/// Bed height (see the header comment): highest z with ν(z) ≥ threshold, interpolated; if no
/// slab reaches the threshold (a fluidised bed), the top of the highest particle.
/// `scratch` is reused between calls (no allocation once sized). Over MPI ranks (`dom`), of the
/// whole system, on every rank (a collective).
template <class Domain = single_domain>
double bed_height(const particles& p, double area, double threshold, double dz, std::vector<double>& scratch,
                  const Domain& dom = {}) {
  double top = 0;
  for (std::size_t i = 0; i < p.n_owned(); ++i) top = std::max(top, p.position[i].z + p.radius[i]);
  top = dom.max(top);
  const std::size_t nb = static_cast<std::size_t>(std::ceil(top / dz)) + 1;
  scratch.assign(nb, 0.0);
  detail::deposit_volume(p, 2, dz, scratch);
  dom.sum_in_place(scratch.data(), nb);
  const double inv = 1.0 / (area * dz);
  for (std::size_t b = nb; b-- > 0;) {
    const double nu_b = scratch[b] * inv;
    if (nu_b < threshold) continue;
    const double nu_up = b + 1 < nb ? scratch[b + 1] * inv : 0.0;
    return (b + 0.5) * dz + dz * (nu_b - threshold) / (nu_b - nu_up);
  }
  return top;
}

/// The height H of the wall area L_x H that the wall stresses are divided by: L_z in the closed
/// gap, the measured bed height in the open-top slice (shared by couette_sampler and couette_series).
template <class Domain = single_domain>
double stress_height(const boundary::couette_slice& g, const particles& p, double threshold, double dz,
                     std::vector<double>& scratch, const Domain& dom = {}) {
  return g.closed() ? g.length_z : bed_height(p, g.length_x * g.gap, threshold, dz, scratch, dom);
}

struct couette_results {
  using measured = measure::estimate;  // {value, error}
  measured wall_shear_stress, wall_normal_stress, stress_ratio, bed_height, bed_top, order_parameter;
  measured fixed_wall_shear_stress, fixed_wall_normal_stress;
  std::vector<double> y, nu, vx, op;  // profiles over the gap, slab centres y
  std::size_t samples = 0;
};

/// Accumulates the scene's measurements. Call accumulate() after every step of the averaging
/// window (wall forces) and sample() every few steps (bed height, stresses, profiles). All state
/// is plain data, so a checkpoint can store and restore it.
class couette_sampler {
public:
  couette_sampler() = default;
  couette_sampler(const boundary::couette_slice& g, const couette_slice_params& p, double contact_time)
      : geometry(g), bed_threshold(p.bed_threshold), bed_bin(p.bed_bin),
        t_star(p.enduring_factor * contact_time), fixed_height(g.closed() ? g.length_z : 0.0) {
    const std::size_t nb = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(g.gap / p.profile_bin)));
    bin_width = g.gap / static_cast<double>(nb);
    volume.assign(nb, 0.0);
    volume_norm.assign(nb, 0.0);
    vx_sum.assign(nb, 0.0);
    count.assign(nb, 0.0);
    z_all.assign(nb, 0.0);
    z_enduring.assign(nb, 0.0);
  }

  template <class Sys>
  void accumulate(const Sys& s) noexcept {
    static_assert(Sys::n_walls <= boundary::couette_slice::wall_count);
    for (std::size_t w = 0; w < Sys::n_walls; ++w) force_sum[w] += s.wall_force[w];
    ++force_steps;
  }

  template <class Sys>
  void sample(const Sys& s) {
    static_assert(Sys::record::tracked, "the order parameter needs contact ages (scene_features::track_age)");
    const auto& p = s.parts;
    const auto& dom = s.domain;
    constexpr bool distributed = Sys::domain_type::distributed;
    // closed gap: the height is the periodic length L_z
    const double H = stress_height(geometry, p, bed_threshold, bed_bin, scratch_, dom);
    double top = fixed_height;
    if (fixed_height <= 0) {
      for (std::size_t i = 0; i < p.n_owned(); ++i) top = std::max(top, p.position[i].z + p.radius[i]);
      top = dom.max(top);
    }
    height.push_back(H);
    bed_top.push_back(top);
    if (force_steps > 0) {
      const double inv = 1.0 / static_cast<double>(force_steps);
      using cs = boundary::couette_slice;
      const auto m = geometry.stress(cs::moving_wall, inv * force_sum[cs::moving_wall], H);
      const auto f = geometry.stress(cs::fixed_wall, inv * force_sum[cs::fixed_wall], H);
      shear.push_back(m.shear);
      normal.push_back(m.normal);
      fixed_shear.push_back(f.shear);
      fixed_normal.push_back(f.normal);
    }
    force_sum = {};
    force_steps = 0;
    // profiles across the gap
    const std::size_t nb = volume.size();
    scratch_.assign(nb, 0.0);
    detail::deposit_volume(p, 1, bin_width, scratch_);
    dom.sum_in_place(scratch_.data(), nb);
    for (std::size_t b = 0; b < nb; ++b) {
      volume[b] += scratch_[b];
      volume_norm[b] += geometry.length_x * bin_width * H;
    }
    // One process adds straight into the accumulators; over several ranks this sample's partial
    // sums (v_x, counts, contacts; then Z and Z_s) are reduced first (one rank keeps the digits
    // of the build without MPI).
    bool split = false;
    if constexpr (distributed) split = dom.ranks() > 1;
    if (split) local_.assign(4 * nb + 2, 0.0);
    double* vx = split ? local_.data() : vx_sum.data();
    double* n_in = split ? local_.data() + nb : count.data();
    double* z_in = split ? local_.data() + 2 * nb : z_all.data();
    double* zs_in = split ? local_.data() + 3 * nb : z_enduring.data();
    for (std::size_t i = 0; i < p.n_owned(); ++i) {
      const auto b = bin_of(p.position[i].y);
      vx[b] += p.velocity[i].x;
      n_in[b] += 1;
    }
    double zs = 0, za = 0;
    const double age_threshold = measure::enduring_threshold(t_star, s.dt);
    const std::size_t owned = p.n_owned();
    // the contacts of the last step, whose records carry the ages; one with a ghost counts half
    contact::for_each_touching_record(s, [&](std::size_t i, std::size_t j, std::size_t, const auto& rec) {
      const auto b = bin_of(0.5 * (p.position[i].y + p.position[j].y));  // y is not periodic
      const bool enduring = measure::is_enduring(rec, age_threshold);
      const double w = j < owned ? 1.0 : 0.5;
      z_in[b] += w;
      za += w;
      if (enduring) { zs_in[b] += w; zs += w; }
    });
    if (split) {
      local_[4 * nb] = za;
      local_[4 * nb + 1] = zs;
      dom.sum_in_place(local_.data(), local_.size());
      for (std::size_t b = 0; b < nb; ++b) {
        vx_sum[b] += vx[b];
        count[b] += n_in[b];
        z_all[b] += z_in[b];
        z_enduring[b] += zs_in[b];
      }
      za = local_[4 * nb];
      zs = local_[4 * nb + 1];
    }
    contacts.push_back(za);
    enduring_contacts.push_back(zs);
  }

  couette_results results() const {
    couette_results r;
    r.samples = height.size();
    auto stat = [](const std::vector<double>& x) { return measure::mean_with_error(x); };
    r.wall_shear_stress = stat(shear);
    r.wall_normal_stress = stat(normal);
    r.fixed_wall_shear_stress = stat(fixed_shear);
    r.fixed_wall_normal_stress = stat(fixed_normal);
    r.bed_height = stat(height);
    r.bed_top = stat(bed_top);
    r.stress_ratio = measure::ratio_of_means(shear, normal);
    r.order_parameter = measure::ratio_of_means(enduring_contacts, contacts);
    const std::size_t nb = volume.size();
    for (std::size_t b = 0; b < nb; ++b) {
      r.y.push_back((static_cast<double>(b) + 0.5) * bin_width);
      r.nu.push_back(volume_norm[b] > 0 ? volume[b] / volume_norm[b] : 0.0);
      // a bin without particles has no velocity and one without contacts no order parameter:
      // NaN (null in the JSON), not a measured 0
      constexpr double undefined = std::numeric_limits<double>::quiet_NaN();
      r.vx.push_back(count[b] > 0 ? vx_sum[b] / count[b] : undefined);
      r.op.push_back(z_all[b] > 0 ? z_enduring[b] / z_all[b] : undefined);
    }
    return r;
  }

  // ---- state (plain data for checkpoints) ----
  boundary::couette_slice geometry{};
  double bed_threshold = 0.3, bed_bin = 0.25, t_star = 0, bin_width = 1;
  double fixed_height = 0;  // > 0: closed gap, H = L_z (no bed-height measurement)
  std::array<vec3, boundary::couette_slice::wall_count> force_sum{};
  std::uint64_t force_steps = 0;
  std::vector<double> shear, normal, fixed_shear, fixed_normal, height, bed_top, contacts, enduring_contacts;
  std::vector<double> volume, volume_norm, vx_sum, count, z_all, z_enduring;

  /// Calls f(name, field) for every member of the state above (const or not with the sampler), so
  /// that a checkpoint writes and reads one list; fixed_height is derived from the geometry.
  template <class Self, class F>
  static void for_each_state(Self& self, F&& f) {
    f("geometry", self.geometry);
    f("bed_threshold", self.bed_threshold);
    f("bed_bin", self.bed_bin);
    f("t_star", self.t_star);
    f("bin_width", self.bin_width);
    f("force_sum", self.force_sum);
    f("force_steps", self.force_steps);
    f("shear", self.shear);
    f("normal", self.normal);
    f("fixed_shear", self.fixed_shear);
    f("fixed_normal", self.fixed_normal);
    f("height", self.height);
    f("bed_top", self.bed_top);
    f("contacts", self.contacts);
    f("enduring_contacts", self.enduring_contacts);
    f("volume", self.volume);
    f("volume_norm", self.volume_norm);
    f("vx_sum", self.vx_sum);
    f("count", self.count);
    f("z_all", self.z_all);
    f("z_enduring", self.z_enduring);
    if constexpr (!std::is_const_v<Self>) self.fixed_height = self.geometry.closed() ? self.geometry.length_z : 0.0;
  }

private:
  std::size_t bin_of(double y) const noexcept {
    const auto b = static_cast<long>(std::floor(y / bin_width));
    return static_cast<std::size_t>(std::clamp<long>(b, 0, static_cast<long>(volume.size()) - 1));
  }
  std::vector<double> scratch_;
  std::vector<double> local_;  // one sample's partial sums over MPI ranks
};

/// The moving wall's stresses as a time series over the whole shear, warm-up included: the
/// stress-vs-time curves of Fig. 3.3, which show the start-up transient and whether a run has
/// reached its plateau. Call accumulate() after every shear step; every `block_steps` steps it
/// closes a block: the mean wall force over the block (summed every step, as couette_sampler does)
/// divided by L_x H, H the bed height at the block's end. Plain data, so checkpoints keep it.
class couette_series {
public:
  couette_series() = default;
  /// block_steps ≥ 1 steps of length dt per point of the series.
  couette_series(const boundary::couette_slice& g, const couette_slice_params& p, std::uint64_t block_steps, double dt)
      : geometry(g), bed_threshold(p.bed_threshold), bed_bin(p.bed_bin), dt(dt), block_steps(block_steps) {
    if (block_steps == 0) throw domain_error("couette_series block_steps", 0.0, ">= 1");
    if (!(dt > 0) || !std::isfinite(dt)) throw domain_error("couette_series dt", dt, "> 0, finite");
  }

  template <class Sys>
  void accumulate(const Sys& s) {
    using cs = boundary::couette_slice;
    force_sum += s.wall_force[cs::moving_wall];
    ++steps;
    if (steps % block_steps != 0) return;
    const double H = stress_height(geometry, s.parts, bed_threshold, bed_bin, scratch_, s.domain);
    const auto m = geometry.stress(cs::moving_wall, (1.0 / static_cast<double>(block_steps)) * force_sum, H);
    time.push_back(static_cast<double>(steps) * dt);
    shear.push_back(m.shear);
    normal.push_back(m.normal);
    force_sum = {};
  }

  // ---- state (plain data for checkpoints) ----
  boundary::couette_slice geometry{};
  double bed_threshold = 0.3, bed_bin = 0.25, dt = 1;
  std::uint64_t block_steps = 1, steps = 0;
  vec3 force_sum{};
  std::vector<double> time, shear, normal;  // block end (time since the walls started), τ_w, σ_w

  /// Calls f(name, field) for every member of the state above (see couette_sampler::for_each_state).
  template <class Self, class F>
  static void for_each_state(Self& self, F&& f) {
    f("geometry", self.geometry);
    f("bed_threshold", self.bed_threshold);
    f("bed_bin", self.bed_bin);
    f("dt", self.dt);
    f("block_steps", self.block_steps);
    f("steps", self.steps);
    f("force_sum", self.force_sum);
    f("time", self.time);
    f("shear", self.shear);
    f("normal", self.normal);
  }

private:
  std::vector<double> scratch_;
};

}  // namespace rheodem::scenes
