// rheodem/core/error.hpp — the library's exception types.
//
// Every check in rheodem throws one of these, with a message that names the parameter, the value
// it had and the range it must lie in, so that a user never has to guess (and never gets a
// silent NaN). All derive from rheodem::error, itself a std::runtime_error.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "rheodem/core/message.hpp"

namespace rheodem {

/// Base of every exception the library throws.
class error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A parameter outside its valid domain (physical or numerical).
class domain_error : public error {
public:
  domain_error(std::string_view parameter, double value, std::string_view valid_range)
      : error(make_message(parameter, value, valid_range)), parameter_(parameter) {}
  const std::string& parameter() const noexcept { return parameter_; }

private:
  static std::string make_message(std::string_view p, double v, std::string_view range) {
    rheodem::detail::message_builder os;
    os.precision(10);
    os << "invalid " << p << " = " << v << ": must be " << range;
    return os.str();
  }
  std::string parameter_;
};

/// A set-up that cannot work (box too small for the cutoff, particles overlapping walls, ...).
class configuration_error : public error {
public:
  using error::error;
};

/// The time integration blew up: non-finite values, runaway overlap, energy explosion.
class instability_error : public error {
public:
  using error::error;
};

/// A file could not be read or written, or its content is malformed / corrupted / truncated.
class io_error : public error {
public:
  using error::error;
};

/// An iterative solver did not converge (the result is never returned silently).
class convergence_error : public error {
public:
  using error::error;
};

namespace detail {
/// The throw of the range checks below, out of line and cold: every validated parameter inlines
/// only its comparisons, not the message building (a user TU compiles the checks of every
/// parameter it sets; docs/performance.md, Compile time).
[[noreturn, gnu::cold, gnu::noinline]] inline void throw_out_of_range(std::string_view name, double v, double lo,
                                                                     double hi, char open, char close) {
  rheodem::detail::message_builder os;
  os << "in " << open << lo << ", " << hi << close;
  throw domain_error(name, v, os.str());
}
[[noreturn, gnu::cold, gnu::noinline]] inline void throw_domain(std::string_view name, double v,
                                                               std::string_view range) {
  throw domain_error(name, v, range);
}
inline void require_finite(std::string_view name, double v) {
  if (!std::isfinite(v)) throw_domain(name, v, "finite");
}
/// lo < v < hi (open interval).
inline void require_open(std::string_view name, double v, double lo, double hi) {
  require_finite(name, v);
  if (!(v > lo && v < hi)) throw_out_of_range(name, v, lo, hi, '(', ')');
}
/// lo <= v <= hi (closed interval).
inline void require_closed(std::string_view name, double v, double lo, double hi) {
  require_finite(name, v);
  if (!(v >= lo && v <= hi)) throw_out_of_range(name, v, lo, hi, '[', ']');
}
/// lo < v <= hi.
inline void require_half_open(std::string_view name, double v, double lo, double hi) {
  require_finite(name, v);
  if (!(v > lo && v <= hi)) throw_out_of_range(name, v, lo, hi, '(', ']');
}
inline void require_positive(std::string_view name, double v) {
  require_finite(name, v);
  if (!(v > 0)) throw_domain(name, v, "> 0");
}
inline void require_non_negative(std::string_view name, double v) {
  require_finite(name, v);
  if (!(v >= 0)) throw_domain(name, v, ">= 0");
}
}  // namespace detail

}  // namespace rheodem
