// LAMMPS dump write → read round trip, the reader's errors on malformed input, and the data file.
#include <doctest/doctest.h>

#include <sstream>
#include <string>

#include "io_scene.hpp"
#include "rheodem/io/lammps_data.hpp"
#include "rheodem/io/lammps_dump.hpp"

using namespace rheodem;

TEST_CASE("LAMMPS dump round trip of a sheared (triclinic) box") {
  auto s = test::sheared_scene();
  std::vector<double> tag(s.parts.size());
  for (std::size_t i = 0; i < tag.size(); ++i) tag[i] = 0.25 * i;
  std::stringstream ss;
  // with the optional ITEM: TIME section (our reader takes it; Debian 12's LAMMPS read_dump
  // refuses it, so the default leaves it out: scripts/lammps_roundtrip.sh)
  io::write_lammps_dump(ss, s.parts, s.box, s.step, s.time, {{"c_tag", tag}}, /*with_time=*/true);
  io::write_lammps_dump(ss, s.parts, s.box, s.step + 1, s.time + s.dt);  // a second frame, default
  const std::string text = ss.str();
  CHECK(text.find("ITEM: TIME\n") != std::string::npos);
  CHECK(text.find("ITEM: TIME\n") == text.rfind("ITEM: TIME\n"));  // only in the first frame
  io::lammps_frame f;
  REQUIRE(io::read_lammps_dump(ss, f));
  CHECK(f.timestep == s.step);
  CHECK(f.has_time);
  CHECK(f.time == s.time);
  CHECK(f.box.triclinic);
  boundary::lees_edwards box2({0, 0, 0}, {1, 1, 1}, s.box.gdot);
  const particles p = io::particles_from_frame(f, box2);
  CHECK(box2.lo == s.box.lo);
  CHECK(box2.hi == s.box.hi);
  // the offset goes through xy folded to [−L/2, L/2) and back to [0, L): exact or off by round-off of ±L
  const double L = s.box.length().x;
  CHECK(std::abs(box2.offset - (s.box.offset - L * std::floor(s.box.offset / L))) <= 4e-16 * L);
  REQUIRE(p.size() == s.parts.size());
  // particles come back ordered by id; the scene keeps its own (spatially sorted) order
  std::vector<std::size_t> at(s.parts.size());
  for (std::size_t i = 0; i < s.parts.size(); ++i) at[s.parts.id[i]] = i;
  bool exact = true, vel = true;
  double worst_v = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::size_t i = at[p.id[k]];
    exact = exact && p.position[k] == s.parts.position[i] && p.omega[k] == s.parts.omega[i] &&
            p.radius[k] == s.parts.radius[i] && p.mass[k] == s.parts.mass[i] && p.force[k] == s.parts.force[i] &&
            p.torque[k] == s.parts.torque[i] && p.inv_inertia[k] == s.parts.inv_inertia[i];
    // velocities pass through the LAMMPS lab frame c + γ̇ (y − ylo): exact up to the round-off of
    // that addition, |Δ| ≤ ulp(γ̇ L) ≈ 1e-15 here
    worst_v = std::max(worst_v, norm(p.velocity[k] - s.parts.velocity[i]));
    vel = vel && p.velocity[k].y == s.parts.velocity[i].y && p.velocity[k].z == s.parts.velocity[i].z;
  }
  CHECK(exact);
  CHECK(vel);
  CHECK(worst_v <= 4 * 1e-16 * s.box.gdot * L);
  CHECK(f.extra.at("c_tag").size() == tag.size());
  REQUIRE(io::read_lammps_dump(ss, f));
  CHECK(f.timestep == s.step + 1);
  CHECK(f.extra.empty());
  CHECK_FALSE(io::read_lammps_dump(ss, f));  // clean end
}

TEST_CASE("LAMMPS dump round trip of an orthogonal periodic box is bit-exact") {
  using sim_t = simulation<contact::linear_spring_dashpot, boundary::periodic_box>;
  particles p;
  p.add({0.5, 1.5, 2.5}, 0.5, 1.0, {0.1, -0.2, 0.3}, {1, 2, 3});
  p.add({3.25, 0.125, 1.0 / 3.0}, 0.6, 1.7, {1.0 / 7.0, 0, -1e-300}, {0, 0, 0});
  boundary::periodic_box b({0, 0, 0}, {4, 4, 4});
  std::stringstream ss;
  io::write_lammps_dump(ss, p, b, 7, 0.5);
  CHECK(ss.str().find("ITEM: BOX BOUNDS pp pp pp\n") != std::string::npos);
  io::lammps_frame f;
  REQUIRE(io::read_lammps_dump(ss, f));
  boundary::periodic_box b2;
  const particles q = io::particles_from_frame(f, b2);
  REQUIRE(q.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(q.position[i] == p.position[i]);
    CHECK(q.velocity[i] == p.velocity[i]);
    CHECK(q.omega[i] == p.omega[i]);
    CHECK(q.radius[i] == p.radius[i]);
    CHECK(q.mass[i] == p.mass[i]);
    CHECK(q.id[i] == p.id[i]);
  }
  (void)sizeof(sim_t);
}

TEST_CASE("LAMMPS dump reader: clear io_error on malformed or truncated input") {
  const std::string good =
      "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 4\n0 4\n0 4\n"
      "ITEM: ATOMS id type x y z radius\n1 1 0.5 0.5 0.5 0.5\n2 1 2 2 2 0.5\n";
  {
    std::istringstream is(good);
    io::lammps_frame f;
    REQUIRE(io::read_lammps_dump(is, f));
    CHECK(f.parts.size() == 2);
    CHECK(f.parts.mass[0] == doctest::Approx(1.0));  // default density 6/π: unit sphere has m = 1
    CHECK(f.parts.id[1] == 1);
  }
  auto message = [](const std::string& text) -> std::string {
    std::istringstream is(text);
    io::lammps_frame f;
    try {
      io::read_lammps_dump(is, f);
    } catch (const io_error& e) {
      return e.what();
    }
    return "";
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  struct bad_case { std::string text, expect; };
  const std::vector<bad_case> cases{
      {good.substr(0, good.size() - 8), "line 11"},                        // truncated last atom line
      {good.substr(0, good.find("ITEM: ATOMS")), "unexpected end of input"},  // no ATOMS section
      {replaced("ITEM: TIMESTEP", "ITEM: TIMESTP"), "expected 'ITEM: TIMESTEP'"},
      {replaced("\n10\n", "\n-10\n"), "timestep"},
      {replaced("\n2\nITEM: BOX", "\n2x\nITEM: BOX"), "number of atoms"},
      {replaced("\n2\nITEM: BOX", "\n99999999999\nITEM: BOX"), "exceeds the limit"},
      {replaced("pp pp pp", "pp pp"), "boundary flags"},
      {replaced("pp pp pp", "pp pf pp"), "invalid boundary flag"},
      {replaced("0 4\n0 4\n0 4", "0 4\n0 4\n4 0"), "not positive"},
      {replaced("0 4\n0 4\n0 4", "0 4\n0 nan\n0 4"), "finite number"},
      {replaced("id type x y z", "type x y z"), "no 'id'"},
      {replaced("id type x y z radius", "id type xs ys zs radius"), "scaled"},
      {replaced("id type x y z", "id type x x z"), "twice"},
      {replaced("2 1 2 2 2 0.5", "1 1 2 2 2 0.5"), "duplicate"},
      {replaced("2 1 2 2 2 0.5", "0 1 2 2 2 0.5"), "atom id"},
      {replaced("2 1 2 2 2 0.5", "2 1 2 2 2"), "values for 6 columns"},
      {replaced("2 1 2 2 2 0.5", "2 1 2 2 2 -0.5"), "radius"},
      {replaced("2 1 2 2 2 0.5", "2 1.5 2 2 2 0.5"), "type"},
      {replaced("2 1 2 2 2 0.5", "2 1 2 2 2e 0.5"), "not a finite number"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.text);
    const std::string m = message(c.text);
    CAPTURE(m);
    CHECK(m.find("LAMMPS dump, line") == 0);
    CHECK(m.find(c.expect) != std::string::npos);
  }
}

TEST_CASE("LAMMPS data file: atom_style sphere layout") {
  auto s = test::sheared_scene();
  std::ostringstream os;
  io::write_lammps_data(os, s.parts, s.box);
  const std::string t = os.str();
  CHECK(t.find(std::to_string(s.parts.size()) + " atoms\n") != std::string::npos);
  CHECK(t.find(" xy xz yz\n") != std::string::npos);
  CHECK(t.find("\nAtoms # sphere\n\n") != std::string::npos);
  CHECK(t.find("\nVelocities\n\n") != std::string::npos);
  // the first Atoms line: id type diameter density x y z with density = m/(π d³/6) = 6/π for unit spheres
  std::istringstream is(t.substr(t.find("Atoms # sphere\n\n") + 16));
  std::uint64_t id;
  int type;
  double d, rho, x, y, z;
  is >> id >> type >> d >> rho >> x >> y >> z;
  CHECK(id == s.parts.id[0] + 1);
  CHECK(type == 1);
  CHECK(d == 2 * s.parts.radius[0]);
  CHECK(rho == doctest::Approx(6 / std::numbers::pi).epsilon(1e-14));
  CHECK(x == s.parts.position[0].x);
  CHECK(io::lammps_pair_style(s.contact).rfind("pair_style gran/hooke/history ", 0) == 0);
}
