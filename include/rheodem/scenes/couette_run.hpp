// rheodem/scenes/couette_run.hpp — one complete run of the walled Couette slice (scenes/
// couette_slice.hpp): build and settle the bed (or compress the closed gap), shear it, sample the
// wall stresses, profiles and the stress-vs-time series, checkpoint and resume, and report the
// documented JSON object (docs/output.md, `couette_slice --json`).
//
// The example program and the Python module both run this object, so `couette_slice --json` and
// `rheodem.couette_slice(...)` give the same digits for the same parameters.
//
//   scenes::couette_run<scenes::couette_system> r(params, plan, &std::cerr);   // built and settled
//   r.advance();                                      // or r.advance(hook): hook(r) after each step
//   io::json_writer j(std::cout);  r.write_json(j);
//
// Over MPI ranks (couette_system_on<parallel::grid_domain>, or slab_domain): every rank builds and
// settles the same bed (the set-up is seeded) and keeps its sub-domain's particles; the measurements are reduced over the ranks, so
// each rank holds the whole report (write it from one); a checkpoint is one single-process file,
// written by rank 0, that resumes on any number of ranks (as scenes/shear_run.hpp's).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <ostream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "rheodem/core/error.hpp"
#include "rheodem/io/checkpoint.hpp"
#include "rheodem/io/json.hpp"
#include "rheodem/measure/couette_measurements.hpp"
#include "rheodem/parallel/whole_system.hpp"
#include "rheodem/run.hpp"
#include "rheodem/scenes/couette_slice.hpp"
#include "rheodem/scenes/shear_run.hpp"  // require_same_parameters

// The Couette measurements list their state with a static for_each_state(self, f) (scenes/
// couette_slice.hpp): the same convention under another name, reached through field_list.
template <>
struct rheodem::field_list<rheodem::scenes::couette_sampler> {
  template <class Self, class F>
  static void visit(Self& s, F& f) { scenes::couette_sampler::for_each_state(s, f); }
};
template <>
struct rheodem::field_list<rheodem::scenes::couette_series> {
  template <class Self, class F>
  static void visit(Self& s, F& f) { scenes::couette_series::for_each_state(s, f); }
};

namespace rheodem::scenes {

/// The open-top slice: moving and fixed y-walls, the floor, gravity along −z; on the process
/// layout Domain (core/domain.hpp).
template <class Domain = single_domain>
using couette_system_on = simulation<contact::linear_spring_dashpot, boundary::couette_box, integrate::velocity_verlet,
                                     features<scene_features{.walls = 3, .gravity = true}>, Domain>;
/// The closed gap (params.closed): two y-walls, x and z periodic, no gravity.
template <class Domain = single_domain>
using closed_gap_system_on = simulation<contact::linear_spring_dashpot, boundary::closed_gap_box,
                                        integrate::velocity_verlet, features<scene_features{.walls = 2}>, Domain>;
using couette_system = couette_system_on<>;
using closed_gap_system = closed_gap_system_on<>;

/// k_n from k* = k_n/(ρ_s d³ G²) with ρ_s = 6/π (unit diameter and mass): the shear-rate scaling.
inline double couette_kn_of_kstar(double kstar, double shear_rate) {
  rheodem::detail::require_positive("kstar", kstar);
  rheodem::detail::require_positive("shear_rate (with kstar)", shear_rate);
  return kstar * (6 / std::numbers::pi) * shear_rate * shear_rate;
}

/// How long a run lasts and how it samples (times in t0, or in 1/G for the closed gap with G = 1).
struct couette_run_plan {
  double time = 40;              // simulated time after settling
  double warmup = 10;            // the first part of it, not averaged
  int sample_every = 50;         // steps between profile samples
  double series_interval = 0.5;  // time per point of the stress-vs-time series

  void validate() const {
    rheodem::detail::require_positive("time", time);
    rheodem::detail::require_closed("warmup", warmup, 0.0, time);
    if (sample_every < 1) throw domain_error("sample_every", sample_every, ">= 1");
    rheodem::detail::require_positive("series_interval", series_interval);
  }
  /// Steps per point of the stress-vs-time series (at least one).
  std::uint64_t series_block_steps(double dt) const {
    return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(series_interval / dt)));
  }
};

/// The whole state of a run (what a checkpoint holds) and the loop that advances it.
template <class System>
class couette_run {
public:
  System sim;
  boundary::couette_slice geometry;
  couette_sampler sampler;
  couette_series series;
  settle_report settle;
  std::uint64_t shear_step = 0;    // steps done since the walls started
  std::uint64_t shear_steps = 0;   // total steps after settling
  std::uint64_t warmup_steps = 0;  // of which not averaged
  double stepping_seconds = 0;     // wall time of advance() (settling excluded)

  /// A fresh run: pack, settle (or compress the closed gap), call on_settled(sim) — e.g. to write
  /// the settled bed — and start the walls. log: progress lines of the set-up (nullptr: silent).
  /// domain: the ranks (and the grid they form) of a distributed System; free grid entries are
  /// chosen with z kept whole (lay_out below).
  template <class OnSettled = null_observer>
  couette_run(const couette_slice_params& p, const couette_run_plan& plan, std::ostream* log = nullptr,
              OnSettled&& on_settled = {}, typename System::domain_type domain = {})
      : params_(p), plan_(plan) {
    p.validate();
    plan.validate();
    sim.domain = std::move(domain);
    lay_out();
    packing_report pr;
    geometry = setup_couette_slice(sim, p, &pr);
    if (log)
      *log << "packing: " << pr.n << " particles poured from a fill at nu = " << pr.solid_fraction
           << ", max overlap " << pr.max_overlap << '\n';
    settle = p.closed ? compress_closed_gap(sim, geometry, p) : settle_couette_slice(sim, p);
    if (log && p.closed)
      *log << "compressed to nu = " << p.nu0 << " in " << settle.time << " (" << settle.steps
           << " steps), kinetic energy per particle " << settle.kinetic_energy << '\n';
    else if (log)
      *log << "settled after " << settle.time << " t0 (" << settle.steps << " steps), kinetic energy per particle "
           << settle.kinetic_energy << '\n';
    on_settled(std::as_const(sim));
    start_shear(sim, geometry, p);
    sampler = couette_sampler(geometry, p, sim.collision_time());
    series = couette_series(geometry, p, plan.series_block_steps(sim.dt), sim.dt);
    count_steps();
  }
  /// A run continued from a checkpoint written by save(). check(name, saved, given) is called for
  /// every parameter the arguments must repeat (require_same_parameters throws on a difference).
  template <class Check = require_same_parameters>
  couette_run(const couette_slice_params& p, const couette_run_plan& plan, const std::string& checkpoint_file,
              Check&& check = {}, typename System::domain_type domain = {})
      : params_(p), plan_(plan) {
    p.validate();
    plan.validate();
    sim.domain = std::move(domain);
    lay_out();
    io::checkpoint_extras x;
    io::load_checkpoint(checkpoint_file, sim, x);
    if constexpr (distributed) sim.domain.distribute_loaded(sim);  // every rank read it all
    const auto saved = x.get<couette_slice_params>("params");
    check("nu0", saved.nu0, p.nu0);
    check("mu", saved.mu, p.mu);
    check("mu_wall", saved.mu_wall, p.mu_wall);
    check("e", saved.e, p.e);
    check("kn", saved.kn, p.kn);
    check("shear_rate", saved.shear_rate, p.shear_rate);
    check("vz", saved.vz, p.vz);
    check("box", saved.length_x, p.length_x);
    check("dt_fraction", saved.dt_fraction, p.dt_fraction);
    check("seed", static_cast<double>(saved.seed), static_cast<double>(p.seed));
    check("closed", saved.closed ? 1.0 : 0.0, p.closed ? 1.0 : 0.0);
    geometry = x.get<boundary::couette_slice>("geometry");
    settle = x.get<settle_report>("settle");
    shear_step = x.get<std::uint64_t>("shear_step");
    x.get_fields("sampler", sampler);
    x.get_fields("series", series);
    check("series_interval", static_cast<double>(series.block_steps) * sim.dt,
          static_cast<double>(plan.series_block_steps(sim.dt)) * sim.dt);
    count_steps();
  }

  const couette_slice_params& params() const noexcept { return params_; }
  const couette_run_plan& plan() const noexcept { return plan_; }
  /// Fraction of the shear done, in [0, 1].
  double progress() const noexcept {
    return shear_steps ? static_cast<double>(shear_step) / static_cast<double>(shear_steps) : 1.0;
  }

  /// Advance to the end of the run (resumable from any shear_step); after_step(*this) after every
  /// step, once its samples are taken.
  template <class AfterStep = null_observer>
  void advance(AfterStep&& after_step = {}) {
    const double t0 = rheodem::detail::wall_seconds();
    while (shear_step < shear_steps) {
      sim.advance();
      ++shear_step;
      series.accumulate(sim);
      if (shear_step > warmup_steps) {
        sampler.accumulate(sim);
        if ((shear_step - warmup_steps) % static_cast<std::uint64_t>(plan_.sample_every) == 0) sampler.sample(sim);
      }
      if constexpr (!std::is_same_v<std::decay_t<AfterStep>, null_observer>) after_step(*this);
    }
    stepping_seconds += rheodem::detail::wall_seconds() - t0;
  }

  /// Save the whole run: simulation, geometry, sampler state, counters and the scene parameters.
  /// Over several ranks the system is gathered on rank 0 into a single-process simulation, which
  /// rank 0 writes (every rank holds the same measurements); every rank must call it.
  void save(const std::string& file) const {
    const auto write = [&](const auto& s) {
      io::save_checkpoint(file, s, io::named("params", params_), io::named("geometry", geometry),
                          io::named("settle", settle), io::named("shear_step", shear_step),
                          io::named("sampler", sampler), io::named("series", series));
    };
    parallel::with_whole_system(sim, write);
  }

  /// Particles in the whole system (over every rank; a collective there).
  std::size_t particle_count() const {
    return static_cast<std::size_t>(sim.domain.sum(static_cast<double>(sim.parts.n_owned())));
  }
  /// Processes the run is spread over (1 without MPI).
  int ranks() const noexcept {
    if constexpr (distributed) return sim.domain.ranks();
    else return 1;
  }

  /// The report: the keys of `couette_slice --json`, in its order (docs/output.md). Over MPI
  /// ranks every rank must call it (the particle count is a reduction); write it from one.
  void write_json(io::json_writer& j) const {
    const auto r = sampler.results();
    const std::size_t n = particle_count();
    const auto measured = [&j](const char* key, const std::string& err_key, const measure::estimate& m) {
      j.value(key, m.value).value(err_key, m.error);
    };
    j.begin_object();
    measured("wall_shear_stress", "wall_shear_stress_err", r.wall_shear_stress);
    measured("wall_normal_stress", "wall_normal_stress_err", r.wall_normal_stress);
    measured("stress_ratio", "stress_ratio_err", r.stress_ratio);
    measured("bed_height", "bed_height_err", r.bed_height);
    measured("bed_top", "bed_top_err", r.bed_top);
    measured("fixed_wall_shear_stress", "fixed_wall_shear_stress_err", r.fixed_wall_shear_stress);
    measured("fixed_wall_normal_stress", "fixed_wall_normal_stress_err", r.fixed_wall_normal_stress);
    measured("order_parameter", "order_parameter_err", r.order_parameter);
    j.begin_object("profiles").array("y", r.y).array("nu", r.nu).array("vx", r.vx)
        .array("order_parameter", r.op).end_object();
    j.begin_object("series").array("t", series.time).array("wall_shear_stress", series.shear)
        .array("wall_normal_stress", series.normal).end_object();
    j.value("n_particles", n)
        .value("ranks", ranks())
        .value("steps", static_cast<long long>(shear_step))
        .value("settle_steps", static_cast<long long>(settle.steps))
        .value("samples", r.samples)
        .value("dt", sim.dt)
        .value("moving_wall_speed", geometry.vx)
        .value("wall_seconds", stepping_seconds)
        .value("particle_steps_per_second", static_cast<double>(n) * static_cast<double>(shear_step) / stepping_seconds);
    // the contact parameters as used (scripts/lammps_couette.sh writes the LAMMPS scene from them)
    const auto contact_object = [&j](const char* key, const contact::spring_dashpot_params& c) {
      j.begin_object(key).value("kn", c.kn).value("kt", c.kt).value("gamma_n", c.gamma_n)
          .value("gamma_t", c.gamma_t).value("mu", c.mu).end_object();
    };
    contact_object("contact", sim.contact);
    contact_object("wall_contact", sim.walls[boundary::couette_slice::moving_wall].params);
    if constexpr (System::n_walls == boundary::couette_slice::wall_count)
      contact_object("floor_contact", sim.walls[boundary::couette_slice::floor_wall].params);
    j.value("skin", sim.nlist.skin).value("length_x", geometry.length_x).value("gap", geometry.gap);
    if constexpr (distributed)
      if (ranks() > 1) detail::write_mpi_statistics(j, sim, n, shear_step);
    j.end_object();
  }

private:
  static constexpr bool distributed = System::domain_type::distributed;
  couette_slice_params params_;
  couette_run_plan plan_;

  /// Over MPI ranks the bed is cut across x and y, not along z unless the grid given asks for it:
  /// the ranks above the bed would own nothing. The domain's keep_whole(2) does that (a grid
  /// leaves a free z entry at 1; slabs along z, slab_domain's default, are turned to x, the
  /// periodic direction, so that every rank holds an equal share of the bed and meets both walls).
  void lay_out() {
    if constexpr (distributed) sim.domain.keep_whole(2);
  }

  void count_steps() {
    shear_steps = static_cast<std::uint64_t>(std::llround(plan_.time / sim.dt));
    warmup_steps = static_cast<std::uint64_t>(std::llround(plan_.warmup / sim.dt));
  }
};

}  // namespace rheodem::scenes
