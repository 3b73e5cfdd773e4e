// rheodem/measure/sampler.hpp — one pass over particles and contacts that measures, at a sampling
// step, the stress (kinetic and contact parts, solidlike/fluidlike split), granular temperatures,
// coordination number, order parameter and solid fraction, for the box and per slab.
//
// Precondition: the simulation's per-contact sample buffer is current, i.e. the last call was
// sim.advance<true>(), sim.refresh_samples() or sim.compute_forces<true>() (rheodem::run arranges
// this for observers made with sample_every). The branch vectors in the samples are those of the
// force evaluation: the current ones for the integrators that do not move positions after it
// (velocity Verlet, leapfrog, symplectic Euler); Gear's corrector moves them by O(dt⁴) afterwards.
//
// Kinetic stress uses peculiar velocities v' = v − ū (docs/physics.md Conventions):
//  * mean_velocity::box  — ū is the mass-weighted mean of the stored velocities over the box.
//    Under Lees–Edwards the stored velocity already is peculiar (the streaming γ̇ (y − y_c) x̂ is
//    not in it), so this removes only a uniform drift (zero to round-off for SLLOD); in a periodic
//    box without shear it makes a uniformly translating box have zero kinetic stress.
//  * mean_velocity::slab — ū is the mass-weighted mean velocity of the particle's slab (the binned
//    mean velocity of an inhomogeneous flow, e.g. the Couette slice with slabs along y).
//  * mean_velocity::none — the stored velocities as they are.
// The same rule, with inertia weights, removes the mean spin for the rotational temperature.
//
// Kinetic split (docs/measurements.md): kinetic_split::enduring_fraction (default) weights each particle's
// m v'⊗v' by the fraction of its contacts that are enduring (solidlike) and the rest fluidlike; a
// particle with no contact is all fluidlike. kinetic_split::all_fluidlike puts all of it in the
// fluidlike part.
//
// The measured region is the box, [lo, hi) along every axis, unless sampler_options::region gives
// one. A box that is not periodic along an axis has no volume of its own there — its extent only
// lays out the neighbour grid (the Couette slice's z: 1.5 H0 + 2, where dividing by it made ν and
// σ ~40 % low) — so the sampler refuses such a box without a region. With a region, only the
// particles whose centres lie inside it count (a contact counts half for each partner inside),
// V is the region's volume and slabs divide the region.
//
// Per-slab attribution: a particle's kinetic term goes to the slab of its centre; a contact's
// virial r_ij ⊗ F_ij (and its count) goes half to the slab of i and half to the slab of j. The slab
// sums therefore add up exactly to the box sums; slabs should be a few diameters thick for the
// contact stress profile to be smooth.
#pragma once

#include <cstdint>
#include <cstring>
#include <numbers>
#include <type_traits>
#include <vector>

#include "rheodem/contact/for_each_contact.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/measure/order_parameter.hpp"
#include "rheodem/measure/slabs.hpp"
#include "rheodem/measure/snapshot.hpp"

namespace rheodem::measure {

enum class mean_velocity { box, slab, none };
enum class kinetic_split { enduring_fraction, all_fluidlike };

/// An axis-aligned measuring region [lo, hi).
struct region {
  vec3 lo{0, 0, 0};
  vec3 hi{0, 0, 0};
  double volume() const noexcept { return (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z); }
  bool contains(const vec3& x) const noexcept {
    return x.x >= lo.x && x.x < hi.x && x.y >= lo.y && x.y < hi.y && x.z >= lo.z && x.z < hi.z;
  }
};

struct sampler_options {
  int axis = 1;                 // slab normal
  std::size_t slabs = 1;        // number of slabs
  mean_velocity mean = mean_velocity::box;
  kinetic_split kinetic = kinetic_split::enduring_fraction;
  double t_star = 0;            // enduring-contact age threshold; 0: 1.1 × sim.collision_time()
  // The measuring region (e.g. the bed of a walled slice, up to its height); required when the
  // box is not periodic along every axis. Empty (hi = lo): the box.
  region measured{};
};

template <class Sim>
class sampler {
public:
  using record = typename Sim::record;
  static constexpr bool tracked = record::tracked;

  sampler() = default;
  explicit sampler(sampler_options o) : opt_(o) {}
  /// Resolve t* from the simulation now (instead of at the first sample), so that it is known —
  /// e.g. reported — even when no sample is ever taken (a run resumed at its end).
  sampler(sampler_options o, const Sim& sim) : opt_(o) { resolve(sim); }

  /// Resolve t* (the option, or 1.1 sim.collision_time()) if not done yet.
  void resolve(const Sim& sim) {
    if (t_star_ <= 0) t_star_ = opt_.t_star > 0 ? opt_.t_star : default_t_star(sim);
  }

  const sampler_options& options() const noexcept { return opt_; }
  /// The t* in use (resolved from the simulation on the first sample when left at 0).
  double t_star() const noexcept { return t_star_; }

  /// Measure the current step. The returned reference stays valid until the next call.
  const snapshot& operator()(const Sim& sim) {
    measure(sim, snap_);
    return snap_;
  }
  const snapshot& last() const noexcept { return snap_; }

  /// Per particle (local index of the last sample): fraction of its contacts that are enduring
  /// (0 with no contact), and its number of contacts — for VTK snapshots.
  const std::vector<double>& enduring_fraction() const noexcept { return frac_; }
  const std::vector<std::uint32_t>& contact_count() const noexcept { return cnt_; }

  void measure(const Sim& sim, snapshot& out) {
    const auto& p = sim.parts;
    const auto& box = sim.box;
    const auto& nl = sim.nlist;
    const std::size_t n = p.size();
    if (sim.samples.size() != nl.size())
      throw configuration_error("measure::sampler: the contact samples do not match the neighbour list; "
                                "sample after sim.advance<true>() or sim.refresh_samples()");
    resolve(sim);
    [[maybe_unused]] const double age_threshold = enduring_threshold(t_star_, sim.dt);
    const bool has_region = opt_.measured.volume() > 0;
    using B = typename Sim::boundary_type;
    if (!has_region && !(B::periodic[0] && B::periodic[1] && B::periodic[2]))
      throw configuration_error(std::string("measure::sampler: the box (") + B::name +
                                ") is not periodic along every axis, so its extent there is only the neighbour "
                                "grid's; give the measured region (sampler_options::measured, e.g. the bed up to "
                                "its height)");
    if (has_region)
      for (int a = 0; a < 3; ++a)
        if (!(opt_.measured.hi[a] > opt_.measured.lo[a]))
          throw domain_error("sampler region hi - lo", opt_.measured.hi[a] - opt_.measured.lo[a], "> 0 along every axis");
    const region reg = has_region ? opt_.measured : region{box.lo, box.hi};
    slabs sl = slabs_of(box, opt_.axis, opt_.slabs);
    if (has_region) {
      sl.lo = reg.lo[opt_.axis];
      sl.hi = reg.hi[opt_.axis];
      sl.periodic = sl.periodic && sl.lo == box.lo[opt_.axis] && sl.hi == box.hi[opt_.axis];
    }
    const std::size_t ns = sl.count;
    const bool one_slab = ns == 1;  // the slab is the region: accumulate once, copy at the end
    const vec3 L = reg.hi - reg.lo;
    const double V = L.x * L.y * L.z;
    const double area = V / (L[opt_.axis]);
    // with a region, which particles are inside it (centres wrapped into the box first)
    inside_.assign(n, 1);
    coord_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      vec3 x = p.position[i], v = p.velocity[i];
      if (has_region) {
        box.wrap(x, v);
        inside_[i] = reg.contains(x);
      }
      coord_[i] = x[opt_.axis];  // the slab coordinate (wrapped into the box with a region)
    }
    // A ghost (MPI domains) is measured by its owner: it counts as outside, so that a contact
    // across two ranks counts half on each.
    for (std::size_t i = p.n_owned(); i < n; ++i) inside_[i] = 0;

    out.step = sim.step;
    out.time = sim.time;
    if constexpr (requires { box.strain; }) out.strain = box.strain;  // a box that accumulates strain
    else out.strain = 0;
    out.order_parameter_tracked = tracked;
    out.box = {};
    out.slab.assign(ns, region_state{});
    out.box.volume = V;
    for (auto& s : out.slab) s.volume = area * sl.width();

    slab_.resize(n);
    cnt_.assign(n, 0);
    end_.assign(n, 0);
    frac_.assign(n, 0.0);
    solid_vol_.assign(ns, 0.0);
    spin_.assign(ns + 1, vec3{});
    inertia_.assign(ns + 1, 0.0);

    // Pass 1, particles: slab, mass, momentum, spin, solid volume.
    for (std::size_t i = 0; i < n; ++i) {
      if (!inside_[i]) continue;
      const std::size_t s = sl.index(coord_[i]);
      slab_[i] = static_cast<std::uint32_t>(s);
      const double m = p.mass[i], I = 1.0 / p.inv_inertia[i];
      out.box.particles += 1;
      out.box.mass += m;
      out.box.momentum += m * p.velocity[i];
      if (!one_slab) {
        out.slab[s].particles += 1;
        out.slab[s].mass += m;
        out.slab[s].momentum += m * p.velocity[i];
      }
      spin_[s] += I * p.omega[i];
      inertia_[s] += I;
      spin_[ns] += I * p.omega[i];
      inertia_[ns] += I;
      out.box.solid_volume += 4.0 / 3.0 * std::numbers::pi * p.radius[i] * p.radius[i] * p.radius[i];
      if (!one_slab) sl.add_sphere_volume(coord_[i], p.radius[i], solid_vol_);
    }
    if (!one_slab)
      for (std::size_t s = 0; s < ns; ++s) out.slab[s].solid_volume = solid_vol_[s];

    // Pass 2, contacts: virial r_ij ⊗ F_ij, split by the enduring flag; counts per particle.
    contact::for_each_sampled_contact(sim, [&](std::size_t i, std::size_t j, std::size_t k, const auto& c) {
      bool enduring = false;
      if constexpr (tracked) enduring = is_enduring(sim.records[k], age_threshold);
      ++cnt_[i];
      ++cnt_[j];
      if (enduring) { ++end_[i]; ++end_[j]; }
      if (!inside_[i] && !inside_[j]) return;
      mat3 w;
      add_outer(w, c.r, c.fn + c.ft);
      const double e = enduring ? 1.0 : 0.0;
      add_contact(out.box, w, 0.5 * (inside_[i] + inside_[j]), e);
      if (!one_slab) {
        if (inside_[i]) add_contact(out.slab[slab_[i]], w, 0.5, e);
        if (inside_[j]) add_contact(out.slab[slab_[j]], w, 0.5, e);
      }
    });

    // Distributed (MPI): this rank's sums are partial; the means that pass 3 removes are global.
    [[maybe_unused]] region_state box_all;
    if constexpr (distributed) {
      box_all = out.box;
      reduce(sim.domain, &box_all, 1);
      slab_all_ = out.slab;
      if (!one_slab) reduce(sim.domain, slab_all_.data(), ns);
      sim.domain.sum_in_place(inertia_.data(), inertia_.size());
      reduce(sim.domain, spin_.data(), spin_.size());
    }
    const region_state& box_mean = distributed ? box_all : out.box;
    const std::vector<region_state>& slab_mean = distributed ? slab_all_ : out.slab;

    // Pass 3, particles: kinetic stress with peculiar velocities, split by the enduring fraction.
    const vec3 u_box = box_mean.mean_velocity();
    const vec3 w_box = inertia_[ns] > 0 ? (1.0 / inertia_[ns]) * spin_[ns] : vec3{};
    for (std::size_t i = 0; i < n; ++i) {
      if (!inside_[i]) continue;
      const std::size_t s = slab_[i];
      vec3 u{}, wm{};
      if (opt_.mean == mean_velocity::box) { u = u_box; wm = w_box; }
      else if (opt_.mean == mean_velocity::slab) {
        u = slab_mean[s].mean_velocity();
        wm = (1.0 / inertia_[s]) * spin_[s];
      }
      const vec3 v = p.velocity[i] - u, w = p.omega[i] - wm;
      const double m = p.mass[i], I = 1.0 / p.inv_inertia[i];
      const double f = cnt_[i] > 0 ? static_cast<double>(end_[i]) / cnt_[i] : 0.0;
      frac_[i] = f;
      const double fs = opt_.kinetic == kinetic_split::enduring_fraction ? f : 0.0;
      add_kinetic(out.box, m, I, v, w, fs);
      if (!one_slab) add_kinetic(out.slab[s], m, I, v, w, fs);
    }

    if constexpr (distributed) {
      reduce(sim.domain, &out.box, 1);
      if (!one_slab) reduce(sim.domain, out.slab.data(), ns);
    }
    // Sums → stresses.
    if (one_slab) out.slab[0] = out.box;
    out.box.stress *= 1.0 / out.box.volume;
    for (auto& r : out.slab) r.stress *= 1.0 / r.volume;
  }

private:
  static constexpr bool distributed = Sim::domain_type::distributed;

  /// Sum n values over the ranks of domain d, in place (region_state: every field but the
  /// volume, which is the region's on every rank; vec3: its components). Through flat_, a member
  /// whose buffer is reused from sample to sample (no allocation per sample once sized).
  template <class D, class T>
  void reduce(const D& d, T* x, std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T> && sizeof(T) % sizeof(double) == 0);
    flat_.resize(n * sizeof(T) / sizeof(double));
    if (!flat_.empty()) std::memcpy(flat_.data(), x, n * sizeof(T));
    d.sum_in_place(flat_.data(), flat_.size());
    for (std::size_t k = 0; k < n; ++k) {
      T v;
      std::memcpy(static_cast<void*>(&v), flat_.data() + k * sizeof(T) / sizeof(double), sizeof(T));
      if constexpr (std::is_same_v<T, region_state>) v.volume = x[k].volume;
      x[k] = v;
    }
  }

  // The per-contact and per-particle sums, called rather than inlined at each of their call sites
  // (box and slabs): the same sums, in the same order, in a fraction of the code every user TU
  // compiles (docs/performance.md, Compile time).
  [[gnu::noinline]] static void add_kinetic(region_state& r, double m, double I, const vec3& v, const vec3& w,
                                            double solid_share) noexcept {
    mat3 k;
    add_outer(k, m * v, v);
    r.stress.kinetic += k;
    r.stress.kinetic_solid += solid_share * k;
    r.stress.kinetic_fluid += (1.0 - solid_share) * k;
    r.kinetic_sum += m * norm2(v);
    r.rotational_sum += I * norm2(w);
  }
  [[gnu::noinline]] static void add_contact(region_state& r, const mat3& w, double share, double enduring) noexcept {
    r.contacts += share;
    r.enduring += share * enduring;
    r.stress.contact += share * w;
    if (enduring > 0) r.stress.contact_solid += share * w;
    else r.stress.contact_fluid += share * w;
  }

  sampler_options opt_{};
  double t_star_ = 0;
  snapshot snap_;
  std::vector<std::uint32_t> slab_, cnt_, end_;
  std::vector<char> inside_;
  std::vector<double> coord_;
  std::vector<double> frac_, solid_vol_, inertia_;
  std::vector<vec3> spin_;
  std::vector<region_state> slab_all_;  // distributed: the slabs' global sums for the means
  std::vector<double> flat_;            // distributed: reduce()'s buffer
};

/// One-off measurement of the current step (allocates; use a sampler object in a loop).
template <class Sim>
snapshot sample(const Sim& sim, sampler_options o = {}) {
  sampler<Sim> s(o);
  return s(sim);
}

}  // namespace rheodem::measure
