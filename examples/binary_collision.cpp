// binary_collision — a head-on or oblique collision of two equal spheres, with any of the
// library's contact laws:
//   binary_collision --contact linear|hertz|hertz-mindlin|jkr|rolling --e E --kn K --dt-fraction N
//                    --integrator NAME [--vn V] [--vt V --mu MU] [law flags] [--json]
// Prints restitution, restitution_analytic, contact_time, contact_time_analytic, steps, and with
// --vt > 0 tangential_restitution (β_t = −v_t'·t̂/|v_t| of the contact points: +1 for an elastic
// contact that stays stuck, −1 for a frictionless one) and, for the linear law,
// tangential_restitution_analytic (Walton's stuck/sliding estimate, scenes/binary_collision.hpp);
// with --contact jkr, pull_off_force (the largest tensile force) and pull_off_force_analytic
// ((3/2) π w R*); with --spin W (initial spins ±W about z: a relative rolling without sliding),
// spin_restitution, the relative spin after over before (changed only by a rolling resistance).
// Law flags: linear, hertz, rolling: --kn (k_t = 2/7 k_n, γ_n from --e); rolling adds --k-roll,
// --gamma-roll, --mu-roll; hertz-mindlin: --youngs E, --poisson NU (γ from --e, Tsuji's form);
// jkr: --youngs E, --poisson NU, --adhesion W (work of adhesion), --gamma-n G (normal damping
// rate; --e is not used: e follows from the damping and the adhesion).
#include <iostream>

#include "cli.hpp"
#include "mpi_support.hpp"
#include "integrator_dispatch.hpp"
#include "rheodem/scenes/binary_collision_run.hpp"

int main(int argc, char** argv) {
  if (!examples_mpi::run_on_rank_zero_only(argc, argv)) return 0;  // under mpirun: one run, one report
  using namespace rheodem;
  cli::parser args(argc, argv,
                   "usage: binary_collision [--contact linear|hertz|hertz-mindlin|jkr|rolling] [--e E in (0,1]] "
                   "[--kn K > 0] [--dt-fraction N >= 2] [--integrator velocity_verlet|leapfrog|gear|symplectic_euler] "
                   "[--vn V > 0, 1] [--vt V >= 0, 0] [--mu MU >= 0, 0.5] [--d D > 0] [--m M > 0] "
                   "[--youngs E > 0, 2e6] [--poisson NU in [-1,0.5), 0.3] [--adhesion W >= 0, 0] [--gamma-n G >= 0, 0] "
                   "[--k-roll K >= 0, 0.1 kn] [--gamma-roll G >= 0, 0] [--mu-roll M >= 0, 0.05] [--spin W, 0] [--json]\n"
                   "Two equal spheres meet with normal approach speed vn and tangential contact-point speed vt.\n"
                   "Reports the normal restitution and contact time against (A.9)-(A.10) / Hertz, and with\n"
                   "--vt > 0 the tangential restitution beta_t = -v_t'.t/|v_t| (+1: elastic and stuck,\n"
                   "-1: frictionless). linear, hertz, rolling: k_t = 2/7 k_n, gamma_t = 0. hertz-mindlin:\n"
                   "Hertz-Mindlin from Young's modulus and Poisson's ratio (identical materials), damping from e.\n"
                   "jkr: JKR adhesion with work of adhesion W; reports the pull-off force against (3/2) pi W R*.\n"
                   "--spin W: the spheres start spinning at +W and -W about z (rolling on each other without\n"
                   "sliding); reports spin_restitution, the relative spin after over before (rolling: cos(w_r t_c)\n"
                   "with w_r^2 = 2 R*^2 k_roll / I while the rolling spring holds).");
  args.flag("--contact").flag("--e").flag("--kn").flag("--dt-fraction").flag("--integrator")
      .flag("--vn").flag("--vt").flag("--mu").flag("--d").flag("--m").flag("--youngs").flag("--poisson")
      .flag("--adhesion").flag("--gamma-n").flag("--k-roll").flag("--gamma-roll").flag("--mu-roll").flag("--spin").option("--json");
  args.parse();
  const auto contact = args.get_string("--contact", "linear", {"linear", "hertz", "hertz-mindlin", "jkr", "rolling"});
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
  p.spin = args.get_double("--spin", 0.0, -1e9, 1e9);
  scenes::collision_law law;
  law.name = contact;
  law.youngs = args.get_double("--youngs", 2e6, 0.0, 1e18, true, false);
  law.poisson = args.get_double("--poisson", 0.3, -1.0, 0.5, false, true);
  law.adhesion = args.get_double("--adhesion", 0.0, 0.0, 1e12);
  law.gamma_n = args.get_double("--gamma-n", 0.0, 0.0, 1e12);
  law.k_roll = args.get_double("--k-roll", 0.1 * p.kn, 0.0, 1e18);
  law.gamma_roll = args.get_double("--gamma-roll", 0.0, 0.0, 1e12);
  law.mu_roll = args.get_double("--mu-roll", 0.05, 0.0, 1e3);
  try {
    const scenes::binary_collision_result r = scenes::run_binary_collision(p, law, integrator);
    if (args.has("--json")) {
      io::json_writer j(std::cout);
      scenes::write_json(j, p, law, integrator, r);
    } else {
      std::cout << "restitution " << r.restitution << " (analytic " << r.restitution_analytic << ")\n"
                << "contact time " << r.contact_time << " (analytic " << r.contact_time_analytic << ")\n"
                << "steps " << r.steps << '\n';
      if (p.vt > 0)
        std::cout << "tangential restitution " << r.tangential_restitution << " (analytic "
                  << r.tangential_restitution_analytic << ")\n";
      if (contact == "jkr")
        std::cout << "pull-off force " << r.pull_off_force << " (analytic " << r.pull_off_force_analytic << ")\n";
      if (p.spin != 0) std::cout << "spin restitution " << r.spin_restitution << '\n';
    }
  } catch (const rheodem::error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }
}
