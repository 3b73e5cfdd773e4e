// bench/bench_integrators.cpp — run time against error for every integrator and dt = t_c/N,
// N ∈ {10, 20, 50, 100, 200} (issue #7 §4). Three error measures, each against its cost:
//   restitution  : |e_measured − e|/e of a head-on linear collision (scenes::binary_collision),
//                  e = 0.5 and 0.7, k_n = 2e5; and the contact-time error |t_c − t_c,exact|/t_c.
//   tangential   : |β_t − β_t,converged| of an elastic oblique impact that stays stuck (v_t = v_n,
//                  μ = 100; converged: N = 3200), and the largest relative error of u_t over ten
//                  periods of a long stuck contact with an exact solution (scenes/stuck_contact.hpp).
//   energy drift : elastic frictionless gas (e = 1, ν = 0.4, 8³ box, T = 1, k_n = 2e5): relative
//                  change of kinetic + elastic energy over 100 collision times.
//   shear stress : mean σ_xy of the homogeneous-shear scene (7³, ν = 0.58, μ_p = 0.5, e = 0.7,
//                  k* = 1e5) over `--strain` strain units after 1 of transient, against a
//                  reference run at N = 400 (leapfrog); standard errors from 10 blocks.
// Cost: CPU seconds per strain unit of the shear scene (process CPU time, single thread, so
// other load on the machine barely enters) — and for the gas/collision, steps per t_c (= N).
// Output: one CSV line per (measure, integrator, N) on stdout.
//
//   bench_integrators [--strain S] [--only restitution|tangential|energy|stress]
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "cli.hpp"
#include "integrator_dispatch.hpp"
#include "rheodem/scenes/binary_collision.hpp"
#include "rheodem/scenes/stuck_contact.hpp"

using namespace rheodem;

namespace {

const std::vector<double> fractions{10, 20, 50, 100, 200};

double cpu_seconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

template <class Integrator>
void restitution_rows() {
  for (double e : {0.5, 0.7})
    for (double N : fractions) {
      scenes::binary_collision_params p;
      p.e = e;
      p.dt_fraction = N;
      const auto r = scenes::binary_collision<contact::linear_spring_dashpot, Integrator>(p);
      std::printf("restitution,%s,%g,e=%g,%.6e,%.6e\n", Integrator::name, N, e,
                  std::abs(r.restitution - e) / e,
                  std::abs(r.contact_time - r.contact_time_analytic) / r.contact_time_analytic);
      std::fflush(stdout);
    }
}

template <class Integrator>
void tangential_rows() {
  auto beta = [](double N) {
    scenes::binary_collision_params p;
    p.e = 1.0;
    p.vt = 1.0;
    p.mu = 100;
    p.dt_fraction = N;
    return scenes::binary_collision<contact::linear_spring_dashpot, Integrator>(p).tangential_restitution;
  };
  const double converged = beta(3200);
  for (double N : fractions) {
    // N steps per collision time t_c = π/ω, i.e. 2N per period of the stuck oscillation
    const auto osc = scenes::stuck_oscillation<Integrator>(2 * N, 10);
    std::printf("tangential,%s,%g,beta_t,%.6e,%.6e\n", Integrator::name, N, std::abs(beta(N) - converged), osc.max_error);
    std::fflush(stdout);
  }
}

/// Kinetic + elastic energy of a frictionless linear system (samples of the last sampling step).
template <class Sys>
double total_energy(const Sys& s) {
  double e = 0;
  for (std::size_t i = 0; i < s.parts.size(); ++i) {
    e += 0.5 * s.parts.mass[i] * norm2(s.parts.velocity[i]);
    e += 0.5 * norm2(s.parts.omega[i]) / s.parts.inv_inertia[i];
  }
  for (std::size_t k = 0; k < s.samples.size(); ++k) {
    if (norm2(s.samples[k].fn) == 0) continue;
    const double f = norm(s.samples[k].fn);  // |F_n| = k_n δ for e = 1
    e += 0.5 * f * f / s.contact.kn;
  }
  return e;
}

template <class Integrator>
void energy_rows() {
  for (double N : fractions) {
    using sys_t = simulation<contact::linear_frictionless, boundary::periodic_box, Integrator, features<scene_features{.track_age = false}>>;
    sys_t s;
    const double L = 8;
    s.box = boundary::periodic_box({0, 0, 0}, {L, L, L});
    packing_params pp;
    pp.solid_fraction = 0.4;
    s.parts = make_packing(s.box, pp);
    s.contact.kn = 2e5;
    s.contact.gamma_n = 0;
    const counter_rng rng(7, 0xe);
    vec3 mean{};
    for (std::size_t i = 0; i < s.parts.size(); ++i) {
      const std::uint64_t c = 3 * std::uint64_t(s.parts.id[i]);
      s.parts.velocity[i] = vec3{rng.normal(c), rng.normal(c + 1), rng.normal(c + 2)};
      mean += s.parts.velocity[i];
    }
    mean *= 1.0 / s.parts.size();
    for (auto& v : s.parts.velocity) v -= mean;
    const double tc = s.collision_time();
    s.dt = tc / N;
    s.initialize();
    s.template advance<true>();
    const double e0 = total_energy(s);
    const auto steps = static_cast<long long>(1000 * N);
    const double c0 = cpu_seconds();
    for (long long k = 1; k < steps; ++k) s.advance();
    s.template advance<true>();
    const double cpu = cpu_seconds() - c0;
    const double e1 = total_energy(s);
    std::printf("energy,%s,%g,n=%zu,%.6e,%.6e\n", Integrator::name, N, s.parts.size(), (e1 - e0) / e0,
                cpu / (double(steps) * s.parts.size()));
    std::fflush(stdout);
  }
}

template <class Integrator>
void stress_row(double N, double strain, const char* tag) {
  using sys_t = simulation<contact::linear_spring_dashpot, boundary::lees_edwards, Integrator>;
  sys_t s;
  scenes::homogeneous_shear_params p;
  p.box = 7;
  p.nu = 0.58;
  p.dt_fraction = N;
  bench::setup_shear(s, p);
  s.initialize();
  const auto per_strain = static_cast<long long>(std::llround(1.0 / (p.gdot * s.dt)));
  for (long long k = 0; k < per_strain; ++k) s.advance();  // one strain unit of transient
  const int blocks = 10;
  const long long total = static_cast<long long>(strain * per_strain), per_block = total / blocks;
  const long long every = std::max<long long>(1, per_strain / 200);  // 200 samples per strain unit
  std::vector<double> block_mean(blocks, 0.0);
  const double c0 = cpu_seconds();
  for (int b = 0; b < blocks; ++b) {
    long long ns = 0;
    for (long long k = 1; k <= per_block; ++k) {
      if (k % every == 0) {
        s.template advance<true>();
        block_mean[b] += bench::mean_stress(s)(0, 1);
        ++ns;
      } else {
        s.advance();
      }
    }
    block_mean[b] /= double(ns);
  }
  const double cpu = cpu_seconds() - c0;
  double mu = 0, var = 0;
  for (double x : block_mean) mu += x / blocks;
  for (double x : block_mean) var += (x - mu) * (x - mu) / (blocks - 1);
  std::printf("stress,%s,%g,%s,%.8g,%.4g,%.6g\n", Integrator::name, N, tag, mu, std::sqrt(var / blocks),
              cpu / (double(blocks * per_block) * s.dt * p.gdot));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  cli::parser cl(argc, argv,
                 "bench_integrators [--strain S] [--only restitution|tangential|energy|stress] [--reference-only]");
  cl.flag("--strain").flag("--only").option("--reference-only");
  cl.parse();
  const double strain = cl.get_double("--strain", 10, 0.1, 1e4);
  const std::string only = cl.get_string("--only", "", {"restitution", "tangential", "energy", "stress"});
  parallel::set_threads(1);
  std::printf("# measure,integrator,N,tag,error_or_value,second(err|cost),cost\n");
  auto each = [&](auto&& f) {
    f.template operator()<integrate::velocity_verlet>();
    f.template operator()<integrate::leapfrog>();
    f.template operator()<integrate::gear>();
    f.template operator()<integrate::symplectic_euler>();
  };
  try {
    if (only.empty() || only == "restitution") each([]<class I>() { restitution_rows<I>(); });
    if (only.empty() || only == "tangential") each([]<class I>() { tangential_rows<I>(); });
    if (only.empty() || only == "energy") each([]<class I>() { energy_rows<I>(); });
    if (only.empty() || only == "stress") {
      stress_row<integrate::leapfrog>(400, strain, "reference");
      if (!cl.has("--reference-only"))
        each([&]<class I>() {
          for (double N : fractions) stress_row<I>(N, strain, "run");
        });
    }
  } catch (const rheodem::error& e) {
    std::fprintf(stderr, "bench_integrators: %s\n", e.what());
    return 1;
  }
}
