// closure_table — evaluate one constitutive closure in homogeneous simple shear, or
// sweep every closure over shear rates at fixed ν and write a CSV.
//
//   closure_table --model default|rop-kt|rop-fsm|ktgf|fsm|losert|mu-i|jop-kt|chialvo --nu NU --e E --mu MU
//                 --gdot G [--op RHO|closure] [--pressure P] [--kstar K] [--alpha-visc A]
//                 [--convention consistent|gdot2] [--restitution-exponent B] [--restitution-mu-ref M]
//                 [--phi-c-slope S] [--restitution-distance-exponent C]
//                 [--restitution-friction-shift A] [--restitution-friction-decay F] [--json]
//   closure_table --sweep GMIN:GMAX:N --csv FILE --nu NU [...]
//
// Reduced shear units d = m = 1 (ρ_s = 6/π). KT-based models use the PTE steady temperature, or
// the one given with --temperature (e.g. the DEM's). The ROP models take the order parameter from
// --op RHO (e.g. the DEM's), or with --op closure from the global closure ρ(ν, μ_p, k*, e)
// (closure/order_parameter_closure.hpp) at --kstar: no DEM input.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "mpi_support.hpp"
#include "rheodem/closure/closure.hpp"
#include "rheodem/io/json.hpp"

namespace rc = rheodem::closure;

namespace {
/// --model default: the closure with the smallest error on the held-out DEM states
/// (docs/validation.md §9: Chialvo–Sun–Sundaresan with the constants and the restitution factor
/// calibrated on the training states; medians 11 % in τ and 14 % in p, short of the 7 % goal).
constexpr const char* default_model = "chialvo";
const char* usage =
    "usage: closure_table --model default|rop-kt|rop-fsm|ktgf|fsm|losert|mu-i|jop-kt|chialvo --nu NU --e E --mu MU "
    "--gdot G [--op RHO|closure] [--temperature T] [--pressure P] [--kstar K] [--alpha-visc A] [--convention consistent|gdot2]\n"
    "       [--restitution-exponent B] [--restitution-mu-ref M] [--phi-c-slope S]\n"
    "       [--restitution-distance-exponent C] [--restitution-friction-shift A]\n"
    "       [--restitution-friction-decay F] [--json]\n"
    "       closure_table --sweep GMIN:GMAX:N --csv FILE --nu NU [--e E --mu MU --op RHO --pressure P --kstar K]\n"
    "  --model default  the closure that predicts best the DEM states no fit saw (now chialvo: needs\n"
    "                   --nu, --mu, --kstar; docs/validation.md section 9)\n"
    "  --nu NU          solid volume fraction, (0, 0.65)\n"
    "  --e E            restitution coefficient, (0, 1) (default 0.7)\n"
    "  --mu MU          particle friction coefficient mu_p, [0, 10] (default 0.5; used by chialvo)\n"
    "  --gdot G         shear rate, > 0 (default 1)\n"
    "  --op RHO         order parameter for rop-kt / rop-fsm, [0, 1] (default 0)\n"
    "  --op closure     the order parameter of the global closure rho(nu, mu_p, k*, e) at --mu, --kstar, --e\n"
    "                   (closure/order_parameter_closure.hpp; docs/validation.md section 9): no DEM input\n"
    "  --temperature T  granular temperature for ktgf / rop-kt / jop-kt, >= 0 (e.g. from DEM);\n"
    "                   default: the PTE steady state of homogeneous shear\n"
    "  --pressure P     pressure for mu-i (Jop-DEM), > 0 (required for mu-i)\n"
    "  --kstar K        k* = k_n/(rho_s d^3 gdot^2) at --gdot, for chialvo (default 1e5); the sweep keeps k_n fixed\n"
    "  --alpha-visc A   KTGF viscosity factor (2+A)/3, > -2 (default 1.3, thesis; MFIX 1.6; Lun 1)\n"
    "  --convention C   strain-rate invariant of the PTE: consistent (D:D) or gdot2 (thesis Table 4.1)\n"
    "  --restitution-exponent B, --restitution-mu-ref M   chialvo's restitution factor\n"
    "                   ((1-e_eff)/(1-e_ref))^(-B (D/0.15)^C exp(-mu_p/M)), D = phi_c - nu; default the\n"
    "                   calibrated B = 1.141 and M = 0 (no fade); B = 0: off\n"
    "  --restitution-friction-shift A, --restitution-friction-decay F   its effective restitution\n"
    "                   e_eff = e - A mu_p exp(-F mu_p) (default 1.5, 3; A = 0: e_eff = e)\n"
    "  --restitution-distance-exponent C   its distance weight (default the calibrated 1.012; 0: one B)\n"
    "  --phi-c-slope S  chialvo's jamming point phi_c(mu_p) + S (e - e_ref), e_ref = 0.7 (default the calibrated\n"
    "                   0.002957; 0: off; fit_closures --model chialvo --a-qs law --exponents --joint fits\n"
    "                   S, B, C with every other constant)\n"
    "  --sweep A:B:N    N log-spaced shear rates from A to B; every model's tau and p to --csv FILE\n"
    "  --json           print one JSON object on stdout";

struct result {
  Eigen::Matrix3d stress;
  double temperature;  // NaN where the model has no temperature
};

struct inputs {
  rc::flow_state state;
  rc::pte::options pte;
  double pressure = NAN;  // for mu-i
  double kn = 0;          // for chialvo
  rc::chialvo::params chialvo;
  double temperature = NAN;  // --temperature: T supplied (e.g. from DEM) instead of the PTE's
  bool op_closure = false;   // --op closure: state.op from op_closure::order_parameter at k* = kn/(ρ_s γ̇²)
};

/// --op closure: the order parameter of the global closure at the state's ν, μ_p, e and k*.
void set_op_from_closure(inputs& in) {
  if (!in.op_closure) return;
  const double g = rc::shear_rate_magnitude(in.state.grad_u);
  in.state.op = rc::op_closure::order_parameter(in.state.nu, in.state.mu_p, in.kn / (in.state.rho_s * g * g), in.state.e);
}

/// The state with the temperature the KT-based models use: the supplied one, else the PTE steady T.
rc::flow_state kt_state(const inputs& in) {
  if (std::isfinite(in.temperature)) {
    rc::flow_state st = in.state;
    st.T = in.temperature;
    return st;
  }
  return rc::pte::with_steady_temperature(in.state, in.pte);
}

result evaluate(const std::string& model, const inputs& in) {
  const rc::flow_state& s = in.state;
  if (model == "ktgf") {
    const rc::flow_state st = kt_state(in);
    return {rc::ktgf::stress(st, in.pte.kt), st.T};
  }
  if (model == "rop-kt") {
    const auto c = rc::rop::rop_kt(kt_state(in), in.pte.kt);
    return {c.total, c.T};
  }
  if (model == "rop-fsm") return {rc::rop::rop_fsm(s).total, NAN};
  if (model == "fsm") return {rc::fsm::stress(s), NAN};
  if (model == "losert") return {rc::losert::stress(s), NAN};
  if (model == "mu-i") return {rc::mu_i::evaluate(s, in.pressure).stress, NAN};
  if (model == "jop-kt") {
    const rc::flow_state st = kt_state(in);
    return {rc::mu_i::evaluate(st, rc::ktgf::pressure(st, in.pte.kt)).stress, st.T};
  }
  return {rc::chialvo::evaluate(s, in.kn, in.chialvo).stress, NAN};  // "chialvo"
}

void write_json(const std::string& model, const inputs& in, const result& r, bool asked_default = false) {
  rheodem::io::json_writer w(std::cout);
  w.begin_object();
  w.value("model", model);
  if (asked_default) w.value("default", true);
  w.value("nu", in.state.nu).value("e", in.state.e).value("mu", in.state.mu_p);
  w.value("gdot", rc::shear_rate_magnitude(in.state.grad_u)).value("op", in.state.op);
  if (in.op_closure) w.value("op_source", "closure");
  w.value("convention", in.pte.invariant == rc::pte::strain_invariant::consistent ? "consistent" : "gdot2");
  w.value("alpha_visc", in.pte.kt.alpha_visc);
  // + 0.0: a zero component is written as 0, not -0 (as the --sweep CSV does)
  const auto z = [](double v) { return v + 0.0; };
  w.begin_object("stress");
  w.value("xx", z(r.stress(0, 0))).value("yy", z(r.stress(1, 1))).value("zz", z(r.stress(2, 2)));
  w.value("xy", z(r.stress(0, 1))).value("xz", z(r.stress(0, 2))).value("yz", z(r.stress(1, 2)));
  w.end_object();
  w.value("shear_stress", z(rc::shear_stress(r.stress)));
  w.value("pressure", z(rc::mean_stress(r.stress)));
  if (std::isfinite(r.temperature)) w.value("temperature", r.temperature); else w.null("temperature");
  w.end_object();
}

struct cli_sweep_spec {
  double gmin, gmax;
  long n;
};

int run_sweep(const cli_sweep_spec& spec, inputs in, const std::string& csv) {
  const std::vector<std::string> models = {"ktgf", "rop-kt", "rop-fsm", "fsm", "losert", "mu-i", "jop-kt", "chialvo"};
  std::ofstream out(csv);
  if (!out) {
    std::cerr << "error: cannot write --csv " << csv << '\n';
    return 2;
  }
  out.precision(10);
  out << "gdot";
  for (const auto& m : models) out << ',' << m << "_tau," << m << "_p";
  out << '\n';
  std::vector<bool> reported(models.size(), false);
  for (long k = 0; k < spec.n; ++k) {
    const double f = spec.n > 1 ? static_cast<double>(k) / static_cast<double>(spec.n - 1) : 0.0;
    const double gd = spec.gmin * std::pow(spec.gmax / spec.gmin, f);
    in.state.grad_u = rc::simple_shear(gd);
    set_op_from_closure(in);  // k* changes with the shear rate at fixed k_n
    out << gd;
    for (std::size_t m = 0; m < models.size(); ++m) {
      try {
        if (models[m] == "mu-i" && !std::isfinite(in.pressure)) throw rheodem::domain_error("--pressure", NAN, "given for mu-i");
        const result r = evaluate(models[m], in);
        out << ',' << rc::shear_stress(r.stress) + 0.0 << ',' << rc::mean_stress(r.stress) + 0.0;  // + 0.0: no "-0"
      } catch (const rheodem::error& e) {
        out << ",,";
        if (!reported[m]) std::cerr << "note: " << models[m] << " left empty: " << e.what() << '\n';
        reported[m] = true;
      }
    }
    out << '\n';
  }
  std::cerr << "wrote " << spec.n << " rows to " << csv << '\n';
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  if (!examples_mpi::run_on_rank_zero_only(argc, argv)) return 0;  // under mpirun: one run, one report
  rheodem::cli::parser cli(argc, argv, usage);
  cli.flag("--model").flag("--nu").flag("--e").flag("--mu").flag("--gdot").flag("--op").flag("--pressure");
  cli.flag("--kstar").flag("--alpha-visc").flag("--convention").flag("--sweep").flag("--csv").flag("--temperature");
  cli.flag("--restitution-exponent").flag("--restitution-mu-ref").flag("--phi-c-slope").flag("--restitution-distance-exponent");
  cli.flag("--restitution-friction-shift").flag("--restitution-friction-decay");
  cli.option("--json");
  cli.parse();

  inputs in;
  if (!cli.has("--nu")) cli.fail("--nu is required: must be in (0, 0.65)");
  in.state.nu = cli.get_double("--nu", 0.5, 0.0, 0.65, true, true);
  in.state.e = cli.get_double("--e", 0.7, 0.0, 1.0, true, true);
  in.state.mu_p = cli.get_double("--mu", 0.5, 0.0, 10.0);
  const double gdot = cli.get_double("--gdot", 1.0, 0.0, 1e12, true, false);
  in.state.grad_u = rc::simple_shear(gdot);
  in.op_closure = cli.get_string("--op", "") == "closure";
  in.state.op = in.op_closure ? 0.0 : cli.get_double("--op", 0.0, 0.0, 1.0);
  in.pressure = cli.has("--pressure") ? cli.get_double("--pressure", 1.0, 0.0, 1e300, true, false) : NAN;
  in.temperature = cli.has("--temperature") ? cli.get_double("--temperature", 1.0, 0.0, 1e300) : NAN;
  const double kstar = cli.get_double("--kstar", 1e5, 0.0, 1e300, true, false);
  in.kn = kstar * in.state.rho_s * gdot * gdot;  // d = 1
  in.pte.kt.alpha_visc = cli.get_double("--alpha-visc", 1.3, -2.0, 1e6, true, false);
  // chialvo's restitution dependence (closure/chialvo_sundaresan.hpp); defaults: the library's
  in.chialvo.restitution_exponent = cli.get_double("--restitution-exponent", in.chialvo.restitution_exponent, -10.0, 10.0);
  in.chialvo.restitution_mu_ref = cli.get_double("--restitution-mu-ref", in.chialvo.restitution_mu_ref, 0.0, 1e6);  // 0: no fade
  in.chialvo.restitution_friction_shift =
      cli.get_double("--restitution-friction-shift", in.chialvo.restitution_friction_shift, 0.0, 10.0);
  in.chialvo.restitution_friction_decay =
      cli.get_double("--restitution-friction-decay", in.chialvo.restitution_friction_decay, 0.0, 100.0);
  in.chialvo.phi_c_restitution_slope = cli.get_double("--phi-c-slope", in.chialvo.phi_c_restitution_slope, -1.0, 1.0);
  in.chialvo.restitution_distance_exponent =
      cli.get_double("--restitution-distance-exponent", in.chialvo.restitution_distance_exponent, -10.0, 10.0);
  try {
    set_op_from_closure(in);
  } catch (const rheodem::error& e) {
    cli.fail(std::string("--op closure: ") + e.what());
  }
  in.pte.invariant = cli.get_string("--convention", "consistent", {"consistent", "gdot2"}) == "gdot2"
                         ? rc::pte::strain_invariant::gdot_squared
                         : rc::pte::strain_invariant::consistent;

  if (cli.has("--sweep")) {
    if (!cli.has("--csv")) cli.fail("--sweep needs --csv FILE");
    const std::string spec = cli.get_string("--sweep", "");
    cli_sweep_spec sw{};
    char c1 = 0, c2 = 0;
    std::istringstream is(spec);
    if (!(is >> sw.gmin >> c1 >> sw.gmax >> c2 >> sw.n) || c1 != ':' || c2 != ':' || !(is >> std::ws).eof() ||
        !(sw.gmin > 0) || !(sw.gmax >= sw.gmin) || sw.n < 1 || sw.n > 1000000) {
      cli.fail("--sweep = '" + spec + "': must be GMIN:GMAX:N with 0 < GMIN <= GMAX and N in [1, 1000000]");
    }
    return run_sweep(sw, in, cli.get_string("--csv", ""));
  }

  if (!cli.has("--model"))
    cli.fail("--model is required: must be one of default|rop-kt|rop-fsm|ktgf|fsm|losert|mu-i|jop-kt|chialvo");
  const std::string asked =
      cli.get_string("--model", "", {"default", "rop-kt", "rop-fsm", "ktgf", "fsm", "losert", "mu-i", "jop-kt", "chialvo"});
  // default: the closure that predicts best the DEM states no fit saw (docs/validation.md §9)
  const std::string model = asked == "default" ? std::string(default_model) : asked;
  if (model == "mu-i" && !std::isfinite(in.pressure)) cli.fail("--pressure is required for --model mu-i: must be > 0");
  try {
    const result r = evaluate(model, in);
    if (cli.has("--json")) {
      write_json(model, in, r, asked == "default");
    } else {
      std::printf("model %s  nu %g  e %g  gdot %g\n", model.c_str(), in.state.nu, in.state.e, gdot);
      std::printf("shear_stress %.10g\npressure %.10g\n", rc::shear_stress(r.stress), rc::mean_stress(r.stress));
      if (in.op_closure) std::printf("op %.10g (closure)\n", in.state.op);
      if (std::isfinite(r.temperature)) std::printf("temperature %.10g\n", r.temperature);
      if (in.pte.invariant == rc::pte::strain_invariant::gdot_squared)
        std::printf("note: gdot2 convention (thesis Table 4.1): production doubled relative to D:D\n");
    }
  } catch (const rheodem::error& e) {
    const std::string u(usage);
    std::cerr << "error: " << e.what() << '\n' << u.substr(0, u.find('\n')) << '\n';
    return 2;
  }
  return 0;
}
