// rheodem/boundary/boundary.hpp — what a boundary is: the box the particles live in, its
// periodic images and the streaming velocity field it imposes. A boundary provides
//   periodic (std::array<bool, 3>), name     which axes are periodic; its name in reports
//   sheared                                  whether it imposes a streaming field u(x) that the
//                                            integrators' SLLOD terms follow (integrate/sllod.hpp)
//   lo, hi, length(), volume()               the box
//   image_shift(pair_image)                  the displacement of a periodic image (the force loop
//                                            tabulates them per step)
//   relative_streaming_velocity(r)           u(x_i) − u(x_j') for the pair vector r: the part of
//                                            the relative velocity the boundary imposes
//   shear_rate(); streaming_velocity(y)      the field's rate; the field itself u_x(y), where
//                                            sheared (the SLLOD terms read it)
//   velocity_gradient()                      ∇u as a tensor, for measurements and other flows
//   wrap(x, v)                               map a particle back into the box (and change its
//                                            peculiar velocity, if an image moves)
//   advance(dt), on_rebuild()                its own state over a step; at each list rebuild
//   affine_displacement(x), pair_deformation(Δy)  the rebuild criterion's terms: how far the
//                                            field has carried a particle, and a pair's relative
//                                            displacement, since the last rebuild
//   for_each_field(f)                        its state by name, for checkpoints
// The orthogonal box (boundary/periodic_box.hpp) and Lees–Edwards (boundary/lees_edwards.hpp)
// are the two the library has; a user's boundary is checked against this at composition.
#pragma once

#include <array>
#include <concepts>

#include "rheodem/boundary/image.hpp"
#include "rheodem/core/vec3.hpp"

namespace rheodem::boundary {

template <class B>
concept boundary = requires(B b, const B& cb, vec3 x, vec3 v, pair_image s, double h) {
  { B::periodic } -> std::convertible_to<std::array<bool, 3>>;
  { B::sheared } -> std::convertible_to<bool>;
  { B::name } -> std::convertible_to<const char*>;
  { cb.lo } -> std::convertible_to<vec3>;
  { cb.hi } -> std::convertible_to<vec3>;
  { cb.length() } -> std::convertible_to<vec3>;
  { cb.volume() } -> std::convertible_to<double>;
  { cb.image_shift(s) } -> std::convertible_to<vec3>;
  { cb.relative_streaming_velocity(x) } -> std::convertible_to<vec3>;
  { cb.shear_rate() } -> std::convertible_to<double>;
  cb.velocity_gradient();
  cb.wrap(x, v);
  b.advance(h);
  b.on_rebuild();
  { cb.affine_displacement(x) } -> std::convertible_to<vec3>;
  { cb.pair_deformation(h) } -> std::convertible_to<double>;
  b.for_each_field([](const char*, auto&) {});
};

}  // namespace rheodem::boundary
