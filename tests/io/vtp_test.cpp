// VTK XML PolyData (.vtp) particle and contact files and the .pvd collection: the appended raw
// block's byte layout (every array's UInt64 count equals its payload, the blocks are contiguous
// and end at </AppendedData>), the declared point/cell counts, the contact network of a known
// two-particle contact across a periodic boundary, and a three-entry .pvd. The last case also
// writes the files that tests/io/read_vtp.py reads with VTK's own readers (ctest io_vtk_reader).
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io_scene.hpp"
#include "rheodem/boundary/periodic_box.hpp"
#include "rheodem/io/contacts_vtp.hpp"
#include "rheodem/io/vtp.hpp"
#include "rheodem/measure/sampler.hpp"
#include "test_files.hpp"

using namespace rheodem;

namespace {

struct vtp_array {
  std::string section, name, type;
  std::size_t components = 1;
  std::uint64_t offset = 0, bytes = 0;
  std::vector<char> data;
  template <class T>
  T at(std::size_t k) const {
    T v;
    std::memcpy(&v, data.data() + k * sizeof(T), sizeof(T));
    return v;
  }
  std::size_t tuples() const;
};

std::size_t type_size(const std::string& t) {
  if (t == "Float64" || t == "Int64" || t == "UInt64") return 8;
  if (t == "Float32" || t == "Int32" || t == "UInt32") return 4;
  if (t == "UInt8" || t == "Int8") return 1;
  throw std::runtime_error("unknown type " + t);
}
std::size_t vtp_array::tuples() const { return bytes / (type_size(type) * components); }

std::string attribute(const std::string& tag, const std::string& name) {
  const auto at = tag.find(" " + name + "=\"");
  if (at == std::string::npos) return {};
  const auto b = at + name.size() + 3;
  return tag.substr(b, tag.find('"', b) - b);
}

struct vtp_file {
  std::size_t points = 0, verts = 0, lines = 0;
  std::map<std::string, vtp_array> arrays;  // by "Section/Name"
  const vtp_array& get(const std::string& key) const {
    const auto it = arrays.find(key);
    if (it == arrays.end()) throw std::runtime_error("no array " + key);
    return it->second;
  }
};

/// Parse a .vtp written with appended raw data and a UInt64 header, checking the byte layout.
vtp_file parse_vtp(const std::string& text) {
  vtp_file f;
  if (text.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
                 "header_type=\"UInt64\">",
                 0) != 0)
    throw std::runtime_error("bad VTKFile header");
  const std::string marker = "<AppendedData encoding=\"raw\">\n   _";
  const auto app = text.find(marker);
  if (app == std::string::npos) throw std::runtime_error("no raw AppendedData");
  const std::size_t base = app + marker.size();
  const std::string xml = text.substr(0, app);
  const auto piece = xml.find("<Piece ");
  if (piece == std::string::npos) throw std::runtime_error("no Piece");
  const std::string ptag = xml.substr(piece, xml.find('>', piece) - piece);
  f.points = std::stoull(attribute(ptag, "NumberOfPoints"));
  f.verts = std::stoull(attribute(ptag, "NumberOfVerts"));
  f.lines = std::stoull(attribute(ptag, "NumberOfLines"));
  std::string section;
  std::vector<vtp_array> order;
  for (std::size_t pos = piece; (pos = xml.find('<', pos + 1)) != std::string::npos;) {
    const std::string tag = xml.substr(pos, xml.find('>', pos) - pos + 1);
    for (const char* s : {"PointData", "CellData", "Points", "Verts", "Lines"})
      if (tag == std::string("<") + s + ">") section = s;
    if (tag.rfind("<DataArray ", 0) != 0) continue;
    if (attribute(tag, "format") != "appended") throw std::runtime_error("not appended: " + tag);
    vtp_array a;
    a.section = section;
    a.name = attribute(tag, "Name");
    a.type = attribute(tag, "type");
    const std::string nc = attribute(tag, "NumberOfComponents");
    a.components = nc.empty() ? 1 : std::stoull(nc);
    a.offset = std::stoull(attribute(tag, "offset"));
    if (base + a.offset + 8 > text.size()) throw std::runtime_error("offset beyond the file");
    std::memcpy(&a.bytes, text.data() + base + a.offset, 8);
    if (base + a.offset + 8 + a.bytes > text.size()) throw std::runtime_error("payload beyond the file");
    if (a.bytes % (type_size(a.type) * a.components) != 0) throw std::runtime_error("payload not whole tuples");
    a.data.assign(text.begin() + static_cast<std::ptrdiff_t>(base + a.offset + 8),
                  text.begin() + static_cast<std::ptrdiff_t>(base + a.offset + 8 + a.bytes));
    order.push_back(a);
    if (!f.arrays.emplace(a.section + "/" + a.name, a).second) throw std::runtime_error("duplicate " + a.name);
  }
  // the blocks are contiguous, in the order declared, and the last one ends at </AppendedData>
  std::uint64_t expect = 0;
  for (const auto& a : order) {
    if (a.offset != expect) throw std::runtime_error("offset of " + a.name + " is not the end of the previous block");
    expect = a.offset + 8 + a.bytes;
  }
  if (text.substr(base + expect) != "\n  </AppendedData>\n</VTKFile>\n") throw std::runtime_error("trailing bytes");
  return f;
}

using rheodem::testing::slurp;
std::filesystem::path scratch(const std::string& name) { return rheodem::testing::scratch_dir("vtp_test_" + name); }

vec3 point(const vtp_array& a, std::size_t k) { return {a.at<double>(3 * k), a.at<double>(3 * k + 1), a.at<double>(3 * k + 2)}; }

using pair_sim = simulation<contact::linear_spring_dashpot, boundary::periodic_box>;

/// Two spheres touching across the periodic x boundary of a 4³ box (image distance 0.85, δ =
/// 0.15), sliding past each other along y, after three sampling steps.
pair_sim two_particle_contact() {
  pair_sim s;
  s.box = boundary::periodic_box({0, 0, 0}, {4, 4, 4});
  s.parts.add({0.45, 2.0, 2.0}, 0.5, 1.0, {0, 0.3, 0}, {0, 0, 0});
  s.parts.add({3.6, 2.0, 2.0}, 0.5, 1.0, {0, -0.3, 0}, {0, 0, 0});
  s.contact = {1e4, contact::default_kt(1e4), contact::gamma_n_from_restitution(0.7, 1e4, 0.5), 0, 0.5};
  s.dt = s.collision_time() / 50;
  s.initialize();
  for (int k = 0; k < 3; ++k) s.advance<true>();
  return s;
}

}  // namespace

TEST_CASE("vtp particles: byte layout, counts and values of a sheared scene") {
  auto s = test::sheared_scene();
  std::ostringstream os(std::ios::binary);
  io::write_vtp(os, s);
  const vtp_file f = parse_vtp(os.str());
  const std::size_t n = s.parts.size();
  CHECK(f.points == n);
  CHECK(f.verts == n);
  CHECK(f.lines == 0);
  CHECK(f.get("Points/Points").tuples() == n);
  CHECK(f.get("Verts/connectivity").tuples() == n);
  CHECK(f.get("Verts/offsets").tuples() == n);
  for (const char* a : {"id", "radius", "mass", "velocity", "lab_velocity", "omega", "contacts", "enduring_fraction"})
    CHECK_MESSAGE(f.get(std::string("PointData/") + a).tuples() == n, a);
  CHECK(f.get("PointData/id").type == "UInt32");
  CHECK(f.get("PointData/velocity").components == 3);
  // exact values (binary doubles), and the enduring fraction equals the sampler's
  s.refresh_samples();
  measure::sampler<test::io_sim> sampler;
  sampler(s);
  bool same = true;
  for (std::size_t i = 0; i < n; ++i) {
    same = same && point(f.get("Points/Points"), i) == s.parts.position[i] &&
           point(f.get("PointData/velocity"), i) == s.parts.velocity[i] &&
           point(f.get("PointData/omega"), i) == s.parts.omega[i] &&
           f.get("PointData/radius").at<double>(i) == s.parts.radius[i] &&
           f.get("PointData/id").at<std::uint32_t>(i) == s.parts.id[i] &&
           f.get("Verts/connectivity").at<std::int64_t>(i) == static_cast<std::int64_t>(i) &&
           f.get("Verts/offsets").at<std::int64_t>(i) == static_cast<std::int64_t>(i + 1) &&
           f.get("PointData/contacts").at<std::uint32_t>(i) == sampler.contact_count()[i] &&
           f.get("PointData/enduring_fraction").at<double>(i) == sampler.enduring_fraction()[i];
    const vec3 lab = s.parts.velocity[i] + s.box.streaming().velocity(s.parts.position[i]);
    same = same && point(f.get("PointData/lab_velocity"), i) == lab;
  }
  CHECK(same);
  double any_enduring = 0;
  for (double x : sampler.enduring_fraction()) any_enduring += x;
  CHECK(any_enduring > 0);  // the comparison above is not 0 == 0 throughout
  // the parser is not a rubber stamp
  std::string bad = os.str();
  bad[bad.find("<AppendedData encoding=\"raw\">\n   _") + 34] ^= 0x10;  // the first count, off by 16 bytes
  CHECK_THROWS(parse_vtp(bad));
  CHECK_THROWS(parse_vtp(os.str().substr(0, os.str().size() - 40)));
  CHECK_THROWS(parse_vtp(os.str() + "x"));
}

TEST_CASE("vtp files: io_error naming the path when it cannot be written") {
  auto s = two_particle_contact();
  const std::string path = "/nonexistent-dir-for-rheodem/x.vtp";
  try {
    io::write_vtp(path, s);
    FAIL("no exception");
  } catch (const io_error& e) {
    CHECK(std::string(e.what()).find(path) != std::string::npos);
  }
  CHECK_THROWS_AS(io::write_contacts_vtp(path, s), io_error);
  io::pvd_series pvd(path + ".pvd");
  pvd.add(0, "a.vtp");
  CHECK_THROWS_AS(pvd.write(), io_error);
}

TEST_CASE("pvtp: one process writes one piece, the bytes of its .vtp, and a header declaring its arrays") {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / "rheodem_pvtp_test";
  fs::remove_all(d);
  fs::create_directories(d);
  auto s = test::sheared_scene();
  const std::string path = (d / "frame.pvtp").string();
  io::write_pvtp(path, s);
  std::ostringstream os(std::ios::binary);
  io::write_vtp(os, s);
  CHECK(io::pvtp_piece_file(path, 0) == (d / "frame_0.vtp").string());
  REQUIRE(fs::exists(d / "frame_0.vtp"));
  CHECK(slurp(d / "frame_0.vtp") == os.str());  // the piece is the process's .vtp
  CHECK(!fs::exists(d / "frame_1.vtp"));
  // the header: every array of the piece declared with its type and components, in its section,
  // the piece by its name relative to the header's folder, and the piece's field data
  const std::string h = slurp(d / "frame.pvtp");
  const vtp_file piece = parse_vtp(os.str());
  CHECK(h.find("<VTKFile type=\"PPolyData\"") != std::string::npos);
  CHECK(h.find("<PPolyData GhostLevel=\"0\">") != std::string::npos);
  CHECK(h.find("<Piece Source=\"frame_0.vtp\"/>") != std::string::npos);
  CHECK(h.find("Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">" + io::detail::xml_number(s.time) + "<") !=
        std::string::npos);
  std::size_t declared = 0;
  for (const auto& [key, a] : piece.arrays) {
    if (a.section == "Verts") continue;  // (connectivity needs no declaration, as in VTK's own writer)
    const std::string open = "<P" + a.section + ">", close = "</P" + a.section + ">";
    const auto b = h.find(open), e = h.find(close);
    REQUIRE_MESSAGE(b != std::string::npos, open);
    std::string decl = "<PDataArray type=\"" + a.type + "\" Name=\"" + a.name + "\"";
    if (a.components != 1) decl += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
    const auto at = h.find(decl + "/>", b);
    CHECK_MESSAGE((at != std::string::npos && at < e), key);
    ++declared;
  }
  CHECK(declared == 9);  // 8 point arrays and the points
  // what write_pvtp refuses, naming the path
  CHECK_THROWS_AS(io::write_pvtp((d / "frame.vtp").string(), s), io_error);
  CHECK_THROWS_AS(io::write_pvtp(".pvtp", s), io_error);
  const std::string bad = "/nonexistent-dir-for-rheodem/x.pvtp";
  try {
    io::write_pvtp(bad, s);
    FAIL("no exception");
  } catch (const io_error& e) {
    CHECK(std::string(e.what()).find("/nonexistent-dir-for-rheodem/x_0.vtp") != std::string::npos);
  }
  // a series of parallel frames: FILE_<frame>.pvtp in the .pvd
  io::vtp_series frames((d / "run.pvtp").string(), {});
  CHECK(frames.parallel());
  frames.write(s, 0);
  frames.write(s, 7);
  CHECK(fs::exists(d / "run_000007.pvtp"));
  CHECK(fs::exists(d / "run_000007_0.vtp"));
  CHECK(slurp(d / "run.pvd").find("file=\"run_000007.pvtp\"") != std::string::npos);
  CHECK_THROWS_AS(io::vtp_series((d / "run.vtk").string(), {}), io_error);
  fs::remove_all(d);
}

TEST_CASE("contacts vtp: a known two-particle contact across the periodic boundary") {
  auto s = two_particle_contact();
  REQUIRE(s.nlist.size() == 1);
  const auto sample = s.samples[0];  // from the last sampling step
  REQUIRE(norm(sample.fn) > 0);
  REQUIRE(norm(sample.ft) > 0);
  const auto state = s.records[0];
  const std::vector<vec3> forces = s.parts.force;
  for (bool refresh : {false, true}) {
    CAPTURE(refresh);
    std::ostringstream os(std::ios::binary);
    io::contacts_vtp_options o;
    o.refresh_samples = refresh;
    o.t_star = 0.5 * s.dt;  // the three-step contact is old enough to be enduring if stuck
    io::write_contacts_vtp(os, s, o);
    const vtp_file f = parse_vtp(os.str());
    CHECK(f.points == 2);
    CHECK(f.lines == 1);
    CHECK(f.verts == 0);
    const auto& k = s.samples[0];  // the refreshed sample where refresh is on
    if (!refresh) {
      CHECK(k.fn == sample.fn);
      CHECK(k.ft == sample.ft);
    }
    CHECK(point(f.get("CellData/normal_force"), 0) == k.fn);
    CHECK(point(f.get("CellData/tangential_force"), 0) == k.ft);
    CHECK(f.get("CellData/normal_force_magnitude").at<double>(0) == norm(k.fn));
    const std::size_t i = s.nlist.offsets[1] > 0 ? 0 : 1;  // the pair is listed under i
    const std::size_t j = 1 - i;
    CHECK(f.get("CellData/id_i").at<std::uint32_t>(0) == s.parts.id[i]);
    CHECK(f.get("CellData/id_j").at<std::uint32_t>(0) == s.parts.id[j]);
    // the line is the short one through the boundary: x_j' = x_i − r
    const vec3 p0 = point(f.get("Points/Points"), 0), p1 = point(f.get("Points/Points"), 1);
    CHECK(p0 == s.parts.position[i]);
    CHECK(norm(p0 - p1 - k.r) < 1e-12);
    const double dist = norm(p0 - p1);
    CHECK(dist == doctest::Approx(norm(k.r)).epsilon(1e-12));
    CHECK(dist < 1.0);
    CHECK(f.get("CellData/overlap").at<double>(0) == doctest::Approx(1.0 - dist).epsilon(1e-12));
    CHECK(f.get("CellData/age").at<double>(0) == s.records[0].age);
    CHECK(f.get("CellData/age").at<double>(0) == doctest::Approx(3 * s.dt));
    CHECK(f.get("CellData/stuck").at<std::uint8_t>(0) == (s.records[0].stuck ? 1 : 0));
    CHECK(f.get("CellData/enduring").at<std::uint8_t>(0) == (s.records[0].stuck ? 1 : 0));
    CHECK(f.get("CellData/stuck").type == "UInt8");
    CHECK(f.get("Lines/connectivity").at<std::int64_t>(1) == 1);
    CHECK(f.get("Lines/offsets").at<std::int64_t>(0) == 2);
  }
  // writing changed no state
  CHECK(s.parts.force == forces);
  CHECK(s.records[0].age == state.age);
  CHECK(s.records[0].stuck == state.stuck);
  // and the particle file sees one contact per particle
  std::ostringstream os(std::ios::binary);
  io::write_vtp(os, s, {0.5 * s.dt});
  const vtp_file f = parse_vtp(os.str());
  CHECK(f.get("PointData/contacts").at<std::uint32_t>(0) == 1);
  CHECK(f.get("PointData/contacts").at<std::uint32_t>(1) == 1);
  CHECK(f.get("PointData/enduring_fraction").at<double>(0) == (s.records[0].stuck ? 1.0 : 0.0));
}

TEST_CASE("pvd series: three entries, files relative to the .pvd's folder") {
  const auto d = scratch("pvd");
  std::filesystem::create_directories(d / "frames");
  io::pvd_series pvd((d / "run.pvd").string());
  for (int k = 0; k < 3; ++k) pvd.add(0.5 * k, io::numbered_file((d / "frames" / "run").string(), k));
  CHECK(pvd.size() == 3);
  CHECK(pvd.entries()[2].file == "frames/run_000002.vtp");
  pvd.write();
  const std::string text = slurp(d / "run.pvd");
  CHECK(text ==
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        "  <Collection>\n"
        "    <DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"frames/run_000000.vtp\"/>\n"
        "    <DataSet timestep=\"0.5\" group=\"\" part=\"0\" file=\"frames/run_000001.vtp\"/>\n"
        "    <DataSet timestep=\"1\" group=\"\" part=\"0\" file=\"frames/run_000002.vtp\"/>\n"
        "  </Collection>\n</VTKFile>\n");
  CHECK(!std::filesystem::exists(d / "run.pvd.tmp"));
  // a file beside the folder, and a name that needs escaping
  io::pvd_series q((d / "frames" / "q.pvd").string());
  q.add(1, (d / "a&b.vtp").string());
  CHECK(q.entries()[0].file == "../a&b.vtp");
  std::ostringstream os;
  q.write(os);
  CHECK(os.str().find("file=\"../a&amp;b.vtp\"") != std::string::npos);
  CHECK(io::numbered_file("x", 1234567) == "x_1234567.vtp");
  std::filesystem::remove_all(d);
}

TEST_CASE("pvd series: an entry's name relative to the .pvd's folder is what std::filesystem computes") {
  // io/detail/paths.hpp does lexically what fs::absolute + lexically_relative did (the header no
  // longer includes <filesystem>): absolute and relative, ".", "..", repeated slashes, a parent.
  namespace fs = std::filesystem;
  auto reference = [](const std::string& file, const std::string& pvd) {
    const fs::path dir = fs::absolute(fs::path(pvd)).parent_path();
    const fs::path rel = fs::absolute(fs::path(file)).lexically_normal().lexically_relative(dir.lexically_normal());
    return rel.generic_string();
  };
  const char* cases[][2] = {{"x_0.vtp", "x.pvd"},          {"frames/run_2.vtp", "run.pvd"},
                            {"/tmp/d/frames/r.vtp", "/tmp/d/run.pvd"}, {"/tmp/d/a&b.vtp", "/tmp/d/frames/q.pvd"},
                            {"./a/./b.vtp", "a/c.pvd"},    {"a/../b.vtp", "c/d/e.pvd"},
                            {"../up.vtp", "x.pvd"},        {"b.vtp", "../o/x.pvd"},
                            {"/x.vtp", "/x.pvd"},          {"//tmp//d/f.vtp", "/tmp/d/g/h.pvd"},
                            {"/a/b/c.vtp", "/a/b/c/d.pvd"}, {"a/b", "a/b/x.pvd"}};
  for (const auto& c : cases) {
    CAPTURE(c[0]);
    CAPTURE(c[1]);
    CHECK(io::detail::relative_to_folder_of(c[0], c[1]) == reference(c[0], c[1]));
  }
}

#ifndef RHEODEM_VTK_READER_DIR
#define RHEODEM_VTK_READER_DIR ""
#endif

namespace {
void json_vec(std::ostream& os, const vec3& v) {
  os << '[' << io::detail::xml_number(v.x) << ',' << io::detail::xml_number(v.y) << ',' << io::detail::xml_number(v.z)
     << ']';
}
}  // namespace

// The files for tests/io/read_vtp.py (ctest io_vtk_reader, which reads them with VTK): a particle
// .vtp, its contact network, a three-frame series with its .pvd (frames in a sub-folder), and
// expected.json with the counts and values the reader must find.
TEST_CASE("vtp: files for the VTK reader test") {
  namespace fs = std::filesystem;
  const fs::path d = std::string(RHEODEM_VTK_READER_DIR).empty() ? fs::temp_directory_path() / "rheodem_io_vtk_reader"
                                                                  : fs::path(RHEODEM_VTK_READER_DIR);
  fs::remove_all(d);
  fs::create_directories(d / "frames");
  auto s = test::sheared_scene();
  io::pvd_series pvd((d / "series.pvd").string());
  std::vector<std::pair<double, std::size_t>> frames;
  for (int k = 0; k < 3; ++k) {
    if (k) run(s, 10);
    const std::string file = io::numbered_file((d / "frames" / "series").string(), k);
    io::write_vtp(file, s);
    pvd.add(s.time, file);
    frames.push_back({s.time, s.parts.size()});
  }
  pvd.write();
  io::write_vtp((d / "particles.vtp").string(), s);
  io::write_pvtp((d / "particles.pvtp").string(), s);  // one piece, particles_0.vtp
  io::write_contacts_vtp((d / "contacts.vtp").string(), s);  // refreshes the samples
  std::vector<std::uint32_t> count;
  std::vector<double> fraction;
  io::particle_contact_counts(s, 0, count, fraction);
  std::size_t contacts = 0, enduring = 0;
  std::vector<std::size_t> first;  // nlist index of the first contacts
  contact::for_each_contact(s, [&](std::size_t, std::size_t, std::size_t k, const contact::geometry&) {
    if (first.size() < 3) first.push_back(k);
    ++contacts;
    enduring += measure::is_enduring(s.records[k], measure::enduring_threshold(measure::default_t_star(s), s.dt));
  });
  REQUIRE(contacts > 3);
  std::ofstream js(d / "expected.json");
  js << "{\"particles\":{\"file\":\"particles.vtp\",\"n\":" << s.parts.size()
     << ",\"time\":" << io::detail::xml_number(s.time) << ",\"step\":" << s.step << ",\"check\":[";
  for (std::size_t i : {std::size_t{0}, s.parts.size() / 2, s.parts.size() - 1}) {
    js << (i ? "," : "") << "{\"index\":" << i << ",\"id\":" << s.parts.id[i]
       << ",\"radius\":" << io::detail::xml_number(s.parts.radius[i]) << ",\"position\":";
    json_vec(js, s.parts.position[i]);
    js << ",\"velocity\":";
    json_vec(js, s.parts.velocity[i]);
    js << ",\"omega\":";
    json_vec(js, s.parts.omega[i]);
    js << ",\"contacts\":" << count[i] << ",\"enduring_fraction\":" << io::detail::xml_number(fraction[i]) << '}';
  }
  double sum_fraction = 0;
  for (double x : fraction) sum_fraction += x;
  js << "],\"sum_enduring_fraction\":" << io::detail::xml_number(sum_fraction) << "},";
  js << "\"contacts\":{\"file\":\"contacts.vtp\",\"n\":" << contacts << ",\"enduring\":" << enduring
     << ",\"box_length\":" << io::detail::xml_number(s.box.length().x) << ",\"check\":[";
  for (std::size_t c = 0; c < first.size(); ++c) {
    const auto& k = s.samples[first[c]];
    js << (c ? "," : "") << "{\"index\":" << c << ",\"normal_force\":";
    json_vec(js, k.fn);
    js << ",\"tangential_force\":";
    json_vec(js, k.ft);
    js << ",\"r\":";
    json_vec(js, k.r);
    js << ",\"age\":" << io::detail::xml_number(s.records[first[c]].age) << '}';
  }
  js << "]},\"series\":{\"file\":\"series.pvd\",\"frames\":[";
  for (std::size_t k = 0; k < frames.size(); ++k)
    js << (k ? "," : "") << "{\"time\":" << io::detail::xml_number(frames[k].first)
       << ",\"file\":\"frames/series_00000" << k << ".vtp\",\"n\":" << frames[k].second << '}';
  js << "]},\"parallel\":{\"file\":\"particles.pvtp\",\"same_as\":\"particles.vtp\",\"pieces\":1}}\n";
  js.close();
  REQUIRE(js);
  // the files parse here too
  CHECK(parse_vtp(slurp(d / "contacts.vtp")).lines == contacts);
  CHECK(parse_vtp(slurp(d / "particles.vtp")).points == s.parts.size());
}
