// tests/closure/printed.hpp — compare against a reference value as printed (in a thesis table, or
// by scripts/closure_reference_values.py).
// A number printed with k decimals pins the true value to ±½·10^−k, so that is the tolerance
// (plus 1e-12 relative for the round-off of our own evaluation): the tests are as tight as the
// reference tables allow, and no tighter than they can justify.
#pragma once

#include <cmath>
#include <string>

namespace rheodem_test {
inline double printed_tolerance(const std::string& s) {
  const auto dot = s.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(s.size() - dot - 1);
  return 0.5 * std::pow(10.0, -decimals);
}
inline bool matches_printed(double value, const std::string& printed) {
  const double ref = std::stod(printed);
  return std::abs(value - ref) <= printed_tolerance(printed) + 1e-12 * std::abs(ref);
}
}  // namespace rheodem_test
