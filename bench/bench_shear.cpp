// bench/bench_shear.cpp — run the homogeneous-shear scene and report its speed (particle-steps
// per second), its mean stress, and optionally a bitwise checksum of the final state or the
// initial configuration as a LAMMPS data file (for scripts/compare_lammps.sh).
//
//   bench_shear --box 14 --steps 5000 --threads 1
//   bench_shear --box 14 --lammps-data /tmp/shear.data --steps 20000 --sample-every 100
//   bench_shear --box 7 --steps 3000 --checksum          (before/after an optimisation)
//
// Timing covers the stepping loop only (packing, initialize() and file output excluded), as
// LAMMPS' "Loop time" does.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "cli.hpp"
#include "integrator_dispatch.hpp"

using namespace rheodem;

// Count heap allocations (global operator new replaced in this program only): the stepping loop
// must allocate only in neighbour rebuilds, never per step.
static std::atomic<long long> g_allocations{0};
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"  // malloc'd by the operator new above
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

struct options {
  scenes::homogeneous_shear_params scene;
  int tile = 1;
  long long steps = 2000, warmup = 0, sample_every = 0, discard = 0;
  int threads = 1;
  bool checksum = false, age = true;
  std::string law = "linear", integrator = "velocity_verlet", lammps_data, stress_out;
};

/// LAMMPS data file, atom_style sphere: id type diameter density x y z, then velocities
/// (lab frame, streaming profile γ̇ (y − y_lo) so that LAMMPS' temp/deform, which takes the
/// bottom of the box as the zero of the streaming velocity, sees our peculiar velocities).
///
/// Written where the timed loop starts (after --warmup), so that both codes time the same state:
/// positions wrapped into the box (the Lees–Edwards x-shift applied to those that crossed y, so
/// that LAMMPS' read_data remaps only along x, which changes no velocity) and the offset as the
/// triclinic tilt xy, folded into [−L_x/2, L_x/2) as LAMMPS requires (the same image lattice).
/// The contact history is not carried (LAMMPS starts its tangential springs at zero).
template <class Sys>
void write_lammps_data(const Sys& s, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw io_error("cannot write " + path);
  const vec3 lo = s.box.lo, hi = s.box.hi;
  const double Lx = hi.x - lo.x;
  const double xy = s.box.offset - Lx * std::floor(s.box.offset / Lx + 0.5);
  std::vector<vec3> x = s.parts.position, v = s.parts.velocity;
  for (std::size_t i = 0; i < x.size(); ++i) s.box.wrap(x[i], v[i]);
  f << std::setprecision(17);
  f << "rheodem homogeneous shear, " << s.parts.size() << " particles\n\n"
    << s.parts.size() << " atoms\n1 atom types\n\n"
    << lo.x << ' ' << hi.x << " xlo xhi\n" << lo.y << ' ' << hi.y << " ylo yhi\n"
    << lo.z << ' ' << hi.z << " zlo zhi\n" << xy << " 0 0 xy xz yz\n\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < s.parts.size(); ++i) {
    const double a = s.parts.radius[i];
    const double rho = s.parts.mass[i] / (4.0 / 3.0 * std::numbers::pi * a * a * a);
    f << s.parts.id[i] + 1 << " 1 " << 2 * a << ' ' << rho << ' ' << x[i].x << ' ' << x[i].y << ' ' << x[i].z << " 0 0 0\n";
  }
  f << "\nVelocities\n\n";
  for (std::size_t i = 0; i < s.parts.size(); ++i) {
    const vec3 lab = v[i] + vec3{s.box.gdot * (x[i].y - lo.y), 0, 0};
    const vec3 w = s.parts.omega[i];
    f << s.parts.id[i] + 1 << ' ' << lab.x << ' ' << lab.y << ' ' << lab.z << ' ' << w.x << ' ' << w.y << ' ' << w.z << '\n';
  }
}

template <class Law, class Integrator, bool Age>
int run(const options& o) {
  // timing on: five clock reads per step (< 0.1 % here) for the per-pass breakdown
  using sys_t = simulation<Law, boundary::lees_edwards, Integrator, features<scene_features{.track_age = Age, .timing = true}>>;
  sys_t s;
  bench::setup_shear(s, o.scene, o.tile);
  s.initialize();
  for (long long k = 0; k < o.warmup; ++k) s.advance();
  if (!o.lammps_data.empty()) write_lammps_data(s, o.lammps_data);
  s.timers.clear();
  double sampling_s = 0;  // the stress measurement of the sampling steps (LAMMPS' thermo output)
  std::ofstream stress_file;
  if (!o.stress_out.empty()) stress_file.open(o.stress_out);
  mat3 sum;
  long long nsamples = 0;
  const std::size_t builds0 = s.nlist.builds;
  const long long allocs0 = g_allocations.load();
  const double t0 = bench::now(), c0 = double(std::clock()) / CLOCKS_PER_SEC;
  long long allocating_steps = 0;  // steps without a rebuild that allocated nonetheless
  for (long long k = 1; k <= o.steps; ++k) {
    const long long a_before = g_allocations.load();
    const std::size_t b_before = s.nlist.builds;
    struct after_step {  // counted at the end of the iteration, whichever branch ran
      long long& bad; long long a; std::size_t b; const sys_t& sys;
      ~after_step() { if (sys.nlist.builds == b && g_allocations.load() != a) ++bad; }
    } check{allocating_steps, a_before, b_before, s};
    if (o.sample_every > 0 && k % o.sample_every == 0) {
      s.template advance<true>();
      const double ts = bench::now();
      const mat3 t = bench::mean_stress(s);
      sampling_s += bench::now() - ts;
      if (stress_file) stress_file << s.step << ' ' << t(0, 0) << ' ' << t(1, 1) << ' ' << t(2, 2) << ' ' << t(0, 1) << '\n';
      if (k > o.discard) { sum += t; ++nsamples; }
    } else {
      s.advance();
    }
  }
  const double wall = bench::now() - t0, cpu = double(std::clock()) / CLOCKS_PER_SEC - c0;
  const long long allocs = g_allocations.load() - allocs0;
  const double ps = double(s.parts.size()) * double(o.steps) / wall;
  std::printf("{\"n\": %zu, \"steps\": %lld, \"threads\": %d, \"law\": \"%s\", \"integrator\": \"%s\", "
              "\"track_age\": %s, \"dt\": %.17g, \"kn\": %.17g, \"kt\": %.17g, \"gamma_n\": %.17g, "
              "\"gamma_t\": %.17g, \"mu\": %.17g, \"box\": [%.17g, %.17g, %.17g], \"skin\": %.17g, \"wall_s\": %.6g, \"particle_steps_per_s\": %.6g, \"cpu_s\": %.6g, "
              "\"rss_bytes_per_particle\": %.1f, "
              "\"rebuilds\": %zu, \"contacts_listed\": %zu, \"state_bytes_per_particle\": %.1f",
              s.parts.size(), o.steps, o.threads, o.law.c_str(), Integrator::name, Age ? "true" : "false",
              s.dt, s.contact.kn, s.contact.kt, s.contact.gamma_n, s.contact.gamma_t, s.contact.mu,
              s.box.length().x, s.box.length().y, s.box.length().z, s.nlist.skin, wall, ps, cpu,
              double(bench::rss_bytes()) / s.parts.size(), s.nlist.builds - builds0, s.nlist.size(),
              double(bench::state_bytes(s)) / s.parts.size());
  std::printf(", \"allocations_in_loop\": %lld, \"allocating_steps_without_rebuild\": %lld", allocs, allocating_steps);
  std::printf(", \"force_kernel\": \"%s\"", contact::batched_kernel_name());
  const auto& tm = s.timers;
  std::printf(", \"time_breakdown_s\": {\"force\": %.6g, \"neighbour\": %.6g, \"rebuild_check\": %.6g, "
              "\"integrate\": %.6g, \"guard\": %.6g, \"sampling\": %.6g, \"other\": %.6g}",
              tm.force, tm.neighbour, tm.rebuild_check, tm.integrate, tm.guard, sampling_s,
              wall - tm.total() - sampling_s);
  if (nsamples > 0) {
    sum *= 1.0 / nsamples;
    std::printf(", \"samples\": %lld, \"stress\": {\"xx\": %.8g, \"yy\": %.8g, \"zz\": %.8g, \"xy\": %.8g, \"p\": %.8g}",
                nsamples, sum(0, 0), sum(1, 1), sum(2, 2), sum(0, 1), sum.trace() / 3);
  }
  if constexpr (sys_t::record::stores) {
    std::size_t touching = 0, stuck = 0;
    for (const auto& r : s.records) {
      touching += r.touching;
      if constexpr (sys_t::record::tracked) stuck += r.touching && r.stuck;
    }
    std::printf(", \"touching\": %zu, \"stuck\": %zu", touching, stuck);
  }
  if (o.checksum) std::printf(", \"checksum\": \"%016llx\"", static_cast<unsigned long long>(bench::checksum(s)));
  std::printf("}\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::parser cl(argc, argv,
                 "bench_shear [--box L] [--tile k] [--nu v] [--mu m] [--e e] [--kstar k] [--dt-fraction N] "
                 "[--skin s] [--steps n] [--warmup n] [--threads t] [--law linear|hertz|frictionless|hertz_frictionless] "
                 "[--integrator velocity_verlet|leapfrog|gear|symplectic_euler] [--no-age] [--sample-every n] "
                 "[--discard n] [--stress-out file] [--lammps-data file] [--checksum] [--seed s] [--kernel native|avx2]");
  for (const char* f : {"--box", "--tile", "--nu", "--mu", "--e", "--kstar", "--dt-fraction", "--skin", "--steps",
                        "--warmup", "--threads", "--law", "--integrator", "--sample-every", "--discard",
                        "--stress-out", "--lammps-data", "--seed", "--kernel"})
    cl.flag(f);
  cl.option("--no-age").option("--checksum");
  cl.parse();
  options o;
  o.scene.box = cl.get_double("--box", 14, 3, 1e4);
  o.scene.nu = cl.get_double("--nu", 0.62, 0.01, 0.65);
  o.scene.mu = cl.get_double("--mu", 0.5, 0, 10);
  o.scene.e = cl.get_double("--e", 0.7, 0.01, 1);
  o.scene.kstar = cl.get_double("--kstar", 1e5, 1, 1e12);
  o.scene.dt_fraction = cl.get_double("--dt-fraction", 50, 2, 1e7);
  o.scene.skin = cl.get_double("--skin", 0.3, 0.01, 2);
  o.scene.seed = static_cast<std::uint64_t>(cl.get_int("--seed", 1, 0, 1ll << 62));
  o.tile = static_cast<int>(cl.get_int("--tile", 1, 1, 64));
  o.steps = cl.get_int("--steps", 2000, 1, 1ll << 40);
  o.warmup = cl.get_int("--warmup", 0, 0, 1ll << 40);
  o.threads = static_cast<int>(cl.get_int("--threads", 1, 1, 1024));
  o.sample_every = cl.get_int("--sample-every", 0, 0, 1ll << 40);
  o.discard = cl.get_int("--discard", 0, 0, 1ll << 40);
  o.law = cl.get_string("--law", "linear", {"linear", "hertz", "frictionless", "hertz_frictionless"});
  o.integrator = cl.get_string("--integrator", "velocity_verlet", cli::integrator_names);
  o.lammps_data = cl.get_string("--lammps-data", "");
  o.stress_out = cl.get_string("--stress-out", "");
  o.checksum = cl.has("--checksum");
  o.age = !cl.has("--no-age");
  parallel::set_threads(o.threads);
  // Which copy of the batched force loop (force_loop.hpp): the CPU's choice unless forced.
  const std::string kernel = cl.get_string("--kernel", "", {"", "native", "avx2"});
  if (kernel == "native") contact::batched_kernel() = contact::lanes_kernel::native;
  if (kernel == "avx2") {
    if (!contact::has_avx2_kernel || contact::batched_kernel() != contact::lanes_kernel::avx2) {
      std::fprintf(stderr, "bench_shear: --kernel avx2: this build or CPU has no AVX2 copy of the force loop\n");
      return 1;
    }
  }
  try {
    const bool frictional = o.law == "linear" || o.law == "hertz";
    const std::string shape = (o.law == "hertz" || o.law == "hertz_frictionless") ? "hertz" : "linear";
    auto go = [&]<class Law, class Integrator>() {
      return o.age ? run<Law, Integrator, true>(o) : run<Law, Integrator, false>(o);
    };
    return frictional ? cli::dispatch<true>(shape, o.integrator, go) : cli::dispatch<false>(shape, o.integrator, go);
  } catch (const rheodem::error& e) {
    std::fprintf(stderr, "bench_shear: %s\n", e.what());
    return 1;
  }
}
