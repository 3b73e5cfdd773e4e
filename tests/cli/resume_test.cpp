// The examples' checkpoint/resume contract: a run to strain S resumed from the final checkpoint of
// the same run to S/2 prints the same JSON as one uninterrupted run to S (wall-clock keys aside),
// also when the checkpoint was written at the very end (nothing left to run: every key must come
// from the restored state); a checkpoint of a different scene is refused. A missing example binary
// fails the test (tests/CMakeLists.txt defines RHEODEM_NO_EXAMPLES, and these tests are not built,
// when the examples are not).
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "example_runner.hpp"

namespace {

using rheodem::testing::cli::example;
using rheodem::testing::cli::run;
using rheodem::testing::cli::without_wall_clock;

void check_resume(const std::string& program, const std::string& args, const std::string& half,
                  const std::string& full) {
  const std::string exe = example(program);
  const auto ck = std::filesystem::temp_directory_path() / (program + "_resume_test.ckpt");
  std::filesystem::remove(ck);
  const auto [s1, uninterrupted] = run(exe + " " + args + " " + full + " --json");
  REQUIRE(s1 == 0);
  const auto [s2, first_half] = run(exe + " " + args + " " + half + " --json --checkpoint " + ck.string());
  REQUIRE(s2 == 0);
  REQUIRE(std::filesystem::exists(ck));
  const auto [s3, resumed] = run(exe + " " + args + " " + full + " --json --resume " + ck.string());
  REQUIRE(s3 == 0);
  CHECK(without_wall_clock(resumed) == without_wall_clock(uninterrupted));
  CHECK(without_wall_clock(first_half) != without_wall_clock(uninterrupted));  // the test can fail
  // resumed from the checkpoint written at the end of the full run: nothing is left to run, and
  // the JSON must still be the full run's (t*, dt, the averages: all from the restored state)
  const auto [s4, full_again] = run(exe + " " + args + " " + full + " --json --checkpoint " + ck.string());
  REQUIRE(s4 == 0);
  const auto [s5, at_end] = run(exe + " " + args + " " + full + " --json --resume " + ck.string());
  REQUIRE(s5 == 0);
  CHECK(without_wall_clock(at_end) == without_wall_clock(uninterrupted));
  std::filesystem::remove(ck);
}

}  // namespace

TEST_CASE("homogeneous_shear: resume from the final checkpoint of a run to S/2 = one run to S") {
  check_resume("homogeneous_shear", "--box 6 --nu 0.58 --warmup 0.1 --sample-every 20", "--strain 0.2", "--strain 0.4");
}

TEST_CASE("homogeneous_shear: a checkpoint of another scene is refused") {
  const std::string exe = example("homogeneous_shear");
  const auto ck = std::filesystem::temp_directory_path() / "hs_mismatch_test.ckpt";
  REQUIRE(run(exe + " --box 6 --nu 0.5 --warmup 0 --strain 0.02 --json --checkpoint " + ck.string()).first == 0);
  CHECK(run(exe + " --box 6 --nu 0.55 --warmup 0 --strain 0.04 --json --resume " + ck.string()).first != 0);
  std::filesystem::remove(ck);
}

TEST_CASE("couette_slice: resume from the final checkpoint of a run to T/2 = one run to T") {
  // --series-interval 0.1: the stress-vs-time series spans the resume point as well
  check_resume("couette_slice", "--box 5 --warmup 0.2 --shear-rate 0.5 --series-interval 0.1", "--time 0.5", "--time 1.0");
}

TEST_CASE("couette_slice --closed: resume from the final checkpoint of a run to T/2 = one run to T") {
  // The closed gap (no gravity, compressed to ν0 before the shear) has its own fill and sampler
  // height: its checkpoint must carry both.
  check_resume("couette_slice", "--closed --box 5 --nu0 0.58 --warmup 0.2 --shear-rate 0.5", "--time 0.5", "--time 1.0");
}

namespace {
double json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  REQUIRE(at != std::string::npos);
  return std::stod(json.substr(at + key.size() + 3));
}
}  // namespace

// The examples' run-time choice of law and integrator (examples/integrator_dispatch.hpp) reaches
// the templates and brings the result back: every (--contact, --integrator) pair reports the
// analytic restitution and contact time. (A dispatch that returned a dangling result printed
// zeros and passed every other test.) Tolerance: at the default dt = t_c/50 and e = 0.7 the
// restitution error is ≤ 0.4 % (velocity Verlet, whose damping lags by dt/2; docs/physics.md), so
// 1 % fails for any scheme that is wrong, and the contact time's error is below 2 % for all.
TEST_CASE("binary_collision: every --contact and --integrator gives the analytic restitution") {
  const std::string exe = example("binary_collision");
  for (const std::string contact : {"linear", "hertz"})
    for (const std::string integrator : {"velocity_verlet", "leapfrog", "gear", "symplectic_euler"}) {
      INFO(contact << " " << integrator);
      const auto [status, json] = run(exe + " --contact " + contact + " --integrator " + integrator + " --e 0.7 --json");
      REQUIRE(status == 0);
      CHECK(json.find("\"integrator\":\"" + integrator + "\"") != std::string::npos);
      const double e = json_number(json, "restitution"), e0 = json_number(json, "restitution_analytic");
      CHECK(e0 == doctest::Approx(0.7).epsilon(1e-12));
      CHECK(e == doctest::Approx(e0).epsilon(0.01));
      CHECK(json_number(json, "contact_time") == doctest::Approx(json_number(json, "contact_time_analytic")).epsilon(0.02));
    }
  // --contact rolling --spin: the rolling flags act (tests/contact/new_laws_test.cpp derives the
  // value: 1 − R* μ_r J_n/(I ω0) for an elastic head-on impact at the rolling cap)
  const auto [status, json] = run(exe + " --contact rolling --e 1 --spin 3 --k-roll 2e4 --gamma-roll 0 --mu-roll 0.05 --json");
  REQUIRE(status == 0);
  CHECK(json_number(json, "spin_restitution") == doctest::Approx(1 - 0.25 * 0.05 * 1.0 / (0.1 * 3)).epsilon(1e-6));
}
