// rheodem/core/message.hpp — building error messages without <sstream>.
//
// The library's messages name parameters, values and ranges; they were built with
// std::ostringstream, whose header (with <ios> and locales) is among the most expensive a
// header-only library can make every user TU parse (docs/performance.md, compile time). This
// builder formats the same way for what the messages need: strings, characters, integers in
// decimal (or hexadecimal through hex()), and floating point as an ostream does by default, i.e.
// %g with 6 significant digits (or precision(p)).
#pragma once

#include <concepts>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <type_traits>

namespace rheodem::detail {

/// An unsigned integer to be written in hexadecimal (as `std::hex` would).
struct hex_value {
  std::uint64_t v;
};
inline hex_value hex(std::uint64_t v) noexcept { return {v}; }

// Its appenders are cold and out of line: a message is built where something has failed, and
// each `os << a << b` chain then compiles to calls, not to inlined string growth (≈ 5 % of the
// instructions g++ spends on a TU that runs a scene: docs/performance.md, Compile time).
class message_builder {
public:
  void precision(int p) noexcept { precision_ = p; }
  [[gnu::cold, gnu::noinline]] message_builder& operator<<(std::string_view s) {
    s_ += s;
    return *this;
  }
  message_builder& operator<<(const char* s) { return *this << std::string_view(s); }
  message_builder& operator<<(const std::string& s) { return *this << std::string_view(s); }
  [[gnu::cold, gnu::noinline]] message_builder& operator<<(char c) {
    s_ += c;
    return *this;
  }
  message_builder& operator<<(bool b) { return *this << (b ? '1' : '0'); }
  template <std::integral I>
    requires(!std::is_same_v<I, bool> && !std::is_same_v<I, char>)
  message_builder& operator<<(I v) {
    // (one formatter per signedness, not one per integer type: every user TU compiles them)
    if constexpr (std::is_signed_v<I>) return append_integer(static_cast<long long>(v));
    else return append_integer(static_cast<unsigned long long>(v));
  }
  template <std::floating_point F>
  message_builder& operator<<(F v) {
    return format_real(static_cast<double>(v));
  }
  [[gnu::cold, gnu::noinline]] message_builder& operator<<(hex_value h) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%llx", static_cast<unsigned long long>(h.v));
    s_ += buf;
    return *this;
  }
  const std::string& str() const noexcept { return s_; }

private:
  [[gnu::cold, gnu::noinline]] message_builder& append_integer(long long v) {
    s_ += std::to_string(v);
    return *this;
  }
  [[gnu::cold, gnu::noinline]] message_builder& append_integer(unsigned long long v) {
    s_ += std::to_string(v);
    return *this;
  }
  [[gnu::cold, gnu::noinline]] message_builder& format_real(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", precision_, v);
    s_ += buf;
    return *this;
  }
  std::string s_;
  int precision_ = 6;
};

}  // namespace rheodem::detail
