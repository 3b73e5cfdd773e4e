// rheodem/simulation.hpp — the composed system: simulation<Law, Boundary, Integrator, Features>.
//
// A thin bundle of policies, not a god class. Everything a scene does not use is absent
// at compile time: walls (Features::walls == 0), gravity, external damping (A.7), contact-age
// tracking for the order parameter, per-contact sampling (only on steps that an observer asks for).
//
//   using sim = rheodem::simulation<contact::linear_spring_dashpot, boundary::lees_edwards>;
//   sim s;  s.box = ...; s.contact = ...; s.dt = ...; add particles to s.parts;
//   s.initialize();  s.advance();  // or rheodem::run(s, steps, observers...)
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "rheodem/boundary/plane_wall.hpp"
#include "rheodem/boundary/boundary.hpp"
#include "rheodem/contact/collision.hpp"
#include "rheodem/contact/for_each_contact.hpp"
#include "rheodem/contact/force_loop.hpp"
#include "rheodem/contact/law.hpp"
#include "rheodem/contact/spring_dashpot.hpp"
#include "rheodem/contact/wall_loop.hpp"
#include "rheodem/core/domain.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/core/features.hpp"
#include "rheodem/core/message.hpp"
#include "rheodem/core/particles.hpp"
#include "rheodem/core/step_timers.hpp"
#include "rheodem/integrate/integrator.hpp"
#include "rheodem/integrate/velocity_verlet.hpp"
#include "rheodem/neighbor/pair_history.hpp"
#include "rheodem/neighbor/verlet_list.hpp"

namespace rheodem {

namespace detail {
// Each lists its state (core/fields.hpp); an absent feature lists nothing.
template <bool On> struct gravity_field {
  static constexpr bool enabled = false;
  template <class F> void for_each_field(F&&) const {}
};
template <> struct gravity_field<true> {
  static constexpr bool enabled = true;
  vec3 g{0, 0, -1};
  template <class F> void for_each_field(F&& f) { f("g", g); }
  template <class F> void for_each_field(F&& f) const { f("g", g); }
};
template <bool On> struct damping_coefficient {
  static constexpr bool enabled = false;
  template <class F> void for_each_field(F&&) const {}
};
template <> struct damping_coefficient<true> {
  static constexpr bool enabled = true;
  double b = 0;
  template <class F> void for_each_field(F&& f) { f("b", b); }
  template <class F> void for_each_field(F&& f) const { f("b", b); }
};
}  // namespace detail

template <contact::contact_law Law, boundary::boundary Boundary, integrate::integrator Integrator = integrate::velocity_verlet,
          class Features = features<>, domain Domain = single_domain>
class simulation {
public:
  using law_type = Law;
  using boundary_type = Boundary;
  using integrator_type = Integrator;
  using features_type = Features;
  using domain_type = Domain;
  /// The same system on one process (checkpoints and per-particle files of a distributed run are
  /// written from such a copy: parallel/whole_system.hpp).
  using single_process = simulation<Law, Boundary, Integrator, Features>;
  using record = neighbor::contact_record<typename Law::template history<double>, Features::track_age>;
  using wall_type = boundary::basic_plane_wall<typename Law::params>;
  static constexpr std::size_t n_walls = Features::walls;

  // ---- state (public: a system is a plain bundle; invariants are restored by initialize()) ----
  particles parts;
  Boundary box;
  typename Law::params contact{};                 // particle–particle parameters
  std::array<wall_type, n_walls> walls{};
  std::array<vec3, n_walls> wall_force{};         // force of the particles on each wall, last step
  [[no_unique_address]] detail::gravity_field<Features::gravity> gravity;
  [[no_unique_address]] detail::damping_coefficient<Features::external_damping> damping;
  // Seconds per pass of advance() (features<{.timing = true}>; an empty member otherwise).
  [[no_unique_address]] detail::maybe_step_timers<Features::timing> timers;
  Integrator integrator{};
  // The process layout (core/domain.hpp): empty for one process; the MPI decomposition's
  // communicator, slab and ghost lists otherwise.
  [[no_unique_address]] Domain domain{};
  neighbor::verlet_list nlist;
  std::vector<record> records;                                  // parallel to nlist
  std::vector<std::array<record, n_walls>> wall_records;        // per particle, per wall
  std::vector<contact::contact_sample> samples;                 // parallel to nlist, sampling steps
  std::vector<std::array<contact::contact_sample, n_walls>> wall_samples;
  double dt = 0;
  double time = 0;
  std::uint64_t step = 0;
  double max_overlap = 0;      // largest δ/d of the last step
  // Blow-up guard: δ/d beyond this stops the run. Not 0.1: dense frictional shear at
  // k* = 1e5 (ν = 0.62, μ = 0.5) legitimately reaches max δ/d ≈ 0.09 (measured).
  double overlap_limit = 0.25;
  int guard_every = 100;       // steps between the full non-finite-value scans (check_finite)
  // Per-step explosion guard (check_step): a particle moving more than this many of its own
  // diameters in one step stops the run (the contact model and the Verlet skin assume |v| dt ≪ d;
  // blow-ups grow exponentially and pass it within a few steps). 0 disables it.
  double displacement_limit = 0.5;
  bool force_dt = false;       // accept a dt above the integrator's stability bound

  /// Validate, wrap, sort, build the neighbour list and evaluate the initial forces. The
  /// evaluation is evaluate-only: contacts present at t = 0 start with zero history and age, and
  /// their first step advances both by dt (as LAMMPS' setup does).
  void initialize() {
    validate();
    rebuild();
    compute_forces<false>();
    form_initial_contacts();
    integrator.reset(parts, dt);
    initialized_ = true;
  }

  /// A law that reaches beyond contact holds a contact once formed: the pairs (and wall contacts)
  /// touching at t = 0 are formed at t = 0, so a pair that starts in contact and separates on the
  /// first step stays held. The evaluate-only pass above writes no records (their age and
  /// history start at the first step); the touching flag is all that is set here, so calling
  /// initialize() again changes nothing. For contact-only laws the flag has no effect before the
  /// first step, which sets it.
  void form_initial_contacts() {
    if constexpr (contact::law_detail::reaches_beyond_contact<Law>()) {
      contact::for_each_contact(*this, [&](std::size_t, std::size_t, std::size_t k, const contact::geometry&) {
        records[k].touching = true;
      });
      contact::for_each_wall_contact(*this, [&](std::size_t i, std::size_t w, const contact::geometry&) {
        wall_records[i][w].touching = true;
      });
    }
  }

  /// Advance one step. With Sample = true the per-contact sample buffers are filled.
  template <bool Sample = false>
  void advance() {
    if (!initialized_) initialize();
    [[maybe_unused]] double t0 = 0;
    // With the timing feature, the seconds since the last lap go to one of sim.timers' passes.
    [[maybe_unused]] auto lap = [&](double step_timers::*pass) {
      if constexpr (decltype(timers)::enabled) {
        const double t1 = detail::monotonic_seconds();
        timers.*pass += t1 - t0;
        t0 = t1;
      }
    };
    if constexpr (decltype(timers)::enabled) t0 = detail::monotonic_seconds();
    integrator.pre_force(parts, box, dt);
    box.advance(dt);
    for (auto& w : walls) w.advance(dt);
    time += dt;
    ++step;  // before the forces: a guard firing inside compute_forces names the step it is in
    lap(&step_timers::integrate);
    const bool stale = domain.any(nlist.needs_rebuild(parts, box, time));
    lap(&step_timers::rebuild_check);
    if (stale) {
      rebuild();
      // The new ghosts carry the particle arrays, not the integrator's step velocities.
      if constexpr (ghost_step_rows) refresh_ghosts();
      lap(&step_timers::neighbour);
      if constexpr (decltype(timers)::enabled) ++timers.rebuilds;
    } else if constexpr (Domain::distributed) {
      refresh_ghosts();  // the owners' drifted positions and velocities
      lap(&step_timers::neighbour);
    }
    evaluate<Sample, true>(parts.force.data(), parts.torque.data(), wall_force, true);
    lap(&step_timers::force);
    integrator.post_force(parts, box, dt);
    lap(&step_timers::integrate);
    guard_all_ranks([&] {
      check_step();
      if (guard_every > 0 && step % static_cast<std::uint64_t>(guard_every) == 0) check_finite();
    });
    lap(&step_timers::guard);
    if constexpr (decltype(timers)::enabled) ++timers.steps;
  }

  /// The cheap per-step blow-up guard: one pass over positions and velocities. A non-finite sum
  /// triggers the full scan that names the particle (positions are summed too: a NaN position
  /// fails every overlap test, so it would otherwise sit there with zero force and finite
  /// velocity); a runaway speed is reported with its particle.
  void check_step() const {
    const std::size_t n = parts.size();
    double ke = 0, xs = 0, worst = 0;  // Σ m v², Σ (x + y + z), max (|v| dt / d)²
#pragma omp parallel for reduction(+ : ke, xs) reduction(max : worst) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const double v2 = norm2(parts.velocity[i]);
      ke += parts.mass[i] * v2;
      xs += parts.position[i].x + parts.position[i].y + parts.position[i].z;
      worst = std::max(worst, v2 / (4 * parts.radius[i] * parts.radius[i]));
    }
    if (!std::isfinite(ke) || !std::isfinite(xs)) {
      check_finite();
      rheodem::detail::message_builder os;
      os << "kinetic energy overflow at step " << step << " (t = " << time << ")";
      throw instability_error(os.str());
    }
    if (displacement_limit > 0 && worst * dt * dt > displacement_limit * displacement_limit) {
      std::size_t who = 0;
      double best = -1;
      for (std::size_t i = 0; i < n; ++i)
        if (const double w = norm2(parts.velocity[i]) / (4 * parts.radius[i] * parts.radius[i]); w > best) { best = w; who = i; }
      rheodem::detail::message_builder os;
      os << "kinetic energy explosion at step " << step << " (t = " << time << "): particle id " << parts.id[who]
         << " moves " << std::sqrt(best) * dt << " diameters per step (speed " << norm(parts.velocity[who])
         << "), above displacement_limit = " << displacement_limit << " (reduce dt or increase damping)";
      throw instability_error(os.str());
    }
  }

  /// Time of a binary collision of two particles like the first one, as the law defines it (A.10;
  /// Hertz: at its reference impact speed, the one its γ_n was set at).
  double collision_time() const {
    const double m = parts.size() ? parts.mass[0] : 1.0, a = parts.size() ? parts.radius[0] : 0.5;
    return Law::collision_time(contact, 0.5 * m, 2 * a);
  }

  /// Largest stable ω dt of the integrator on an undamped spring, as the integrator states it
  /// (integrate/integrator.hpp; checked against the von Neumann analysis of each step map in
  /// tests/reliability/guard_test.cpp): 2 for velocity Verlet, leapfrog and symplectic Euler,
  /// 1.1 for Gear-5.
  static constexpr double stability_limit() noexcept { return Integrator::stability_limit; }

  /// How far beyond contact the law interacts between the largest particles (0 for contact-only
  /// laws): the neighbour list's reach.
  double law_reach() const {
    if constexpr (contact::law_detail::reaches_beyond_contact<Law>()) {
      const double a = domain.max(parts.max_radius());
      return a > 0 ? Law::range(contact, a, a) : 0.0;
    } else {
      return 0.0;
    }
  }

  /// Rebuild the neighbour list now: wrap positions, sort spatially, carry the history across.
  void rebuild() {
    nlist.reach = law_reach();
    auto& table = history_scratch_;  // a member: its buffers are reused from rebuild to rebuild
    if constexpr (record::stores) table.gather(parts, box, nlist, records);
    if constexpr (Domain::distributed) {
      domain.drop_ghosts(parts);
      if constexpr (n_walls > 0) wall_records.resize(parts.size());  // rows parallel to the owned particles
    }
    {
      const std::size_t n = parts.size();
      // (wrap is const in the boundary contract; each thread wraps the particles it integrates)
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) box.wrap(parts.position[i], parts.velocity[i]);
    }
    box.on_rebuild();
    // Distributed: particles that left this rank's sub-domain go to their new owners, each with
    // the records of its contacts (the table), then every rank appends the ghosts its pairs need.
    // The wall records travel as rows of their particles. (The first rebuild lays out the rank
    // grid, for the list cutoff: the same on every rank, whoever holds which particle.)
    [[maybe_unused]] double ghost_cutoff = 0;
    if constexpr (Domain::distributed) {
      ghost_cutoff = domain.max(nlist.cutoff_max(parts));
      domain.lay_out(box, ghost_cutoff);
      nlist.window = domain.list_window(box, ghost_cutoff);  // the grid covers this rank's share
      if constexpr (n_walls > 0) domain.migrate(parts, box, table, integrator, wall_records);
      else domain.migrate(parts, box, table, integrator);
    }
    sort_spatially();
    if constexpr (Domain::distributed) domain.make_ghosts(parts, box, ghost_cutoff);
    nlist.build(parts, box, time);
    if constexpr (record::stores) table.scatter(parts, box, nlist, records);
    clear_samples();
    if constexpr (n_walls > 0) {
      wall_records.resize(parts.size());
      wall_samples.resize(parts.size());
    }
  }

  /// Contact-history table keyed by ids (checkpoints; diagnostics).
  neighbor::pair_history_table<record> history_table() const {
    neighbor::pair_history_table<record> t;
    if constexpr (record::stores) t.gather(parts, nlist, records);
    return t;
  }
  /// Replace the contact history from an id-keyed table (restart).
  void restore_history(const neighbor::pair_history_table<record>& t) {
    if constexpr (record::stores) t.scatter(parts, nlist, records);
  }

  bool initialized() const noexcept { return initialized_; }
  void mark_initialized() noexcept { initialized_ = true; }

  /// Forces, torques and wall forces of the current state (and, with Sample, the per-contact
  /// samples), evaluate-only: no contact's history, age, stuck flag or record changes, so calling
  /// it any number of times gives the same state (initialize() uses it; call it after changing
  /// positions or velocities by hand). It does replace parts.force/torque by the forces of the
  /// current velocities (velocity Verlet's step used the half-step ones); to measure between
  /// steps without touching anything, use refresh_samples().
  template <bool Sample = false>
  void compute_forces() {
    evaluate<Sample, false>(parts.force.data(), parts.torque.data(), wall_force, true);
  }

  /// Fill the per-contact samples (sim.samples, sim.wall_samples) for the current state and
  /// change nothing else: forces, torques, wall forces, contact records and diagnostics stay as
  /// the last step left them, so a run continues bit for bit. The measurements' way to sample
  /// outside the run loop (e.g. before writing a snapshot).
  void refresh_samples() {
    probe_force_.assign(parts.size(), vec3{});
    probe_torque_.assign(parts.size(), vec3{});
    std::array<vec3, n_walls> wf{};
    evaluate<true, false>(probe_force_.data(), probe_torque_.data(), wf, false);
  }

private:
  /// The force evaluation: Commit = true is a time step's (the contacts' history advances with the
  /// integrator's step velocities, ages by dt), false is evaluate-only. Forces go to F, T and wf;
  /// `diagnostics` updates max_overlap and applies the overlap guard.
  template <bool Sample, bool Commit>
  void evaluate(vec3* F, vec3* T, std::array<vec3, n_walls>& wf, bool diagnostics) {
    constexpr bool separate = Commit && Integrator::separate_step_velocity;
    contact::step_motion motion{};
    if constexpr (separate && ghost_step_rows) motion = {step_v_.data(), step_w_.data()};
    else if constexpr (separate) motion = {integrator.step_velocity(), integrator.step_omega()};
    const std::size_t n = parts.size();
    double mo = contact::pair_forces<Sample, Commit, separate, Law>(parts, nlist, records, samples, contact, box, dt,
                                                                    motion, F, T, scratch_);
    if constexpr (n_walls > 0) {
      const double mw = contact::wall_forces<Sample, Commit, separate, Law>(parts, walls, wall_records, wall_samples, box,
                                                                            wf, dt, motion, F, T);
      mo = std::max(mo, mw);
      // Each rank has its owned particles' share of a wall's force; a time step's is the total.
      if constexpr (Domain::distributed)
        if (diagnostics) {
          std::array<double, 3 * n_walls> sum{};
          for (std::size_t w = 0; w < n_walls; ++w) for (int a = 0; a < 3; ++a) sum[3 * w + a] = wf[w][a];
          domain.sum_in_place(sum.data(), sum.size());
          for (std::size_t w = 0; w < n_walls; ++w) wf[w] = {sum[3 * w], sum[3 * w + 1], sum[3 * w + 2]};
        }
    }
    if constexpr (Features::gravity || Features::external_damping) {
#pragma omp parallel for schedule(static)  // (each thread's particles, as the integrator's passes split them)
      for (std::size_t i = 0; i < n; ++i) {
        if constexpr (Features::gravity) F[i] += parts.mass[i] * gravity.g;
        if constexpr (Features::external_damping) F[i] -= damping.b * parts.velocity[i];
      }
    }
    if (!diagnostics) return;
    max_overlap = domain.max(mo);  // every rank sees the same value, so the guard fires on all
    if (max_overlap > overlap_limit) {
      rheodem::detail::message_builder os;
      os << "overlap blow-up at step " << step << " (t = " << time << "): max delta/d = " << max_overlap
         << " exceeds the bound " << overlap_limit << " (reduce dt or increase kn); particle id "
         << worst_overlap_particle();
      throw instability_error(os.str());
    }
  }

public:
  /// Throw instability_error naming the step, particle(s) and quantity if anything is non-finite.
  /// Quantities are scanned in causal order (position, velocity, angular velocity, force, torque):
  /// a NaN spreads from a particle's position to its neighbours' forces and velocities within a
  /// step, so the first non-finite quantity in this order names the origin.
  [[gnu::cold]] void check_finite() const {  // (cold: a scan every guard_every steps, compiled for size)
    const auto bad = [](const vec3& v) { return !(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)); };
    const std::pair<const char*, const std::vector<vec3>*> fields[] = {
        {"position", &parts.position}, {"velocity", &parts.velocity}, {"angular velocity", &parts.omega},
        {"force", &parts.force}, {"torque", &parts.torque}};
    for (const auto& [what, a] : fields) {
      std::size_t count = 0;
      rheodem::detail::message_builder ids;
      for (std::size_t i = 0; i < a->size(); ++i)
        if (bad((*a)[i]) && ++count <= 5) ids << (count > 1 ? ", " : "") << parts.id[i];
      if (count) {
        rheodem::detail::message_builder os;
        os << "non-finite " << what << " of particle id " << ids.str() << (count > 5 ? ", ..." : "") << " ("
           << count << " particle" << (count > 1 ? "s" : "") << ") at step " << step << " (t = " << time << ")";
        throw instability_error(os.str());
      }
    }
  }

private:
  /// Every listed pair's sample empty (a reader between a rebuild and the next sampling step sees
  /// no contacts): tens of bytes per listed pair, so zeroed by all threads.
  void clear_samples() {
    const std::size_t m = nlist.size();
    samples.resize(m);
    contact::contact_sample* const out = samples.data();
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < m; ++k) out[k] = {};
  }

  [[gnu::cold]] void validate() const {  // (cold: once per initialize(), compiled for size)
    contact.validate("contact");  // a law's validate(who) need not default `who`
    for (const auto& w : walls) w.validate();
    detail::require_positive("dt", dt);
    if (domain.sum(static_cast<double>(parts.n_owned())) == 0) throw configuration_error("the system has no particles");
    detail::require_positive("neighbour skin", nlist.skin);
    if (!force_dt) {
      // The stiffest contact at the overlap bound, over every particle size (a pair of equal
      // spheres, m_eff = m/2) and every wall (m_eff = m, the wall's own parameters).
      double omega = 0, kmax = 0;
      auto consider = [&](double k, double meff) {
        const double w = std::sqrt(k / meff);
        if (w > omega) omega = w, kmax = k;
      };
      for (std::size_t i = 0; i < parts.size(); ++i) {
        const double d = 2 * parts.radius[i];
        consider(Law::max_stiffness(contact, d, overlap_limit), 0.5 * parts.mass[i]);
        for (const auto& w : walls) consider(Law::max_stiffness(w.params, d, overlap_limit), parts.mass[i]);
      }
      omega = domain.max(omega);  // every rank decides alike (kmax: this rank's stiffest)
      if (omega * dt > stability_limit()) {
        rheodem::detail::message_builder os;
        os << "in (0, " << stability_limit() / omega << "] (the " << Integrator::name
           << " stability bound omega*dt <= " << stability_limit()
           << " for the contact stiffness " << kmax << "; set force_dt to override)";
        throw domain_error("dt", dt, os.str());
      }
    }
    // particles must not start inside a wall
    for (std::size_t w = 0; w < n_walls; ++w)
      for (std::size_t i = 0; i < parts.size(); ++i)
        if (walls[w].gap(parts.position[i]) < 0) {
          rheodem::detail::message_builder os;
          os << "particle id " << parts.id[i] << " starts behind wall " << w << " (axis "
             << "xyz"[walls[w].axis] << ", position " << walls[w].position << ")";
          throw configuration_error(os.str());
        }
  }

  /// The guard fires on an overlap, so the worst listed pair is an interacting contact.
  std::uint32_t worst_overlap_particle() const {
    double best = -1;
    std::uint32_t who = 0;
    contact::for_each_contact(*this, [&](std::size_t i, std::size_t, std::size_t, const contact::geometry& g) {
      const double ov = g.delta / g.d;
      if (ov > best) { best = ov; who = parts.id[i]; }
    });
    return who;
  }

  void sort_spatially() {
    std::vector<std::uint32_t> order;
    if (!nlist.spatial_order(parts, box, order)) return;
    parts.permute(order);
    integrator.permute(order);
    if constexpr (n_walls > 0) integrate::detail::permute_array(wall_records, order);
  }

  /// The blow-up guards over ranks: each rank checks the particles it holds, and a failure on any
  /// rank is thrown on every rank, with the message of the lowest failing rank (one reduction per
  /// step), so that no rank waits in the next exchange for one that has stopped. One process:
  /// the guards as they are.
  template <class Guards>
  void guard_all_ranks(Guards&& guards) const {
    if constexpr (Domain::distributed) {
      std::string message;
      try {
        guards();
      } catch (const instability_error& e) {
        message = e.what();
      }
      const int from = domain.first_rank_with(!message.empty());
      if (from >= 0) {
        message = domain.broadcast(message, from);
        rheodem::detail::message_builder os;
        os << message << " [on MPI rank " << from << " of " << domain.ranks() << "]";
        throw instability_error(os.str());
      }
    } else {
      guards();
    }
  }

  /// Distributed with an integrator whose drift velocities are its own (Gear, leapfrog): the
  /// pairs with ghosts read the ghosts' step velocities too, so they travel with the refresh.
  static constexpr bool ghost_step_rows = Domain::distributed && Integrator::separate_step_velocity;
  /// The ghost refresh; with ghost_step_rows, step_v_/step_w_ get every particle's step
  /// velocities (owned rows from the integrator, ghost rows from their owners).
  void refresh_ghosts() {
    if constexpr (ghost_step_rows) {
      const std::size_t n = parts.n_owned();
      step_v_.resize(parts.size());
      step_w_.resize(parts.size());
      std::copy_n(integrator.step_velocity(), n, step_v_.begin());
      std::copy_n(integrator.step_omega(), n, step_w_.begin());
      domain.refresh_ghosts(parts, step_v_, step_w_);
    } else if constexpr (Domain::distributed) {
      domain.refresh_ghosts(parts);
    }
  }

  contact::force_scratch scratch_;
  std::vector<vec3> step_v_, step_w_;  // ghost_step_rows only: step velocities of owned + ghosts
  neighbor::pair_history_table<record> history_scratch_;  // rebuild()'s carry-over table
  std::vector<vec3> probe_force_, probe_torque_;  // refresh_samples()' throw-away forces
  bool initialized_ = false;
};

}  // namespace rheodem
