// rheodem/io/checkpoint.hpp — versioned binary checkpoint/restart of a rheodem::simulation.
//
// Goal (issue #8): n steps + save + load into a fresh simulation object + n steps is BIT-identical
// to 2n uninterrupted steps (single thread). Everything that influences the next step is stored:
//   - all per-particle SoA arrays (particles::for_each_array: x, v, ω, F, τ, a, m, 1/m, 1/I, id);
//   - the neighbour list exactly as it is (CSR offsets, partners, images) together with the
//     positions and time of its last build: a rebuild at a different moment would change the
//     spatial sort and so the force summation order, and the next rebuild decision
//     (verlet_list::needs_rebuild) depends on the build positions;
//   - the contact history keyed by particle ids (simulation::history_table(): law history, age,
//     stuck), and the per-particle wall records;
//   - the boundary state (every field the boundary lists: box; Lees–Edwards rate, offset, strain,
//     oscillation, rebuild reference), the walls (position, velocity, parameters), gravity,
//     external damping, the contact parameters (every field the law's parameters list);
//   - dt, time, step, the guard settings (overlap_limit, guard_every, displacement_limit, force_dt),
//     and the integrator's state arrays
//     (Integrator::for_each_array: Gear's scaled derivatives, leapfrog's half-step velocities);
//   - named user blobs (checkpoint_extras): running averages, RNG counters, ... of the examples.
//
// File layout (little-endian):
//   [0,8)   magic "RHDMCKPT"     [8,12) format version (u32)   [12,16) byte-order mark 0x01020304
//   [16,24) payload size (u64)   [24,32) FNV-1a 64 of the payload
//   payload: tagged sections, each "tag (4 chars), size (u64), bytes", in a fixed order, then the
//   extras. Every read is bounds-checked; a truncated, corrupted, foreign or mismatched file gives
//   an io_error that says what is wrong, and the target simulation is left untouched.
// Files are written atomically: to "<path>.tmp" first, then renamed over <path>, so a crash while
// writing never leaves a half-written checkpoint under the final name.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "rheodem/core/error.hpp"
#include "rheodem/core/message.hpp"
#include "rheodem/neighbor/verlet_list.hpp"
#include "rheodem/simulation.hpp"

namespace rheodem::io {

// Version 2: the contact parameters and the boundary state are written field by field as the
// law and the boundary list them (reference_speed and the oscillation/rebuild fields are new), and
// the guard settings include displacement_limit. Older files are refused with a clear message.
inline constexpr std::uint32_t checkpoint_version = 2;
inline constexpr char checkpoint_magic[8] = {'R', 'H', 'D', 'M', 'C', 'K', 'P', 'T'};
inline constexpr std::size_t checkpoint_header_size = 32;

/// Named byte blobs saved alongside the simulation (running averages, RNG state, ...).
/// Values of trivially copyable types (and vectors of them) have typed helpers.
class checkpoint_extras {
public:
  void set(const std::string& name, std::vector<std::byte> bytes) { blobs_[name] = std::move(bytes); }
  template <class T>
  void put(const std::string& name, const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "checkpoint_extras::put needs a trivially copyable type");
    std::vector<std::byte> b(sizeof(T));
    std::memcpy(b.data(), &value, sizeof(T));
    blobs_[name] = std::move(b);
  }
  template <class T>
  void put_array(const std::string& name, const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>, "checkpoint_extras::put_array needs a trivially copyable type");
    std::vector<std::byte> b(values.size() * sizeof(T));
    if (!b.empty()) std::memcpy(b.data(), values.data(), b.size());
    blobs_[name] = std::move(b);
  }
  bool contains(const std::string& name) const { return blobs_.count(name) != 0; }
  const std::vector<std::byte>& bytes(const std::string& name) const {
    auto it = blobs_.find(name);
    if (it == blobs_.end()) throw io_error("checkpoint has no extra section '" + name + "'");
    return it->second;
  }
  template <class T>
  T get(const std::string& name) const {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto& b = bytes(name);
    if (b.size() != sizeof(T)) throw io_error(size_message(name, b.size(), sizeof(T)));
    T v;
    std::memcpy(&v, b.data(), sizeof(T));
    return v;
  }
  template <class T>
  std::vector<T> get_array(const std::string& name) const {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto& b = bytes(name);
    if (b.size() % sizeof(T) != 0) throw io_error(size_message(name, b.size(), sizeof(T)) + " (multiple)");
    std::vector<T> v(b.size() / sizeof(T));
    if (!b.empty()) std::memcpy(v.data(), b.data(), b.size());
    return v;
  }
  const std::map<std::string, std::vector<std::byte>>& all() const noexcept { return blobs_; }
  void clear() noexcept { blobs_.clear(); }

private:
  static std::string size_message(const std::string& name, std::size_t have, std::size_t want) {
    rheodem::detail::message_builder os;
    os << "checkpoint extra section '" << name << "' has " << have << " bytes, expected " << want;
    return os.str();
  }
  std::map<std::string, std::vector<std::byte>> blobs_;
};

namespace checkpoint_detail {

/// FNV-1a, 64 bit: cheap, and any single corrupted byte changes it.
inline std::uint64_t fnv1a64(std::span<const std::byte> data) noexcept {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::byte b : data) {
    h ^= static_cast<std::uint64_t>(b);
    h *= 0x100000001b3ull;
  }
  return h;
}

class byte_writer {
public:
  template <class T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    buf_.insert(buf_.end(), p, p + sizeof(T));
  }
  template <class T>
  void array(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    value<std::uint64_t>(v.size());
    const auto* p = reinterpret_cast<const std::byte*>(v.data());
    buf_.insert(buf_.end(), p, p + v.size() * sizeof(T));
  }
  void string(const std::string& s) {
    value<std::uint64_t>(s.size());
    const auto* p = reinterpret_cast<const std::byte*>(s.data());
    buf_.insert(buf_.end(), p, p + s.size());
  }
  void bytes(const std::vector<std::byte>& b) {
    value<std::uint64_t>(b.size());
    buf_.insert(buf_.end(), b.begin(), b.end());
  }
  /// Start a tagged section; returns a handle for end_section.
  std::size_t begin_section(const char (&tag)[5]) {
    buf_.insert(buf_.end(), reinterpret_cast<const std::byte*>(tag), reinterpret_cast<const std::byte*>(tag) + 4);
    const std::size_t at = buf_.size();
    value<std::uint64_t>(0);
    return at;
  }
  void end_section(std::size_t at) {
    const std::uint64_t size = buf_.size() - at - sizeof(std::uint64_t);
    std::memcpy(buf_.data() + at, &size, sizeof size);
  }
  std::vector<std::byte>& buffer() noexcept { return buf_; }

private:
  std::vector<std::byte> buf_;
};

class byte_reader {
public:
  explicit byte_reader(std::span<const std::byte> d) : data_(d) {}
  template <class T>
  T value(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> array(const char* what) {
    const auto n = value<std::uint64_t>(what);
    // Check the size before allocating: a corrupted count must not trigger a huge allocation.
    if (n > remaining() / sizeof(T)) fail_truncated(what, n * sizeof(T));
    std::vector<T> v(static_cast<std::size_t>(n));
    if (n) std::memcpy(v.data(), data_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  std::string string(const char* what) {
    const auto b = array<char>(what);
    return std::string(b.begin(), b.end());
  }
  std::vector<std::byte> bytes(const char* what) { return array<std::byte>(what); }
  /// Enter a tagged section; throws unless the next tag is `tag`. Returns its end offset.
  std::size_t section(const char (&tag)[5]) {
    need(4, tag);
    if (std::memcmp(data_.data() + pos_, tag, 4) != 0) {
      std::string found(reinterpret_cast<const char*>(data_.data() + pos_), 4);
      for (char& c : found) if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
      throw io_error("malformed checkpoint: expected section '" + std::string(tag, 4) + "', found '" + found + "'");
    }
    pos_ += 4;
    const auto size = value<std::uint64_t>(tag);
    if (size > remaining()) fail_truncated(tag, size);
    return pos_ + static_cast<std::size_t>(size);
  }
  void end_section(std::size_t end, const char* tag) {
    if (pos_ != end) {
      rheodem::detail::message_builder os;
      os << "malformed checkpoint: section '" << tag << "' has " << (end > pos_ ? end - pos_ : pos_ - end)
         << (end > pos_ ? " unread" : " missing") << " bytes";
      throw io_error(os.str());
    }
  }
  std::size_t remaining() const noexcept { return data_.size() - pos_; }

private:
  void need(std::size_t n, const char* what) const {
    if (n > remaining()) fail_truncated(what, n);
  }
  [[noreturn]] void fail_truncated(const char* what, std::uint64_t n) const {
    rheodem::detail::message_builder os;
    os << "truncated checkpoint: '" << what << "' needs " << n << " bytes at offset " << pos_ << ", only "
       << remaining() << " left";
    throw io_error(os.str());
  }
  std::span<const std::byte> data_;
  std::size_t pos_ = 0;
};

/// A string naming the simulation's compile-time configuration: a checkpoint only loads into the
/// same configuration.
template <class Sim>
std::string layout_signature() {
  using L = typename Sim::law_type;
  using F = typename Sim::features_type;
  rheodem::detail::message_builder os;
  // the periodic axes too: every orthogonal_box<PX, PY, PZ> has one name, and a state of one
  // periodicity must not load into another
  constexpr auto per = Sim::boundary_type::periodic;
  os << contact::law_name<L>() << "/" << Sim::boundary_type::name << "/periodic=" << (per[0] ? "x" : "")
     << (per[1] ? "y" : "") << (per[2] ? "z" : "") << "/" << Sim::integrator_type::name << "/walls=" << F::walls
     << "/gravity=" << F::gravity << "/damping=" << F::external_damping << "/age=" << F::track_age;
  return os.str();
}

template <class Record>
void write_record(byte_writer& w, const Record& r) {
  using H = std::remove_cvref_t<decltype(r.history())>;
  if constexpr (!std::is_empty_v<H>) {
    static_assert(std::is_trivially_copyable_v<H>);
    w.value(r.history());
  }
  if constexpr (Record::tracked) {
    w.value(r.age);
    w.value<std::uint8_t>(r.stuck);
  }
  w.value<std::uint8_t>(r.touching);
}
template <class Record>
Record read_record(byte_reader& rd) {
  Record r{};
  using H = std::remove_cvref_t<decltype(r.history())>;
  if constexpr (!std::is_empty_v<H>) r.history() = rd.value<H>("contact history");
  if constexpr (Record::tracked) {
    r.age = rd.value<double>("contact age");
    r.stuck = rd.value<std::uint8_t>("contact stuck flag") != 0;
  }
  r.touching = rd.value<std::uint8_t>("contact touching flag") != 0;
  return r;
}

/// Contact parameters: every field the parameter type lists (for_each_field), in its order.
template <class Params>
void write_params(byte_writer& w, const Params& p) {
  contact::for_each_param(p, [&](const char*, const auto& v) { w.value(v); });
}
template <class Params>
Params read_params(byte_reader& r) {
  Params p{};
  p.for_each_field([&](const char* name, auto& v) { v = r.value<std::remove_cvref_t<decltype(v)>>(name); });
  return p;
}

[[noreturn]] inline void invalid(const std::string& what) { throw io_error("invalid checkpoint content: " + what); }

}  // namespace checkpoint_detail

/// Serialise the complete state of `sim` (and the extras) into a checkpoint image in memory.
template <class Sim>
std::vector<std::byte> encode_checkpoint(const Sim& sim, const checkpoint_extras& extras = {}) {
  using namespace checkpoint_detail;
  using record = typename Sim::record;
  byte_writer w;
  auto s = w.begin_section("LAYO");
  w.string(layout_signature<Sim>());
  w.end_section(s);

  s = w.begin_section("CLOK");
  w.value(sim.dt); w.value(sim.time); w.value(sim.step); w.value(sim.max_overlap);
  w.value(sim.overlap_limit); w.value<std::int32_t>(sim.guard_every); w.value(sim.displacement_limit);
  w.value<std::uint8_t>(sim.force_dt);
  w.value<std::uint8_t>(sim.initialized());
  w.end_section(s);

  s = w.begin_section("PART");
  sim.parts.for_each_array([&](const auto& a) { w.array(a); });
  w.end_section(s);

  s = w.begin_section("PARM");
  write_params(w, sim.contact);
  if constexpr (Sim::features_type::gravity) w.value(sim.gravity.g);
  if constexpr (Sim::features_type::external_damping) w.value(sim.damping.b);
  w.end_section(s);

  s = w.begin_section("BOX_");
  // every state variable the boundary lists (for_each_field), in its order
  const_cast<typename Sim::boundary_type&>(sim.box).for_each_field([&](const char*, const auto& v) { w.value(v); });
  w.end_section(s);

  s = w.begin_section("WALL");
  for (std::size_t k = 0; k < Sim::n_walls; ++k) {
    const auto& wl = sim.walls[k];
    w.value<std::int32_t>(wl.axis); w.value(wl.position); w.value<std::int32_t>(wl.side); w.value(wl.velocity);
    write_params(w, wl.params);
    w.value(sim.wall_force[k]);
  }
  w.end_section(s);

  s = w.begin_section("NLST");
  w.value(sim.nlist.skin); w.value<std::uint64_t>(sim.nlist.builds);
  w.array(sim.nlist.offsets); w.array(sim.nlist.partner); w.array(sim.nlist.image);
  w.array(sim.nlist.build_positions()); w.value(sim.nlist.build_time());
  w.end_section(s);

  s = w.begin_section("HIST");
  {
    const auto table = sim.history_table();
    w.value<std::uint64_t>(table.entries().size());
    for (const auto& e : table.entries()) {
      w.value(e.id_a); w.value(e.id_b);
      write_record(w, e.record);
    }
  }
  w.end_section(s);

  s = w.begin_section("WREC");
  w.value<std::uint64_t>(Sim::n_walls > 0 ? sim.wall_records.size() : 0);
  if constexpr (Sim::n_walls > 0)
    for (const auto& per : sim.wall_records)
      for (const record& r : per) write_record(w, r);
  w.end_section(s);

  s = w.begin_section("INTG");
  // for_each_array is non-const in the integrator policies; the lambda only reads.
  const_cast<typename Sim::integrator_type&>(sim.integrator).for_each_array([&](const auto& a) { w.array(a); });
  w.end_section(s);

  s = w.begin_section("XTRA");
  w.value<std::uint64_t>(extras.all().size());
  for (const auto& [name, blob] : extras.all()) { w.string(name); w.bytes(blob); }
  w.end_section(s);

  // header, then the payload (one allocation; GCC 12 misdiagnoses insert() into a fresh vector)
  const auto& payload = w.buffer();
  std::vector<std::byte> out(checkpoint_header_size + payload.size());
  std::memcpy(out.data(), checkpoint_magic, 8);
  const std::uint32_t version = checkpoint_version, bom = 0x01020304u;
  const std::uint64_t size = payload.size(), sum = fnv1a64(payload);
  std::memcpy(out.data() + 8, &version, 4);
  std::memcpy(out.data() + 12, &bom, 4);
  std::memcpy(out.data() + 16, &size, 8);
  std::memcpy(out.data() + 24, &sum, 8);
  if (!payload.empty()) std::memcpy(out.data() + checkpoint_header_size, payload.data(), payload.size());
  return out;
}

/// Restore `sim` (and the extras) from a checkpoint image. On any error an io_error is thrown and
/// `sim` / `extras` are unchanged. After a successful load, sim.advance() continues the run
/// exactly where the saved one stood (no re-initialisation, no neighbour rebuild).
template <class Sim>
void decode_checkpoint(std::span<const std::byte> image, Sim& sim, checkpoint_extras* extras = nullptr) {
  using namespace checkpoint_detail;
  using record = typename Sim::record;
  if (image.size() < checkpoint_header_size) {
    rheodem::detail::message_builder os;
    os << "truncated checkpoint: " << image.size() << " bytes, shorter than the " << checkpoint_header_size
       << "-byte header";
    throw io_error(os.str());
  }
  if (std::memcmp(image.data(), checkpoint_magic, 8) != 0) throw io_error("not a rheodem checkpoint (bad magic)");
  std::uint32_t version, bom;
  std::uint64_t size, sum;
  std::memcpy(&version, image.data() + 8, 4);
  std::memcpy(&bom, image.data() + 12, 4);
  std::memcpy(&size, image.data() + 16, 8);
  std::memcpy(&sum, image.data() + 24, 8);
  if (bom != 0x01020304u) throw io_error("checkpoint written on a machine of the other byte order");
  if (version != checkpoint_version) {
    rheodem::detail::message_builder os;
    os << "unsupported checkpoint version " << version << " (this build reads version " << checkpoint_version << ")";
    throw io_error(os.str());
  }
  const auto payload = image.subspan(checkpoint_header_size);
  if (size != payload.size()) {
    rheodem::detail::message_builder os;
    os << (size > payload.size() ? "truncated" : "oversized") << " checkpoint: the header announces " << size
       << " payload bytes, the file holds " << payload.size();
    throw io_error(os.str());
  }
  if (const auto got = fnv1a64(payload); got != sum) {
    rheodem::detail::message_builder os;
    os << "corrupted checkpoint: checksum mismatch (stored 0x" << rheodem::detail::hex(sum) << ", computed 0x"
       << rheodem::detail::hex(got) << ")";
    throw io_error(os.str());
  }

  byte_reader r(payload);
  Sim out = sim;  // decode into a copy: the target is replaced only once everything is valid
  checkpoint_extras xs;

  auto end = r.section("LAYO");
  if (const auto lay = r.string("layout"), want = layout_signature<Sim>(); lay != want)
    throw io_error("checkpoint layout '" + lay + "' does not match this simulation's '" + want + "'");
  r.end_section(end, "LAYO");

  end = r.section("CLOK");
  out.dt = r.value<double>("dt");
  out.time = r.value<double>("time");
  out.step = r.value<std::uint64_t>("step");
  out.max_overlap = r.value<double>("max_overlap");
  out.overlap_limit = r.value<double>("overlap_limit");
  out.guard_every = r.value<std::int32_t>("guard_every");
  out.displacement_limit = r.value<double>("displacement_limit");
  out.force_dt = r.value<std::uint8_t>("force_dt") != 0;
  const bool was_initialized = r.value<std::uint8_t>("initialized") != 0;
  r.end_section(end, "CLOK");
  if (!(out.dt > 0) || !std::isfinite(out.dt)) invalid("dt must be finite and > 0");
  if (!std::isfinite(out.time)) invalid("time must be finite");

  end = r.section("PART");
  out.parts.for_each_array([&](auto& a) { a = r.template array<typename std::remove_cvref_t<decltype(a)>::value_type>("particle array"); });
  r.end_section(end, "PART");
  const std::size_t n = out.parts.size();
  {
    bool same = true;
    out.parts.for_each_array([&](const auto& a) { same = same && a.size() == n; });
    if (!same) invalid("particle arrays of different lengths");
    for (std::size_t i = 0; i < n; ++i)
      if (!(out.parts.radius[i] > 0 && std::isfinite(out.parts.radius[i]) && out.parts.mass[i] > 0 &&
            std::isfinite(out.parts.mass[i])))
        invalid("non-positive or non-finite radius or mass of particle " + std::to_string(i));
    // Ids index dense CSR tables (pair_history_table): unique and bounded.
    std::vector<std::uint32_t> ids = out.parts.id;
    std::sort(ids.begin(), ids.end());
    if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) invalid("duplicate particle ids");
    if (!ids.empty() && ids.back() >= std::max<std::size_t>(16 * n, std::size_t{1} << 20))
      invalid("particle id " + std::to_string(ids.back()) + " too large for " + std::to_string(n) + " particles");
  }

  end = r.section("PARM");
  out.contact = read_params<typename Sim::law_type::params>(r);
  if constexpr (Sim::features_type::gravity) out.gravity.g = r.value<vec3>("gravity");
  if constexpr (Sim::features_type::external_damping) out.damping.b = r.value<double>("damping");
  r.end_section(end, "PARM");

  end = r.section("BOX_");
  out.box.for_each_field([&](const char* name, auto& v) {
    v = r.value<std::remove_cvref_t<decltype(v)>>(name);
    if constexpr (std::is_same_v<std::remove_cvref_t<decltype(v)>, double>)
      if (!std::isfinite(v)) invalid(std::string("box ") + name + " must be finite");
  });
  r.end_section(end, "BOX_");
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(out.box.lo[a]) && std::isfinite(out.box.hi[a]) && out.box.hi[a] > out.box.lo[a]))
      invalid("box bounds must be finite with hi > lo");

  end = r.section("WALL");
  for (std::size_t k = 0; k < Sim::n_walls; ++k) {
    auto& wl = out.walls[k];
    wl.axis = r.value<std::int32_t>("wall axis");
    wl.position = r.value<double>("wall position");
    wl.side = r.value<std::int32_t>("wall side");
    wl.velocity = r.value<vec3>("wall velocity");
    wl.params = read_params<std::remove_cvref_t<decltype(wl.params)>>(r);
    out.wall_force[k] = r.value<vec3>("wall force");
    if (wl.axis < 0 || wl.axis > 2 || (wl.side != 1 && wl.side != -1)) invalid("wall axis or side");
  }
  r.end_section(end, "WALL");

  end = r.section("NLST");
  const double skin = r.value<double>("skin");
  const auto builds = r.value<std::uint64_t>("builds");
  auto offsets = r.array<std::uint32_t>("neighbour offsets");
  auto partner = r.array<std::uint32_t>("neighbour partners");
  auto image_ = r.array<pair_image>("neighbour images");
  auto x_build = r.array<vec3>("build positions");
  const double t_build = r.value<double>("build time");
  r.end_section(end, "NLST");
  if (!(skin > 0) || !std::isfinite(skin)) invalid("neighbour skin must be finite and > 0");
  if (offsets.empty()) {  // never built (saved before initialize())
    if (!partner.empty() || !image_.empty() || !x_build.empty()) invalid("neighbour list without offsets");
  } else {
    if (offsets.size() != n + 1 || offsets[0] != 0 || offsets[n] != partner.size() || image_.size() != partner.size())
      invalid("neighbour list sizes do not match the particle count");
    for (std::size_t i = 0; i < n; ++i)
      if (offsets[i + 1] < offsets[i]) invalid("neighbour offsets not monotonic");
    for (auto j : partner) if (j >= n) invalid("neighbour partner index out of range");
    // The build can list ±2 along a sheared x when the folded offset sits exactly at −L_x/2;
    // the force loop tabulates every image up to verlet_list::max_image.
    constexpr int m = neighbor::verlet_list::max_image;
    for (const auto& s : image_)
      if (std::abs(s.sx) > m || std::abs(s.sy) > m || std::abs(s.sz) > m) invalid("neighbour image beyond ±2 box lengths");
    if (x_build.size() != n) invalid("build positions do not match the particle count");
  }

  end = r.section("HIST");
  std::vector<neighbor::keyed_record<record>> entries;
  {
    const auto count = r.value<std::uint64_t>("history count");
    if (count > r.remaining() / 9) invalid("history count larger than the file");
    const std::vector<std::uint32_t>& ids = out.parts.id;
    std::vector<std::uint32_t> sorted(ids.begin(), ids.end());
    std::sort(sorted.begin(), sorted.end());
    entries.reserve(static_cast<std::size_t>(count));
    for (std::uint64_t q = 0; q < count; ++q) {
      neighbor::keyed_record<record> e;
      e.id_a = r.value<std::uint32_t>("history id");
      e.id_b = r.value<std::uint32_t>("history id");
      e.record = read_record<record>(r);
      if (!(e.id_a < e.id_b) || !std::binary_search(sorted.begin(), sorted.end(), e.id_a) ||
          !std::binary_search(sorted.begin(), sorted.end(), e.id_b))
        invalid("contact history refers to unknown particle ids");
      entries.push_back(e);
    }
  }
  r.end_section(end, "HIST");

  end = r.section("WREC");
  {
    const auto count = r.value<std::uint64_t>("wall record count");
    if (count != 0 && count != n) invalid("wall records do not match the particle count");
    out.wall_records.assign(Sim::n_walls > 0 ? static_cast<std::size_t>(count) : 0, {});
    if constexpr (Sim::n_walls > 0)
      for (auto& per : out.wall_records)
        for (record& rec : per) rec = read_record<record>(r);
    else if (count != 0) invalid("wall records in a simulation without walls");
  }
  r.end_section(end, "WREC");

  end = r.section("INTG");
  {
    std::size_t first = SIZE_MAX;
    bool consistent = true;
    out.integrator.for_each_array([&](auto& a) {
      a = r.template array<typename std::remove_cvref_t<decltype(a)>::value_type>("integrator state");
      if (first == SIZE_MAX) first = a.size();
      consistent = consistent && a.size() == first && (a.empty() || a.size() == n);
    });
    if (!consistent) invalid("integrator state arrays do not match the particle count");
  }
  r.end_section(end, "INTG");

  end = r.section("XTRA");
  {
    const auto count = r.value<std::uint64_t>("extras count");
    if (count > r.remaining() / 16) invalid("extras count larger than the file");
    for (std::uint64_t q = 0; q < count; ++q) {
      auto name = r.string("extra name");
      xs.set(name, r.bytes("extra blob"));
    }
  }
  r.end_section(end, "XTRA");
  if (r.remaining() != 0) invalid("trailing bytes after the last section");

  // Neighbour list: the stored list itself, entry for entry, and the reference its rebuild
  // criterion compares against (cutoff and y-centre are the ones the original build derived from
  // the same radii, skin and box).
  out.nlist.skin = skin;
  out.nlist.reach = out.law_reach();
  if (!x_build.empty())
    out.nlist.restore({std::move(x_build), t_build, out.nlist.cutoff_max(out.parts)});
  out.nlist.offsets = std::move(offsets);
  out.nlist.partner = std::move(partner);
  out.nlist.image = std::move(image_);
  out.nlist.builds = static_cast<std::size_t>(builds);
  neighbor::pair_history_table<record> table;
  table.assign(std::move(entries));
  out.restore_history(table);
  if constexpr (!record::stores) out.records.assign(out.nlist.size(), record{});
  out.samples.assign(out.nlist.size(), {});
  if constexpr (Sim::n_walls > 0) out.wall_samples.assign(out.wall_records.size(), {});
  if (was_initialized) out.mark_initialized();

  sim = std::move(out);
  if (extras) *extras = std::move(xs);
}

/// Write a checkpoint of `sim` to `path` atomically (temporary file, then rename). Plain C stdio:
/// <fstream> and <filesystem> would cost every user TU half a second of compile time.
template <class Sim>
void save_checkpoint(const std::string& path, const Sim& sim, const checkpoint_extras& extras = {}) {
  const auto image = encode_checkpoint(sim, extras);
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw io_error("cannot open '" + tmp + "' for writing");
  const bool written = std::fwrite(image.data(), 1, image.size(), f) == image.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    std::remove(tmp.c_str());
    throw io_error("writing checkpoint '" + tmp + "' failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw io_error("cannot rename '" + tmp + "' to '" + path + "'");
}

/// Read the checkpoint at `path` into `sim` (and `extras`, when given). io_error on any problem;
/// the message names the file.
template <class Sim>
void load_checkpoint(const std::string& path, Sim& sim, checkpoint_extras* extras = nullptr) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw io_error("cannot open checkpoint '" + path + "'");
  std::vector<std::byte> raw;
  std::byte buf[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) raw.insert(raw.end(), buf, buf + got);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw io_error("reading checkpoint '" + path + "' failed");
  try {
    decode_checkpoint(std::span<const std::byte>(raw), sim, extras);
  } catch (const io_error& e) {
    throw io_error("checkpoint '" + path + "': " + e.what());
  }
}
template <class Sim>
void load_checkpoint(const std::string& path, Sim& sim, checkpoint_extras& extras) {
  load_checkpoint(path, sim, &extras);
}

}  // namespace rheodem::io
