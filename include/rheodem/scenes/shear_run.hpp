// rheodem/scenes/shear_run.hpp — one complete homogeneous-shear run: warm-up, then production
// with a sample every N steps into a time average, under any of the three protocols (volume
// controlled, pressure controlled, oscillatory), resumable from a checkpoint, and its report as
// the documented JSON object (docs/output.md, `homogeneous_shear --json`).
//
// The example program and the Python module both run this object, so the command line and
// `rheodem.homogeneous_shear(...)` print the same digits for the same parameters: the run lives in
// one place, and the front ends only parse their arguments, add observers (progress, files) and
// choose where the JSON goes.
//
//   scenes::shear_run_options o;  o.scene.nu = 0.6;  o.strain = 5;
//   scenes::shear_run<contact::linear_spring_dashpot, integrate::velocity_verlet> r(o);
//   r.advance();                        // or r.advance(progress, snapshots, ...): extra observers
//   io::json_writer j(std::cout);  r.write_json(j, {"linear", "velocity_verlet"});
//
// Domain: the process layout (core/domain.hpp). With parallel::grid_domain the same run goes over
// MPI ranks: every rank sets up the same scene and keeps its sub-domain's particles; the measurements are reduced
// over ranks, so every rank holds the same averages (write the JSON from one). A checkpoint is
// one single-process file whatever the rank count (rank 0 writes it); a run resumes from it on any
// number of ranks — bit for bit on one, to round-off on several (the state is redistributed).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "rheodem/core/domain.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/core/parallel.hpp"
#include "rheodem/io/checkpoint.hpp"
#include "rheodem/io/json.hpp"
#include "rheodem/io/measure_json.hpp"
#include "rheodem/measure/oscillation.hpp"
#include "rheodem/measure/sampler.hpp"
#include "rheodem/measure/time_average.hpp"
#include "rheodem/parallel/whole_system.hpp"
#include "rheodem/run.hpp"
#include "rheodem/scenes/homogeneous_shear.hpp"
#include "rheodem/scenes/pressure_control.hpp"

namespace rheodem::scenes {

/// How the box is driven besides the Lees–Edwards shear. pressure > 0: the box height follows the
/// target σ_yy = pressure over the relaxation time (in 1/γ̇); omega > 0: oscillatory shear
/// γ(t) = amplitude sin(omega t). At most one of the two.
struct shear_protocol {
  double pressure = 0, pressure_relaxation = 1, amplitude = 0, omega = 0;

  bool pressure_controlled() const noexcept { return pressure > 0; }
  bool oscillating() const noexcept { return omega > 0; }
  void validate() const {
    rheodem::detail::require_non_negative("pressure", pressure);
    rheodem::detail::require_positive("pressure_relaxation", pressure_relaxation);
    rheodem::detail::require_non_negative("oscillation frequency", omega);
    if (oscillating()) rheodem::detail::require_open("oscillation amplitude", amplitude, 0.0, 1e6);
    if (pressure_controlled() && oscillating())
      throw configuration_error("pressure and oscillation: choose one protocol");
  }
};

/// Everything that defines a run besides the contact law and the integrator.
struct shear_run_options {
  homogeneous_shear_params scene;
  double strain = 5;               // averaged strain (a time in 1/γ̇ under oscillation)
  double warmup = 2;               // strain run first, not averaged
  std::uint64_t sample_every = 10; // steps between samples
  std::size_t slabs = 1;           // slab profiles along y
  shear_protocol protocol;

  void validate() const {
    rheodem::detail::require_positive("strain", strain);
    rheodem::detail::require_non_negative("warmup", warmup);
    if (sample_every < 1) throw domain_error("sample_every", static_cast<double>(sample_every), ">= 1");
    if (slabs < 1) throw domain_error("slabs", static_cast<double>(slabs), ">= 1");
    protocol.validate();
  }
};

/// The names a report prints for the law and the integrator (the front end's choice of words).
struct shear_run_names {
  std::string_view contact, integrator;
};

/// The default check of a resumed run's parameters against the checkpoint's: they must be equal.
struct require_same_parameters {
  void operator()(const char* name, double saved, double given) const {
    if (saved != given)
      throw configuration_error(std::string("resume: the checkpoint was written with ") + name + " = " +
                                std::to_string(saved) + ", the run asks for " + std::to_string(given));
  }
};

namespace detail {
/// The "mpi" object of a run's report over several ranks: the ghost share, the time in exchanges
/// (the slowest rank's), the bytes per step (docs/scaling.md). A collective; instantiated for a
/// distributed domain only.
template <class Sim>
void write_mpi_statistics(io::json_writer& j, const Sim& sim, std::size_t n_particles, std::uint64_t steps) {
  const auto& st = sim.domain.statistics();
  const double ghosts = sim.domain.sum(static_cast<double>(sim.parts.ghosts));
  const double bytes = sim.domain.sum(static_cast<double>(st.refresh_bytes + st.rebuild_bytes));
  const auto grid = sim.domain.dims();
  j.begin_object("mpi")
      .array("rank_grid", {static_cast<double>(grid[0]), static_cast<double>(grid[1]), static_cast<double>(grid[2])})
      .value("ghost_fraction", ghosts / static_cast<double>(n_particles))
      .value("comm_seconds", sim.domain.max(st.comm_seconds))
      .value("bytes_per_step", bytes / static_cast<double>(std::max<std::uint64_t>(steps, 1)))
      .value("migrations", sim.domain.sum(static_cast<double>(st.migrations)))
      .end_object();
}
}  // namespace detail

template <class Law, class Integrator, class Domain = single_domain>
class shear_run {
public:
  using sim_t = simulation<Law, boundary::lees_edwards, Integrator, features<>, Domain>;

  sim_t sim;
  measure::sampler<sim_t> sampler;
  measure::time_average averages;
  packing_report packing;
  std::uint64_t warmup_steps = 0, production_steps = 0;
  double stepping_seconds = 0;       // wall time of the time-stepping loops (packing excluded)
  measure::first_harmonic response;  // oscillatory shear: G', G'' and the strain amplitude

  /// A fresh run: pack, start the protocol, initialize. `domain`: the process layout (over MPI
  /// ranks, e.g. a parallel::grid_domain with a given grid; by default its default).
  explicit shear_run(const shear_run_options& o, Domain domain = {}) : opt_(o), scene_(o.scene) {
    sim.domain = std::move(domain);
    o.validate();
    begin_protocol();
    setup_homogeneous_shear(sim, o.scene, &packing);
    if (protocol().oscillating()) sim.box.oscillate(protocol().amplitude, protocol().omega, sim.dt);
    sim.initialize();
    plan();
  }
  /// A run continued from a checkpoint written by save(). check(name, saved, given) is called for
  /// every parameter the options must repeat (require_same_parameters throws on a difference).
  template <class Check = require_same_parameters>
  shear_run(const shear_run_options& o, const std::string& checkpoint_file, Check&& check = {}, Domain domain = {})
      : opt_(o), scene_(o.scene) {
    sim.domain = std::move(domain);
    o.validate();
    begin_protocol();
    resume(checkpoint_file, check);
    plan();
  }

  const shear_run_options& options() const noexcept { return opt_; }
  const shear_protocol& protocol() const noexcept { return opt_.protocol; }
  std::uint64_t total_steps() const noexcept { return warmup_steps + production_steps; }
  bool in_production() const noexcept { return sim.step >= warmup_steps; }
  /// Fraction of the whole run done, in [0, 1].
  double progress() const noexcept {
    return total_steps() ? static_cast<double>(sim.step) / static_cast<double>(total_steps()) : 1.0;
  }

  /// Run whatever is left of both phases (a resumed run continues from sim.step). The observers
  /// (lvalues: they keep their state across the phases) run after each step's samples are taken,
  /// in the order given; the run's own sampling comes first.
  template <class... Observers>
  void advance(Observers&... extra) {
    const std::uint64_t n = opt_.sample_every;
    if (sim.step < warmup_steps) {
      if (protocol().pressure_controlled()) {  // the height already follows the target in the warm-up
        auto steer = rheodem::sample_every(n, [this, n](const sim_t& s) { control(sampler(s), n); });
        stepping_seconds += run(sim, warmup_steps - sim.step, steer, extra...).wall_seconds;
      } else {
        stepping_seconds += run(sim, warmup_steps - sim.step, extra...).wall_seconds;
      }
    }
    if (sim.step < total_steps()) {
      auto sample = rheodem::sample_every(n, [this, n](const sim_t& s) {
        const measure::snapshot& snap = sampler(s);
        averages.add(snap);
        if (protocol().oscillating())
          response.add(s.box.clock, measure::shear_stress(snap.box.stress.total()), s.box.strain);
        control(snap, n);
      });
      stepping_seconds += run(sim, total_steps() - sim.step, sample, extra...).wall_seconds;
    }
  }

  /// Save the complete state: the simulation plus the averages, the packing report, the scene and
  /// the protocol (a resumed run must use the same ones).
  void save(const std::string& file) const {
    // over several ranks the whole system, gathered on rank 0 into a single-process simulation
    parallel::with_whole_system(sim, [&](const auto& s) {
      io::save_checkpoint(file, s, io::named("avg", averages), io::named("packing", packing), io::named("scene", scene_),
                          io::named("protocol", protocol()), io::named("oscillation.response", response));
    });
  }

  /// Particles in the whole system (over every rank).
  std::size_t particle_count() const {
    return static_cast<std::size_t>(sim.domain.sum(static_cast<double>(sim.parts.n_owned())));
  }
  /// Processes the run is spread over (1 without MPI).
  int ranks() const noexcept {
    if constexpr (Domain::distributed) return sim.domain.ranks();
    else return 1;
  }

  /// The report: the keys of `homogeneous_shear --json`, in its order (docs/output.md). Over MPI
  /// ranks, every rank must call it (the particle count is a reduction); write it from one.
  void write_json(io::json_writer& j, shear_run_names names) const {
    const shear_run_options& o = opt_;
    const auto& a = averages;
    const std::size_t n_particles = particle_count();
    const double pss = static_cast<double>(n_particles) * static_cast<double>(total_steps()) / stepping_seconds;
    j.begin_object()
        .value("n_particles", n_particles)
        .value("steps", static_cast<long long>(total_steps()))
        .value("samples", a.samples())
        .value("nu", o.scene.nu)
        .value("mu", o.scene.mu)
        .value("e", o.scene.e)
        .value("kstar", o.scene.kstar)
        .value("box", o.scene.box)
        .value("strain", o.strain)
        .value("warmup", o.warmup)
        .value("seed", static_cast<long long>(o.scene.seed))
        .value("contact", names.contact)
        .value("integrator", names.integrator)
        .value("threads", parallel::max_threads())
        .value("ranks", ranks())
        .value("dt", sim.dt)
        .value("t_star", sampler.t_star())
        .value("packing_max_overlap", packing.max_overlap);
    io::write_measurements(j, a);
    // ν (set by the packing, or measured in a pressure-controlled box) and I = γ̇ d sqrt(ρ_s/σ_yy)
    const auto nu = a.solid_fraction();
    const auto syy = a.stress(measure::part::total)[1];
    const auto I = inertial_number(o.scene.gdot, 1.0, units::unit_sphere_density, syy.value, syy.error);
    j.value("solid_fraction", nu.value).value("solid_fraction_err", nu.error);
    j.value("inertial_number", I.value).value("inertial_number_err", I.error);
    const shear_protocol& pr = protocol();
    if (pr.pressure_controlled()) j.value("pressure_target", pr.pressure).value("pressure_relaxation", pr.pressure_relaxation);
    if (pr.oscillating()) {
      j.begin_object("oscillation").value("amplitude", pr.amplitude).value("frequency", pr.omega).end_object();
      j.value("strain_amplitude", response.strain_max);
      j.value("storage_modulus", response.storage_modulus()).value("loss_modulus", response.loss_modulus());
    }
    io::write_steady_state(j, a);
    if constexpr (Domain::distributed) {
      // Over ranks: the ghost share, the time in exchanges (the slowest rank's) and the bytes per
      // step (docs/scaling.md). On one rank the report is the single process's.
      if (ranks() > 1) detail::write_mpi_statistics(j, sim, n_particles, total_steps());
    }
    j.value("wall_seconds", stepping_seconds).value("particle_steps_per_second", pss).end_object();
  }

private:
  shear_run_options opt_;
  homogeneous_shear_params scene_;  // the checkpoint's scene when resumed

  void begin_protocol() {
    if (protocol().oscillating()) response = measure::first_harmonic(protocol().amplitude, protocol().omega);
  }
  /// The sampler (t* resolved now: reported even with nothing left to run) and the step counts.
  void plan() {
    measure::sampler_options so;
    so.slabs = opt_.slabs;
    sampler = measure::sampler<sim_t>(so, sim);
    const double strain_per_step = opt_.scene.gdot * sim.dt;
    warmup_steps = static_cast<std::uint64_t>(std::ceil(opt_.warmup / strain_per_step - 1e-9));
    production_steps = static_cast<std::uint64_t>(std::ceil(opt_.strain / strain_per_step - 1e-9));
  }
  template <class Check>
  void resume(const std::string& file, Check& check) {
    io::checkpoint_extras x;
    io::load_checkpoint(file, sim, x);
    if constexpr (Domain::distributed) sim.domain.distribute_loaded(sim);  // every rank read it all
    const auto saved = x.get<homogeneous_shear_params>("scene");
    const homogeneous_shear_params& given = opt_.scene;
    check("nu", saved.nu, given.nu);
    check("mu", saved.mu, given.mu);
    check("e", saved.e, given.e);
    check("kstar", saved.kstar, given.kstar);
    check("box", saved.box, given.box);
    check("dt_fraction", saved.dt_fraction, given.dt_fraction);
    check("seed", static_cast<double>(saved.seed), static_cast<double>(given.seed));
    scene_ = saved;
    x.get_fields("avg", averages);
    packing = x.get<packing_report>("packing");
    const auto sp = x.get<shear_protocol>("protocol");
    const shear_protocol& gp = protocol();
    check("pressure", sp.pressure, gp.pressure);
    check("pressure_relaxation", sp.pressure_relaxation, gp.pressure_relaxation);
    check("oscillation_amplitude", sp.amplitude, gp.amplitude);
    check("oscillation_frequency", sp.omega, gp.omega);
    response = x.get<measure::first_harmonic>("oscillation.response");
  }
  /// Height control at every sample (warm-up and production alike).
  void control(const measure::snapshot& snap, std::uint64_t every_steps) {
    if (!protocol().pressure_controlled()) return;
    const pressure_control pc{protocol().pressure, protocol().pressure_relaxation};
    pc.update(sim, snap.box.stress.total()(1, 1), static_cast<double>(every_steps) * sim.dt);
  }
};

}  // namespace rheodem::scenes
