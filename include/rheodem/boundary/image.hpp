// rheodem/boundary/image.hpp — which periodic image of j a neighbour-list pair refers to.
#pragma once

#include <cstdint>

namespace rheodem {

/// Image offsets per axis: the pair vector is r_ij = x_i − (x_j + shift(s)). Wrapped positions
/// need s ∈ {−1, 0, 1}, except along a sheared x, where the Lees–Edwards offset can make it ±2 at
/// the folding edge (neighbor::verlet_list::max_image = 2 bounds every listed pair).
struct pair_image {
  std::int8_t sx = 0, sy = 0, sz = 0;
  friend constexpr bool operator==(const pair_image&, const pair_image&) = default;
};

}  // namespace rheodem
