// rheodem/neighbor/cell_grid.hpp — a uniform grid of cells at least one cutoff wide, with the
// particles binned by a stable counting sort (so the binning, and everything built from it, is
// independent of thread count).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "rheodem/core/error.hpp"
#include "rheodem/core/message.hpp"
#include "rheodem/core/vec3.hpp"

namespace rheodem::neighbor {

/// The part of the box a neighbour grid covers, axis by axis. Along an axis with a window the
/// cells span [lo, hi) only (non-periodic), and every particle is binned at its image inside it;
/// along the others they span the box. A distributed run's rank sets it to its sub-box grown by
/// the ghost cutoff (parallel::grid_domain::list_window), so that its grid, and the work and
/// memory of every build, scale with what the rank holds, not with the whole box. The listed
/// pairs do not depend on it: which pairs and images are listed is decided from the particles'
/// own positions, the grid only proposes the candidates.
struct list_window {
  std::array<bool, 3> active{false, false, false};
  vec3 lo{}, hi{};
  bool any() const noexcept { return active[0] || active[1] || active[2]; }
};

struct cell_grid {
  std::array<int, 3> n{1, 1, 1};
  vec3 lo{}, size{1, 1, 1};
  std::vector<std::uint32_t> start;  // CSR over cells: particles of cell c are
  std::vector<std::uint32_t> items;  // items[start[c] .. start[c+1])
  std::vector<std::uint32_t> cell_of_particle;

  /// Lay out cells of width ≥ cutoff over [lo, hi). A periodic axis with room for fewer than 3
  /// cells (a narrow box: the 27-cell search would see a neighbour cell twice) gets a single cell:
  /// every particle is then a candidate along it and the list takes each image within the cutoff
  /// (two images of the same partner where the box is narrower than 2 cutoffs). The box must be
  /// at least one cutoff wide, so that no sphere reaches its own image.
  void layout(const vec3& lo_, const vec3& hi_, const std::array<bool, 3>& periodic, double cutoff) {
    lo = lo_;
    for (int a = 0; a < 3; ++a) {
      const double L = hi_[a] - lo_[a];
      int k = static_cast<int>(std::floor(L / cutoff));
      if (periodic[a] && k < 3) {
        if (!(L >= cutoff)) {
          rheodem::detail::message_builder os;
          os << "periodic box length along axis " << "xyz"[a] << " = " << L
             << " is too small: it must be at least one neighbour cutoff (" << cutoff
             << "), or a sphere could reach its own periodic image";
          throw configuration_error(os.str());
        }
        k = 1;
      }
      k = std::clamp(k, 1, 1 << 10);
      n[a] = k;
      size[a] = L / k;
    }
  }
  /// One cell along axis a (a Lees–Edwards box with a single cell along y searches all of x: the
  /// sliding images do not line up with the x cells).
  void collapse(int a, const vec3& hi_) noexcept {
    n[a] = 1;
    size[a] = hi_[a] - lo[a];
  }

  int index_along(int a, double x) const noexcept {
    const int c = static_cast<int>(std::floor((x - lo[a]) / size[a]));
    return std::clamp(c, 0, n[a] - 1);
  }
  std::uint32_t linear(int cx, int cy, int cz) const noexcept {
    return static_cast<std::uint32_t>((cz * n[1] + cy) * n[0] + cx);
  }
  std::size_t count() const noexcept { return std::size_t(n[0]) * n[1] * n[2]; }

  void bin(const std::vector<vec3>& x) {
    const std::size_t np = x.size(), nc = count();
    cell_of_particle.resize(np);
    start.assign(nc + 1, 0);
    for (std::size_t i = 0; i < np; ++i) {
      const auto c = linear(index_along(0, x[i].x), index_along(1, x[i].y), index_along(2, x[i].z));
      cell_of_particle[i] = c;
      ++start[c + 1];
    }
    for (std::size_t c = 0; c < nc; ++c) start[c + 1] += start[c];
    items.resize(np);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < np; ++i) items[fill[cell_of_particle[i]]++] = static_cast<std::uint32_t>(i);
  }
};

}  // namespace rheodem::neighbor
