// rheodem/io/detail/paths.hpp — the one path computation the writers need (a file's name relative
// to the folder of the collection that lists it, as ParaView resolves a .pvd's entries), done
// lexically on '/'-separated paths. <filesystem> did it in two calls but costs every TU that
// includes it about 0.7 s of compile time (docs/performance.md, Compile time), and the umbrella
// header includes the writers.
#pragma once

#include <string>
#include <vector>

#if __has_include(<unistd.h>)
#include <unistd.h>
#define RHEODEM_HAS_GETCWD 1
#else
#define RHEODEM_HAS_GETCWD 0
#endif

namespace rheodem::io::detail {

/// The components of `path` made absolute (against the working directory) and lexically normal:
/// no empty or "." components, "x/.." removed, ".." at the root dropped. False if the working
/// directory is unknown.
inline bool absolute_components(const std::string& path, std::vector<std::string>& out) {
  std::string full = path;
  if (full.empty() || full[0] != '/') {
#if RHEODEM_HAS_GETCWD
    std::vector<char> buf(4096);
    while (!::getcwd(buf.data(), buf.size())) {
      if (buf.size() > (1u << 20)) return false;
      buf.resize(2 * buf.size());
    }
    full = std::string(buf.data()) + "/" + full;
#else
    return false;
#endif
  }
  out.clear();
  std::size_t b = 0;
  while (b <= full.size()) {
    std::size_t e = full.find('/', b);
    if (e == std::string::npos) e = full.size();
    const std::string part = full.substr(b, e - b);
    if (part == "..") {
      if (!out.empty()) out.pop_back();
    } else if (!part.empty() && part != ".") {
      out.push_back(part);
    }
    b = e + 1;
  }
  return true;
}

/// `file` relative to the folder that holds `listing` (e.g. "frames/run_000002.vtp" or
/// "../a.vtp"); `file` unchanged if the working directory cannot be read.
inline std::string relative_to_folder_of(const std::string& file, const std::string& listing) {
  std::vector<std::string> dir, f;
  if (!absolute_components(listing, dir) || !absolute_components(file, f)) return file;
  if (!dir.empty()) dir.pop_back();  // the listing's folder
  std::size_t common = 0;
  while (common < dir.size() && common < f.size() && dir[common] == f[common]) ++common;
  std::string rel;
  for (std::size_t k = common; k < dir.size(); ++k) rel += "../";
  for (std::size_t k = common; k < f.size(); ++k) rel += f[k] + (k + 1 < f.size() ? "/" : "");
  if (rel.empty()) return ".";
  if (rel.back() == '/') rel.pop_back();
  return rel;
}

}  // namespace rheodem::io::detail
