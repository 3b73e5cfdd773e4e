// The committed training states of validation/medium, read for the tests that pin a closure's
// default constants to a refit on them (test_chialvo_fit.cpp, test_op_closure.cpp).
#pragma once

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace rheodem::testing {

/// The rows of validation/medium/<file>, each a map from column name to value.
inline std::vector<std::map<std::string, double>> training_csv_rows(const char* file) {
  const std::filesystem::path path =
      std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "validation" / "medium" / file;
  std::ifstream in(path);
  REQUIRE_MESSAGE(in.good(), "cannot open ", path.string());
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::istringstream is(line);
    for (std::string c; std::getline(is, c, ',');) names.push_back(c);
  }
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(in, line)) {
    std::istringstream is(line);
    std::map<std::string, double> row;
    std::size_t k = 0;
    for (std::string c; std::getline(is, c, ',') && k < names.size(); ++k) row[names[k]] = std::stod(c);
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace rheodem::testing
