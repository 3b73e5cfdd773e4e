// The code of docs/closures_api.md, compiled and checked here so the docs cannot drift.
#include <doctest/doctest.h>

#include "rheodem/closure/closure.hpp"

TEST_CASE("docs/closures_api.md snippet") {
  // --- snippet begin ---
  namespace rc = rheodem::closure;
  rc::flow_state s;                     // d = m = 1, rho_s = 6/pi (shear units)
  s.nu = 0.62;
  s.e = 0.7;
  s.op = 0.5;                           // order parameter rho from DEM
  s.grad_u = rc::simple_shear(1.0);     // L_xy = gdot

  const rc::flow_state st = rc::pte::with_steady_temperature(s);      // Lun PTE steady T
  const Eigen::Matrix3d fluid = rc::ktgf::stress(st);                  // sigma^f, compression-positive
  const Eigen::Matrix3d total = rc::rop::total_from_fluid(fluid, s.op);  // ROP-KT
  const double tau = rc::shear_stress(total);                          // -sigma_xy
  const double p = rc::mean_stress(total);                             // tr sigma / 3
  // --- snippet end ---
  CHECK(tau == doctest::Approx(80.359).epsilon(1e-5));  // scripts/closure_reference_values.py (ROP-KT, ρ = 0.5)
  CHECK(p == doctest::Approx(127.65).epsilon(1e-4));
}
