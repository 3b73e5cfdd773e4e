// binary_collision — a head-on or oblique collision of two equal spheres:
//   binary_collision --contact linear|hertz --e E --kn K --dt-fraction N --integrator NAME [--vn V]
//                    [--vt V --mu MU] [--json]
// Prints restitution, restitution_analytic, contact_time, contact_time_analytic, steps, and with
// --vt > 0 tangential_restitution (β_t = −v_t'·t̂/|v_t| of the contact points: +1 for an elastic
// contact that stays stuck, −1 for a frictionless one) and, for the linear law,
// tangential_restitution_analytic (Walton's stuck/sliding estimate, scenes/binary_collision.hpp).
#include <iostream>

#include "cli.hpp"
#include "integrator_dispatch.hpp"
#include "rheodem/io/json.hpp"
#include "rheodem/scenes/binary_collision.hpp"

int main(int argc, char** argv) {
  using namespace rheodem;
  cli::parser args(argc, argv,
                   "usage: binary_collision [--contact linear|hertz] [--e E in (0,1]] [--kn K > 0] "
                   "[--dt-fraction N >= 2] [--integrator velocity_verlet|leapfrog|gear|symplectic_euler] "
                   "[--vn V > 0, 1] [--vt V >= 0, 0] [--mu MU >= 0, 0.5] [--d D > 0] [--m M > 0] [--json]\n"
                   "Two equal spheres meet with normal approach speed vn and tangential contact-point speed vt.\n"
                   "Reports the normal restitution and contact time against (A.9)-(A.10) / Hertz, and with\n"
                   "--vt > 0 the tangential restitution beta_t = -v_t'.t/|v_t| (+1: elastic and stuck,\n"
                   "-1: frictionless), k_t = 2/7 k_n, gamma_t = 0.");
  args.flag("--contact").flag("--e").flag("--kn").flag("--dt-fraction").flag("--integrator")
      .flag("--vn").flag("--vt").flag("--mu").flag("--d").flag("--m").option("--json");
  args.parse();
  const auto contact = args.get_string("--contact", "linear", cli::contact_names);
  const auto integrator = args.get_string("--integrator", "velocity_verlet", cli::integrator_names);
  scenes::binary_collision_params p;
  p.e = args.get_double("--e", 0.7, 0.0, 1.0, true, false);
  p.kn = args.get_double("--kn", 2e5, 0.0, 1e15, true, false);
  p.dt_fraction = args.get_double("--dt-fraction", 50, 2.0, 1e7);
  p.vn = args.get_double("--vn", 1.0, 0.0, 1e6, true, false);
  p.vt = args.get_double("--vt", 0.0, 0.0, 1e6);
  p.mu = args.get_double("--mu", 0.5, 0.0, 1e3);
  p.d = args.get_double("--d", 1.0, 0.0, 1e6, true, false);
  p.m = args.get_double("--m", 1.0, 0.0, 1e12, true, false);
  try {
    const auto r = cli::dispatch(contact, integrator, [&]<class Law, class Integrator>() {
      return scenes::binary_collision<Law, Integrator>(p);
    });
    if (args.has("--json")) {
      io::json_writer j(std::cout);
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
    } else {
      std::cout << "restitution " << r.restitution << " (analytic " << r.restitution_analytic << ")\n"
                << "contact time " << r.contact_time << " (analytic " << r.contact_time_analytic << ")\n"
                << "steps " << r.steps << '\n';
      if (p.vt > 0)
        std::cout << "tangential restitution " << r.tangential_restitution << " (analytic "
                  << r.tangential_restitution_analytic << ")\n";
    }
  } catch (const rheodem::error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }
}
