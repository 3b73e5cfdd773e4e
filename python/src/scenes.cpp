// python/src/scenes.cpp — the example scenes as functions returning the examples' JSON as dicts:
//   rheodem.binary_collision(**params)   ≡ binary_collision --json (linear and hertz laws)
//   rheodem.homogeneous_shear(**params)  ≡ homogeneous_shear --json (any protocol, no files)
// Each runs the same library calls, in the same order, as the example program does for the same
// flags, and writes the result with the same io::json_writer calls, so every number has the same
// digits (wall-clock keys aside). The result is parsed with Python's json module.
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <utility>

#include "common.hpp"
#include "rheodem/contact/spring_dashpot.hpp"
#include "rheodem/core/parallel.hpp"
#include "rheodem/integrate/all.hpp"
#include "rheodem/io/json.hpp"
#include "rheodem/io/measure_json.hpp"
#include "rheodem/measure/oscillation.hpp"
#include "rheodem/measure/sampler.hpp"
#include "rheodem/measure/time_average.hpp"
#include "rheodem/run.hpp"
#include "rheodem/scenes/binary_collision.hpp"
#include "rheodem/scenes/homogeneous_shear.hpp"
#include "rheodem/scenes/pressure_control.hpp"

namespace rheodem::python {

namespace {

using namespace pybind11::literals;

/// The --contact choices of both scenes: the frictional spring–dashpot laws.
using linear_law = contact::spring_dashpot<contact::linear_shape, true>;
using hertz_law = contact::spring_dashpot<contact::hertz_shape, true>;

/// f.template operator()<Law, Integrator>() for the named pair; ValueError for an unknown name.
template <class F>
void dispatch(const std::string& contact, const std::string& integrator, F&& f) {
  if (contact != "linear" && contact != "hertz")
    throw py::value_error("contact = '" + contact + "': must be 'linear' or 'hertz'");
  auto with_law = [&]<class Law>() {
    if (!integrate::all::visit(integrator, [&]<class I>() { f.template operator()<Law, I>(); })) {
      std::string names;
      for (const auto& n : integrate::all::names()) names += (names.empty() ? "'" : ", '") + n + "'";
      throw py::value_error("integrator = '" + integrator + "': must be one of " + names);
    }
  };
  if (contact == "hertz") with_law.template operator()<hertz_law>();
  else with_law.template operator()<linear_law>();
}

/// OpenMP thread count for a call, restored afterwards.
struct thread_scope {
  int saved = parallel::max_threads();
  explicit thread_scope(int n) { parallel::set_threads(n); }
  ~thread_scope() { parallel::set_threads(saved); }
};

// ---- binary_collision --------------------------------------------------------------------------
py::object binary_collision(const std::string& contact, const std::string& integrator, double e, double kn,
                            double dt_fraction, double vn, double vt, double mu, double d, double m) {
  scenes::binary_collision_params p;
  p.e = e;
  p.kn = kn;
  p.dt_fraction = dt_fraction;
  p.vn = vn;
  p.vt = vt;
  p.mu = mu;
  p.d = d;
  p.m = m;
  scenes::binary_collision_result r;
  dispatch(contact, integrator, [&]<class Law, class Integrator>() {
    py::gil_scoped_release nogil;
    r = scenes::binary_collision<Law, Integrator>(p);
  });
  std::ostringstream os;
  io::json_writer j(os);
  j.begin_object()
      .value("contact", contact)
      .value("integrator", integrator)
      .value("restitution", r.restitution)
      .value("restitution_analytic", r.restitution_analytic)
      .value("contact_time", r.contact_time)
      .value("contact_time_analytic", r.contact_time_analytic);
  if (p.vt > 0)
    j.value("tangential_restitution", r.tangential_restitution)
        .value("tangential_restitution_analytic", r.tangential_restitution_analytic);
  j.value("gamma_n", r.gamma_n).value("dt", r.dt).value("steps", static_cast<long long>(r.steps)).end_object();
  return parse_json(os.str());
}

// ---- homogeneous_shear -------------------------------------------------------------------------
struct shear_options {
  scenes::homogeneous_shear_params scene;
  double strain = 5, warmup = 2;
  std::uint64_t sample_every = 10;
  std::size_t slabs = 1;
  std::string contact = "linear", integrator = "velocity_verlet";
  double pressure = 0, pressure_relaxation = 1;  // > 0: pressure-controlled
  double amplitude = 0, omega = 0;               // > 0: oscillatory shear
};

/// The example's run: warm-up, then production with a sample every N steps into a time average
/// (height control at every sample under --pressure; first-harmonic response under --oscillate).
template <class Law, class Integrator>
struct shear_run {
  using sim_t = simulation<Law, boundary::lees_edwards, Integrator, features<>>;
  sim_t sim;
  measure::sampler<sim_t> sampler;
  measure::time_average averages;
  packing_report packing;
  std::uint64_t warmup_steps = 0, production_steps = 0;
  double stepping_seconds = 0;
  measure::first_harmonic response;
  const shear_options& o;

  explicit shear_run(const shear_options& opt) : o(opt) {
    if (o.omega > 0) response = measure::first_harmonic(o.amplitude, o.omega);
    scenes::setup_homogeneous_shear(sim, o.scene, &packing);
    if (o.omega > 0) sim.box.oscillate(o.amplitude, o.omega, sim.dt);
    sim.initialize();
    measure::sampler_options so;
    so.slabs = o.slabs;
    sampler = measure::sampler<sim_t>(so, sim);
    const double strain_per_step = o.scene.gdot * sim.dt;
    warmup_steps = static_cast<std::uint64_t>(std::ceil(o.warmup / strain_per_step - 1e-9));
    production_steps = static_cast<std::uint64_t>(std::ceil(o.strain / strain_per_step - 1e-9));
  }
  std::uint64_t total_steps() const noexcept { return warmup_steps + production_steps; }
  bool pressure_controlled() const noexcept { return o.pressure > 0; }
  bool oscillating() const noexcept { return o.omega > 0; }
  void control(const measure::snapshot& snap, std::uint64_t n) {
    if (!pressure_controlled()) return;
    const scenes::pressure_control pc{o.pressure, o.pressure_relaxation};
    pc.update(sim, snap.box.stress.total()(1, 1), static_cast<double>(n) * sim.dt);
  }
  void advance() {
    const std::uint64_t n = o.sample_every;
    if (sim.step < warmup_steps) {
      if (pressure_controlled()) {
        auto steer = rheodem::sample_every(n, [&](const sim_t& s) { control(sampler(s), n); });
        stepping_seconds += run(sim, warmup_steps - sim.step, steer).wall_seconds;
      } else {
        stepping_seconds += run(sim, warmup_steps - sim.step).wall_seconds;
      }
    }
    if (sim.step < total_steps()) {
      auto sample = rheodem::sample_every(n, [this, n](const sim_t& s) {
        const measure::snapshot& snap = sampler(s);
        averages.add(snap);
        if (oscillating()) response.add(s.box.clock, measure::shear_stress(snap.box.stress.total()), s.box.strain);
        control(snap, n);
      });
      stepping_seconds += run(sim, total_steps() - sim.step, sample).wall_seconds;
    }
  }
  std::string report() const {
    const double n = static_cast<double>(sim.parts.size());
    const double pss = n * static_cast<double>(total_steps()) / stepping_seconds;
    const auto& a = averages;
    std::ostringstream os;
    io::json_writer j(os);
    j.begin_object()
        .value("n_particles", sim.parts.size())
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
        .value("contact", o.contact)
        .value("integrator", o.integrator)
        .value("threads", parallel::max_threads())
        .value("dt", sim.dt)
        .value("t_star", sampler.t_star())
        .value("packing_max_overlap", packing.max_overlap);
    io::write_measurements(j, a);
    const auto nu = a.solid_fraction();
    const auto syy = a.stress(measure::part::total)[1];
    const auto I = scenes::inertial_number(o.scene.gdot, 1.0, units::unit_sphere_density, syy.value, syy.error);
    j.value("solid_fraction", nu.value).value("solid_fraction_err", nu.error);
    j.value("inertial_number", I.value).value("inertial_number_err", I.error);
    if (pressure_controlled()) j.value("pressure_target", o.pressure).value("pressure_relaxation", o.pressure_relaxation);
    if (oscillating()) {
      j.begin_object("oscillation").value("amplitude", o.amplitude).value("frequency", o.omega).end_object();
      j.value("strain_amplitude", response.strain_max);
      j.value("storage_modulus", response.storage_modulus()).value("loss_modulus", response.loss_modulus());
    }
    io::write_steady_state(j, a);
    j.value("wall_seconds", stepping_seconds).value("particle_steps_per_second", pss).end_object();
    return os.str();
  }
};

py::object homogeneous_shear(double nu, double mu, double e, double kstar, double box, double strain, double warmup,
                             std::uint64_t seed, const std::string& contact, const std::string& integrator, int threads,
                             double dt_fraction, std::uint64_t sample_every, std::size_t slabs, double pressure,
                             double pressure_relaxation, std::optional<std::pair<double, double>> oscillate) {
  shear_options o;
  o.scene.nu = nu;
  o.scene.mu = mu;
  o.scene.e = e;
  o.scene.kstar = kstar;
  o.scene.box = box;
  o.scene.dt_fraction = dt_fraction;
  o.scene.seed = seed;
  o.strain = strain;
  o.warmup = warmup;
  o.contact = contact;
  o.integrator = integrator;
  // the checks the example's command line makes beyond the library's own
  rheodem::detail::require_positive("strain", strain);
  rheodem::detail::require_non_negative("warmup", warmup);
  if (sample_every < 1) throw domain_error("sample_every", static_cast<double>(sample_every), ">= 1");
  if (slabs < 1) throw domain_error("slabs", static_cast<double>(slabs), ">= 1");
  if (threads < 1) throw domain_error("threads", threads, ">= 1");
  o.sample_every = sample_every;
  o.slabs = slabs;
  if (pressure < 0) throw domain_error("pressure", pressure, "> 0 (or 0: no pressure control)");
  o.pressure = pressure;
  rheodem::detail::require_positive("pressure_relaxation", pressure_relaxation);
  o.pressure_relaxation = pressure_relaxation;
  if (oscillate) {
    rheodem::detail::require_open("oscillation amplitude", oscillate->first, 0.0, 1e6);
    rheodem::detail::require_open("oscillation frequency", oscillate->second, 0.0, 1e9);
    if (pressure > 0) throw configuration_error("oscillate and pressure: choose one protocol");
    o.amplitude = oscillate->first;
    o.omega = oscillate->second;
  }
  std::string text;
  dispatch(o.contact, o.integrator, [&]<class Law, class Integrator>() {
    py::gil_scoped_release nogil;
    const thread_scope ts(threads);
    shear_run<Law, Integrator> r(o);
    r.advance();
    text = r.report();
  });
  return parse_json(text);
}

}  // namespace

void init_scenes(py::module_& m) {
  const scenes::binary_collision_params bc{};
  m.def("binary_collision", &binary_collision, "contact"_a = "linear", "integrator"_a = "velocity_verlet",
        "e"_a = bc.e, "kn"_a = bc.kn, "dt_fraction"_a = bc.dt_fraction, "vn"_a = bc.vn, "vt"_a = bc.vt, "mu"_a = bc.mu,
        "d"_a = bc.d, "m"_a = bc.m,
        "A head-on (vt = 0) or oblique collision of two equal spheres; the dict of `binary_collision --json` "
        "for the same flags (contact 'linear' or 'hertz'; integrator 'velocity_verlet', 'leapfrog', 'gear', "
        "'symplectic_euler').");
  m.def("homogeneous_shear", &homogeneous_shear, "nu"_a = 0.6, "mu"_a = 0.5, "e"_a = 0.7, "kstar"_a = 1e5, "box"_a = 14.0,
        "strain"_a = 5.0, "warmup"_a = 2.0, "seed"_a = 1, "contact"_a = "linear", "integrator"_a = "velocity_verlet",
        "threads"_a = 1, "dt_fraction"_a = 50.0, "sample_every"_a = 10, "slabs"_a = 1, "pressure"_a = 0.0,
        "pressure_relaxation"_a = 1.0, "oscillate"_a = py::none(),
        "The Lees-Edwards homogeneous-shear scene; the dict of `homogeneous_shear --json` for the same flags "
        "(oscillate=(amplitude, frequency) for --oscillate A:W; pressure=P for --pressure P).");
}

}  // namespace rheodem::python
