// rheodem/io/vtp.hpp — particle snapshots as VTK XML PolyData (.vtp), binary, and .pvd time
// series, for ParaView, VTK and OVITO.
//
//   io::write_vtp("frame.vtp", sim);                  // one vertex per particle
//   io::pvd_series pvd("run.pvd");
//   pvd.add(sim.time, "frame_000000.vtp");  pvd.write();
//   io::vtp_series frames("run.vtp", t_star);          // run_000000.vtp, ... and run.pvd
//   frames.write(sim, sim.step / every);
//   io::write_pvtp("frame.pvtp", sim);                 // over MPI ranks: one piece per rank
//
// File layout (docs/output.md): <VTKFile type="PolyData" version="1.0" header_type="UInt64"> with
// the byte order of the machine (LittleEndian on x86/ARM), one <Piece> with NumberOfPoints =
// NumberOfVerts = N. Every array is in the <AppendedData encoding="raw"> section: after the '_'
// marker, each array is an 8-byte unsigned byte count followed by exactly that many bytes; a
// DataArray's offset attribute is the position of its count relative to the byte after '_'.
//   Points          Float64 ×3  centres (wrapped into the box at the last neighbour-list rebuild)
//   Verts           connectivity/offsets Int64: vertex i is point i
//   PointData       id UInt32 (rheodem id, from 0), radius Float64, mass Float64,
//                   velocity Float64 ×3 (stored: peculiar under Lees–Edwards),
//                   lab_velocity Float64 ×3 (only for a sheared box: velocity + streaming u(y)),
//                   omega Float64 ×3, contacts UInt32 (interacting contacts of the particle),
//                   enduring_fraction Float64 (only when the simulation tracks contact ages:
//                   enduring contacts / contacts of the particle, 0 with none; enduring = touching,
//                   stuck and age > t*, measure/order_parameter.hpp)
//   FieldData       TimeValue Float64 (sim.time), step Int64 (sim.step)
// Units are the simulation's (d = m = 1 in the example programs).
// A parallel file FILE.pvtp (<VTKFile type="PPolyData">, GhostLevel 0) holds the same FieldData,
// declares the arrays (PPointData, PPoints) and lists the pieces FILE_0.vtp, FILE_1.vtp, ... (one
// per rank, each a .vtp as above of the rank's own particles), relative to its folder.
//
// The contacts' counts use the force loop's touching predicate (contact::for_each_contact) and
// the records of the last step; nothing in the simulation changes (write_vtp takes it const).
#pragma once

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <ostream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "rheodem/contact/for_each_contact.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/core/particles.hpp"
#include "rheodem/io/detail/paths.hpp"
#include "rheodem/measure/order_parameter.hpp"

namespace rheodem::io {

struct vtp_options {
  /// The enduring-contact age threshold t*; 0: measure::default_t_star(sim) (1.1 t_c), the
  /// samplers' default.
  double t_star = 0;
};

namespace detail {

inline const char* vtk_byte_order() {
  static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big,
                "mixed-endian machines are not supported");
  return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
}

template <class T> constexpr const char* vtk_type_name();
template <> constexpr const char* vtk_type_name<double>() { return "Float64"; }
template <> constexpr const char* vtk_type_name<std::int64_t>() { return "Int64"; }
template <> constexpr const char* vtk_type_name<std::uint32_t>() { return "UInt32"; }
template <> constexpr const char* vtk_type_name<std::uint8_t>() { return "UInt8"; }

inline std::string xml_escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default: o += c;
    }
  }
  return o;
}

inline std::string xml_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// A PolyData file being assembled: arrays are collected (as raw bytes) per section, then written
/// in one go with their offsets into the appended block.
class vtp_builder {
public:
  enum section { point_data, cell_data, points, verts, lines };

  /// The first `count` values (count × components numbers).
  template <class T>
  void add(section s, std::string name, int components, const T* values, std::size_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    array a;
    a.s = s;
    a.name = std::move(name);
    a.type = vtk_type_name<T>();
    a.components = components;
    a.bytes.resize(count * sizeof(T));
    if (count) std::memcpy(a.bytes.data(), values, a.bytes.size());
    arrays_.push_back(std::move(a));
  }
  template <class T>
  void add(section s, std::string name, int components, const std::vector<T>& values) {
    add(s, std::move(name), components, values.data(), values.size());
  }
  void add_vec3(section s, std::string name, const vec3* v, std::size_t count) {
    std::vector<double> flat;
    flat.reserve(3 * count);
    for (std::size_t i = 0; i < count; ++i) { flat.push_back(v[i].x); flat.push_back(v[i].y); flat.push_back(v[i].z); }
    add(s, std::move(name), 3, flat);
  }
  void add_vec3(section s, std::string name, const std::vector<vec3>& v) { add_vec3(s, std::move(name), v.data(), v.size()); }
  /// Field data (inline ASCII, one tuple).
  void field(std::string name, double value) { fields_.push_back({std::move(name), value, false}); }
  void field_int(std::string name, std::int64_t value) { fields_.push_back({std::move(name), static_cast<double>(value), true}); }

  void write(std::ostream& os, std::size_t n_points, std::size_t n_verts, std::size_t n_lines) const {
    std::uint64_t offset = 0;
    std::vector<std::uint64_t> offsets;
    for (const auto& a : arrays_) {
      offsets.push_back(offset);
      offset += sizeof(std::uint64_t) + a.bytes.size();
    }
    os << "<?xml version=\"1.0\"?>\n"
       << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"" << vtk_byte_order()
       << "\" header_type=\"UInt64\">\n  <PolyData>\n";
    write_fields(os);
    os << "    <Piece NumberOfPoints=\"" << n_points << "\" NumberOfVerts=\"" << n_verts << "\" NumberOfLines=\""
       << n_lines << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    auto section_block = [&](section s, const char* tag) {
      declare(os, s, tag, "      ", "DataArray", [&](std::size_t q) {
        os << " format=\"appended\" offset=\"" << offsets[q] << "\"";
      });
    };
    section_block(point_data, "PointData");
    section_block(cell_data, "CellData");
    section_block(points, "Points");
    section_block(verts, "Verts");
    section_block(lines, "Lines");
    os << "    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
    for (const auto& a : arrays_) {
      const std::uint64_t count = a.bytes.size();
      os.write(reinterpret_cast<const char*>(&count), sizeof count);
      if (count) os.write(a.bytes.data(), static_cast<std::streamsize>(count));
    }
    os << "\n  </AppendedData>\n</VTKFile>\n";
  }

  /// The parallel file (.pvtp) of pieces with these arrays: the field data, the arrays' names,
  /// types and components (PPointData, PCellData, PPoints), and each piece's file, relative to the
  /// .pvtp's folder. (Connectivity and offsets need no declaration: VTK's own writer gives none.)
  void write_parallel(std::ostream& os, const std::vector<std::string>& pieces) const {
    os << "<?xml version=\"1.0\"?>\n"
       << "<VTKFile type=\"PPolyData\" version=\"1.0\" byte_order=\"" << vtk_byte_order()
       << "\" header_type=\"UInt64\">\n  <PPolyData GhostLevel=\"0\">\n";
    write_fields(os);
    auto section_block = [&](section s, const char* tag) { declare(os, s, tag, "    ", "PDataArray", [](std::size_t) {}); };
    section_block(point_data, "PPointData");
    section_block(cell_data, "PCellData");
    section_block(points, "PPoints");
    for (const auto& piece : pieces) os << "    <Piece Source=\"" << xml_escape(piece) << "\"/>\n";
    os << "  </PPolyData>\n</VTKFile>\n";
  }

private:
  /// The <tag> block of section s (none if it holds no array; e.g. no Lines in a particle file):
  /// one <element type Name [NumberOfComponents] ...> per array, `more(q)` adding array q's
  /// remaining attributes.
  template <class More>
  void declare(std::ostream& os, section s, const char* tag, const char* indent, const char* element,
               More&& more) const {
    bool any = false;
    for (const auto& a : arrays_) any = any || a.s == s;
    if (!any) return;
    os << indent << "<" << tag << ">\n";
    for (std::size_t q = 0; q < arrays_.size(); ++q) {
      const auto& a = arrays_[q];
      if (a.s != s) continue;
      os << indent << "  <" << element << " type=\"" << a.type << "\" Name=\"" << xml_escape(a.name) << "\"";
      if (a.components != 1) os << " NumberOfComponents=\"" << a.components << "\"";
      more(q);
      os << "/>\n";
    }
    os << indent << "</" << tag << ">\n";
  }
  void write_fields(std::ostream& os) const {
    if (fields_.empty()) return;
    os << "    <FieldData>\n";
    for (const auto& f : fields_) {
      os << "      <DataArray type=\"" << (f.integer ? "Int64" : "Float64") << "\" Name=\"" << xml_escape(f.name)
         << "\" NumberOfTuples=\"1\" format=\"ascii\">";
      if (f.integer) os << static_cast<std::int64_t>(f.value);
      else os << xml_number(f.value);
      os << "</DataArray>\n";
    }
    os << "    </FieldData>\n";
  }

  struct array {
    section s;
    std::string name;
    const char* type;
    int components;
    std::vector<char> bytes;
  };
  struct field_value {
    std::string name;
    double value;
    bool integer;
  };
  std::vector<array> arrays_;
  std::vector<field_value> fields_;
};

/// Open `path` for binary writing, or throw io_error naming it.
inline std::ofstream open_binary(const std::string& path, const char* who) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw io_error(std::string(who) + ": cannot open '" + path + "' for writing");
  return f;
}
inline void finish_file(std::ofstream& f, const std::string& path, const char* who) {
  f.close();
  if (!f) throw io_error(std::string(who) + ": writing '" + path + "' failed");
}

template <class Sim>
double resolve_t_star(const Sim& sim, double t_star) {
  return t_star > 0 ? t_star : measure::default_t_star(sim);
}

}  // namespace detail

/// Per particle: interacting contacts (contact::for_each_contact) and, when the simulation tracks
/// ages, the fraction of them that are enduring (0 for a particle without contacts). The
/// fraction vector is empty when ages are not tracked.
template <class Sim>
void particle_contact_counts(const Sim& sim, double t_star, std::vector<std::uint32_t>& count,
                             std::vector<double>& enduring_fraction) {
  const std::size_t n = sim.parts.size();
  count.assign(n, 0);
  enduring_fraction.clear();
  constexpr bool tracked = Sim::record::tracked;
  std::vector<std::uint32_t> enduring(tracked ? n : 0, 0);
  [[maybe_unused]] const double threshold = tracked ? measure::enduring_threshold(detail::resolve_t_star(sim, t_star), sim.dt) : 0.0;
  contact::for_each_contact(sim, [&](std::size_t i, std::size_t j, std::size_t k, const contact::geometry&) {
    ++count[i];
    ++count[j];
    if constexpr (tracked) {
      if (k < sim.records.size() && measure::is_enduring(sim.records[k], threshold)) {
        ++enduring[i];
        ++enduring[j];
      }
    }
  });
  if constexpr (tracked) {
    enduring_fraction.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      if (count[i] > 0) enduring_fraction[i] = static_cast<double>(enduring[i]) / count[i];
  }
}

namespace detail {
/// The arrays of a particle file of the particles this process owns (all of them on one process;
/// a rank's own, ghosts left out, in a distributed run) into b; returns their number.
template <class Sim>
std::size_t particle_arrays(vtp_builder& b, const Sim& sim, const vtp_options& opt) {
  using B = vtp_builder;
  const auto& p = sim.parts;
  const std::size_t n = p.n_owned();
  b.field("TimeValue", sim.time);
  b.field_int("step", static_cast<std::int64_t>(sim.step));
  b.add(B::point_data, "id", 1, p.id.data(), n);
  b.add(B::point_data, "radius", 1, p.radius.data(), n);
  b.add(B::point_data, "mass", 1, p.mass.data(), n);
  b.add_vec3(B::point_data, "velocity", p.velocity.data(), n);
  if constexpr (Sim::boundary_type::streaming_type::active) {
    const auto flow = sim.box.streaming();
    std::vector<vec3> lab(n);
    for (std::size_t i = 0; i < n; ++i) lab[i] = flow.to_lab(p.velocity[i], p.position[i]);
    b.add_vec3(B::point_data, "lab_velocity", lab);
  }
  b.add_vec3(B::point_data, "omega", p.omega.data(), n);
  // (counted over the contacts this process holds: an owned particle's contacts with ghosts too)
  std::vector<std::uint32_t> count;
  std::vector<double> fraction;
  particle_contact_counts(sim, opt.t_star, count, fraction);
  b.add(B::point_data, "contacts", 1, count.data(), n);
  if constexpr (Sim::record::tracked) b.add(B::point_data, "enduring_fraction", 1, fraction.data(), n);
  b.add_vec3(B::points, "Points", p.position.data(), n);
  std::vector<std::int64_t> conn(n), offs(n);
  for (std::size_t i = 0; i < n; ++i) {
    conn[i] = static_cast<std::int64_t>(i);
    offs[i] = static_cast<std::int64_t>(i + 1);
  }
  b.add(B::verts, "connectivity", 1, conn);
  b.add(B::verts, "offsets", 1, offs);
  return n;
}

/// This process's rank and the number of ranks (0 and 1 without a distributed domain).
template <class Sim>
std::pair<int, int> rank_of(const Sim& sim) {
  if constexpr (Sim::domain_type::distributed) return {sim.domain.rank(), sim.domain.ranks()};
  else return {0, 1};
}
}  // namespace detail

/// Write the particles of `sim` as a .vtp to a stream (open it in binary mode). The particles are
/// those this process owns: all of them on one process, a rank's own in a distributed run (for
/// the whole system there, write the gathered copy, parallel/whole_system.hpp, or use write_pvtp).
template <class Sim>
void write_vtp(std::ostream& os, const Sim& sim, const vtp_options& opt = {}) {
  detail::vtp_builder b;
  const std::size_t n = detail::particle_arrays(b, sim, opt);
  b.write(os, n, n, 0);
  if (!os) throw io_error("write_vtp: write failed");
}

/// Write the particles of `sim` to the file `path` (io_error naming the path on failure).
template <class Sim>
void write_vtp(const std::string& path, const Sim& sim, const vtp_options& opt = {}) {
  auto f = detail::open_binary(path, "write_vtp");
  write_vtp(static_cast<std::ostream&>(f), sim, opt);
  detail::finish_file(f, path, "write_vtp");
}

/// "FILE_3.vtp": piece `rank` of the parallel file FILE.pvtp (VTK's own parallel writer's names).
inline std::string pvtp_piece_file(const std::string& pvtp_path, int rank) {
  return pvtp_path.substr(0, pvtp_path.size() - 5) + "_" + std::to_string(rank) + ".vtp";
}

/// Write the particles of a simulation, distributed or not, as a parallel PolyData file, which
/// ParaView, VTK's vtkXMLPPolyDataReader and OVITO open as one data set: every rank writes the
/// particles it owns to its piece FILE_<rank>.vtp (the format of write_vtp) beside FILE.pvtp, and
/// rank 0 writes FILE.pvtp, which lists the pieces and declares their arrays. No particle
/// crosses the network, so it suits frames of large runs, where write_vtp of a gathered copy
/// sends every particle to rank 0. Collective (every rank calls it); on one process it writes one
/// piece. A rank that cannot write its piece makes every rank throw io_error (the failing
/// rank's message on that rank), so no rank is left waiting; on return the set is complete.
template <class Sim>
void write_pvtp(const std::string& path, const Sim& sim, const vtp_options& opt = {}) {
  if (path.size() <= 5 || !path.ends_with(".pvtp")) throw io_error("write_pvtp: '" + path + "' must be a FILE.pvtp");
  const auto [rank, ranks] = detail::rank_of(sim);
  std::string error;
  auto attempt = [&](auto&& write) {
    try {
      write();
    } catch (const io_error& e) {
      error = e.what();
    }
    if (sim.domain.any(!error.empty())) {
      if (error.empty()) error = "write_pvtp: another rank could not write its part of '" + path + "'";
      throw io_error(error);
    }
  };
  detail::vtp_builder b;
  const std::size_t n = detail::particle_arrays(b, sim, opt);
  attempt([&] {
    const std::string piece = pvtp_piece_file(path, rank);
    auto f = detail::open_binary(piece, "write_pvtp");
    b.write(f, n, n, 0);
    detail::finish_file(f, piece, "write_pvtp");
  });
  // rank 0 writes the header after every piece is written (the reduction above is the barrier)
  attempt([&] {
    if (rank != 0) return;
    std::vector<std::string> pieces;
    for (int r = 0; r < ranks; ++r) pieces.push_back(detail::relative_to_folder_of(pvtp_piece_file(path, r), path));
    auto f = detail::open_binary(path, "write_pvtp");
    b.write_parallel(f, pieces);
    detail::finish_file(f, path, "write_pvtp");
  });
}

/// "stem_000042.vtp": the numbered file of a series (six digits, more when needed).
inline std::string numbered_file(const std::string& stem, std::uint64_t index, const std::string& extension = ".vtp") {
  char buf[32];
  std::snprintf(buf, sizeof buf, "_%06llu", static_cast<unsigned long long>(index));
  return stem + buf + extension;
}

/// A ParaView collection (.pvd) of (time, file) pairs. The files are stored relative to the
/// .pvd's folder (as ParaView resolves them), whatever the working directory at write time.
class pvd_series {
public:
  struct entry {
    double time;
    std::string file;  // relative to the .pvd's folder
  };

  pvd_series() = default;
  explicit pvd_series(std::string pvd_path) : path_(std::move(pvd_path)) {
    if (path_.empty()) throw io_error("pvd_series: empty path");
  }

  const std::string& path() const noexcept { return path_; }
  const std::vector<entry>& entries() const noexcept { return entries_; }
  std::size_t size() const noexcept { return entries_.size(); }

  /// Record a file written at `time`; `file` is a path as the program sees it (absolute or
  /// relative to the working directory).
  void add(double time, const std::string& file) { entries_.push_back({time, relative_to_pvd(file)}); }

  /// The collection's XML text.
  void write(std::ostream& os) const {
    os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\""
       << detail::vtk_byte_order() << "\">\n  <Collection>\n";
    for (const auto& e : entries_)
      os << "    <DataSet timestep=\"" << detail::xml_number(e.time) << "\" group=\"\" part=\"0\" file=\""
         << detail::xml_escape(e.file) << "\"/>\n";
    os << "  </Collection>\n</VTKFile>\n";
    if (!os) throw io_error("pvd_series: write failed");
  }
  /// (Re)write the .pvd with every entry so far, atomically (a temporary file renamed over it), so
  /// that an interrupted run leaves a valid collection of the frames it wrote.
  void write() const {
    const std::string tmp = path_ + ".tmp";
    {
      std::ofstream f(tmp, std::ios::trunc);
      if (!f) throw io_error("pvd_series: cannot open '" + tmp + "' for writing");
      write(f);
      f.close();
      if (!f) throw io_error("pvd_series: writing '" + tmp + "' failed");
    }
    if (std::rename(tmp.c_str(), path_.c_str()) != 0)
      throw io_error("pvd_series: cannot rename '" + tmp + "' to '" + path_ + "'");
  }

private:
  std::string relative_to_pvd(const std::string& file) const { return detail::relative_to_folder_of(file, path_); }
  std::string path_;
  std::vector<entry> entries_;
};

/// A time series of particle snapshots: FILE_<frame>.vtp per write() and the collection FILE.pvd,
/// rewritten with every frame (a run stopped early leaves a valid series). The frame number is the
/// caller's (e.g. step / interval), so the names say where in the run a frame belongs.
/// Given FILE.pvtp instead, every frame is a parallel file, FILE_<frame>.pvtp with its pieces
/// (write_pvtp), write() is collective over the ranks and rank 0 writes the .pvd; given FILE.vtp,
/// write() writes what the process holds (over ranks: call it with the gathered copy, on rank 0).
class vtp_series {
public:
  /// file: FILE.vtp or FILE.pvtp, the stem of the frames and of FILE.pvd; options: as for write_vtp.
  vtp_series(const std::string& file, vtp_options options) : options_(options), parallel_(file.ends_with(".pvtp")) {
    const std::size_t ext = parallel_ ? 5 : 4;
    if (file.size() <= ext || !(parallel_ || file.ends_with(".vtp")))
      throw io_error("vtp_series: '" + file + "' must be a FILE.vtp or a FILE.pvtp");
    stem_ = file.substr(0, file.size() - ext);
    pvd_ = pvd_series(stem_ + ".pvd");
  }
  template <class Sim>
  void write(const Sim& s, std::uint64_t frame) {
    const std::string file = numbered_file(stem_, frame, parallel_ ? ".pvtp" : ".vtp");
    if (parallel_) write_pvtp(file, s, options_);
    else write_vtp(file, s, options_);
    pvd_.add(s.time, file);
    if (!parallel_ || detail::rank_of(s).first == 0) pvd_.write();
  }
  /// Whether the frames are parallel files (write() is then collective).
  bool parallel() const noexcept { return parallel_; }
  const pvd_series& collection() const noexcept { return pvd_; }

private:
  std::string stem_;
  vtp_options options_;
  bool parallel_;
  pvd_series pvd_;
};

}  // namespace rheodem::io
