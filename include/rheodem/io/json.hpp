// rheodem/io/json.hpp — a tiny streaming JSON writer for results (the examples' --json output).
//
// Results are flat-ish objects of numbers, strings, arrays and nested objects; this writer emits
// them with full double precision (17 significant digits, so values round-trip) and never writes
// NaN/Inf (JSON has no such literals: they become null, and the caller is expected to have
// refused non-finite results earlier).
#pragma once

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace rheodem::io {

class json_writer {
public:
  explicit json_writer(std::ostream& os) : os_(os) {}

  json_writer& begin_object(std::string_view key = {}) { open(key, '{'); return *this; }
  json_writer& end_object() { close('}'); return *this; }
  json_writer& begin_array(std::string_view key = {}) { open(key, '['); return *this; }
  json_writer& end_array() { close(']'); return *this; }

  json_writer& value(std::string_view key, double v) { prefix(key); number(v); return *this; }
  json_writer& value(std::string_view key, long long v) { prefix(key); os_ << v; return *this; }
  json_writer& value(std::string_view key, int v) { return value(key, static_cast<long long>(v)); }
  json_writer& value(std::string_view key, std::size_t v) { prefix(key); os_ << v; return *this; }
  json_writer& value(std::string_view key, bool v) { prefix(key); os_ << (v ? "true" : "false"); return *this; }
  json_writer& value(std::string_view key, std::string_view v) { prefix(key); string(v); return *this; }
  json_writer& value(std::string_view key, const char* v) { return value(key, std::string_view(v)); }
  json_writer& null(std::string_view key) { prefix(key); os_ << "null"; return *this; }
  json_writer& array(std::string_view key, const std::vector<double>& v) {
    begin_array(key);
    for (double x : v) { prefix({}); number(x); }
    return end_array();
  }
  /// Element of an enclosing array.
  json_writer& element(double v) { prefix({}); number(v); return *this; }

private:
  void number(double v) {
    if (!std::isfinite(v)) { os_ << "null"; return; }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    os_ << buf;
  }
  void string(std::string_view s) {
    os_ << '"';
    for (char c : s) {
      switch (c) {
        case '"': os_ << "\\\""; break;
        case '\\': os_ << "\\\\"; break;
        case '\n': os_ << "\\n"; break;
        case '\t': os_ << "\\t"; break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            os_ << buf;
          } else {
            os_ << c;
          }
      }
    }
    os_ << '"';
  }
  void prefix(std::string_view key) {
    if (!first_.empty()) {
      if (!first_.back()) os_ << ',';
      first_.back() = false;
    }
    if (!key.empty()) { string(key); os_ << ':'; }
  }
  void open(std::string_view key, char c) { prefix(key); os_ << c; first_.push_back(true); }
  void close(char c) { first_.pop_back(); os_ << c; if (first_.empty()) os_ << '\n'; }

  std::ostream& os_;
  std::vector<bool> first_;
};

}  // namespace rheodem::io
