// Running the example programs from the CLI tests: locate a binary (a missing one fails, never
// skips), run it and capture stdout, and drop the wall-clock keys from its JSON (the only keys
// allowed to differ between two runs of the same scene).
#pragma once

#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>

#include <sys/wait.h>

#ifndef RHEODEM_EXAMPLES_DIR
#define RHEODEM_EXAMPLES_DIR "../examples"
#endif

namespace rheodem::testing::cli {

inline std::string examples_dir() {
  if (const char* e = std::getenv("RHEODEM_EXAMPLES_DIR")) return e;
  return RHEODEM_EXAMPLES_DIR;
}

/// Run a command, return (exit status, stdout).
inline std::pair<int, std::string> run(const std::string& cmd) {
  std::string out;
  FILE* p = popen((cmd + " 2>/dev/null").c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// The JSON with the wall-clock keys removed.
inline std::string without_wall_clock(std::string json) {
  for (const std::string key : {"\"wall_seconds\":", "\"particle_steps_per_second\":"}) {
    const auto at = json.find(key);
    if (at == std::string::npos) continue;
    auto end = json.find_first_of(",}", at + key.size());
    json.erase(at, end - at);
  }
  return json;
}

/// The path of an example program; fails the test if it is not built.
inline std::string example(const std::string& program) {
  const std::string exe = examples_dir() + "/" + program;
  INFO("example binary " << exe);
  REQUIRE(std::filesystem::exists(exe));  // built with the tests (RHEODEM_BUILD_EXAMPLES): never skip
  return exe;
}

}  // namespace rheodem::testing::cli
