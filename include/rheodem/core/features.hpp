// rheodem/core/features.hpp — what a scene has, fixed at compile time: the number of plane walls,
// gravity, external damping (A.7), contact-age tracking (the order parameter's t*) and per-pass
// timing. What a scene does not have costs it nothing: the simulation compiles the wall loop, the
// gravity add, the damping term, the age bookkeeping and the clock reads out (docs/performance.md,
// skipping what a scene does not need).
//
// Spelled with designated initializers, so a scene names what it has and the rest keeps its
// default: features<scene_features{.walls = 3, .gravity = true}>. GCC also takes the short form
// features<{.walls = 3, .gravity = true}>; Clang 14 needs the type named.
#pragma once

#include <cstddef>

namespace rheodem {

/// The compile-time features of a scene, as a value (a structural type, so it can be a template
/// argument).
struct scene_features {
  std::size_t walls = 0;          // plane walls (boundary/plane_wall.hpp)
  bool gravity = false;           // a uniform body force m g
  bool external_damping = false;  // −b v on every particle (A.7)
  bool track_age = true;          // contact ages: the order parameter's "enduring" contacts
  bool timing = false;            // time each pass of a step into sim.timers (core/step_timers.hpp)
  constexpr bool operator==(const scene_features&) const = default;
};

/// The features as the simulation reads them: features<scene_features{.walls = 3, .gravity = true}>
/// (GCC also takes features<{.walls = 3, .gravity = true}>); features<> is a bare periodic scene
/// with age tracking.
template <scene_features F = scene_features{}>
struct features {
  static constexpr scene_features value = F;
  static constexpr std::size_t walls = F.walls;
  static constexpr bool gravity = F.gravity;
  static constexpr bool external_damping = F.external_damping;
  static constexpr bool track_age = F.track_age;
  static constexpr bool timing = F.timing;
};

}  // namespace rheodem
