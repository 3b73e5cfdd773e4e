// rheodem/contact/detail/pair_kinematics.hpp — the pieces of a listed pair that the scalar body
// and the batched loop of contact/force_loop.hpp share, so the two cannot drift apart: the image
// table index, the branch vector and touching test, and the contact point's relative velocity
// over the step.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "rheodem/boundary/image.hpp"
#include "rheodem/contact/touching.hpp"
#include "rheodem/core/vec3.hpp"
#include "rheodem/neighbor/verlet_list.hpp"

namespace rheodem::contact::loop_detail {

/// Index of an image s ∈ {−2, …, 2}³ into a table of the step's 125 shifts. The neighbour build
/// guarantees |s| ≤ verlet_list::max_image (it rejects unwrapped positions).
inline constexpr int image_range = neighbor::verlet_list::max_image, image_side = 2 * image_range + 1;
inline int image_code(pair_image s) noexcept {
  return (s.sx + image_range) + image_side * ((s.sy + image_range) + image_side * (s.sz + image_range));
}

/// The image shifts of a step, looked up by image code (no int→double conversions per pair).
template <class Boundary>
std::array<vec3, image_side * image_side * image_side> image_shifts(const Boundary& box) {
  std::array<vec3, image_side * image_side * image_side> shift;
  for (int c = 0; c < image_side * image_side * image_side; ++c)
    shift[c] = box.image_shift(pair_image{static_cast<std::int8_t>(c % image_side - image_range),
                                          static_cast<std::int8_t>(c / image_side % image_side - image_range),
                                          static_cast<std::int8_t>(c / (image_side * image_side) - image_range)});
  return shift;
}

/// A listed pair as the force loop sees it: the branch vector r_ij = x_i − (x_j + image shift)
/// and the contact distance a_i + a_j. One definition for the scalar body and the batched loop's
/// pass A, so the two cannot drift apart.
struct listed_pair {
  vec3 r;
  double rsum;
  [[gnu::always_inline]] bool touching() const noexcept { return norm2(r) < rsum * rsum; }
};
[[gnu::always_inline]] inline listed_pair branch(const vec3& xi, double ai, const vec3* x, const double* radius,
                                                 const vec3* shift, const pair_image* image, std::uint32_t j,
                                                 std::uint32_t k) noexcept {
  return {xi - (x[j] + shift[image_code(image[k])]), ai + radius[j]};
}

/// The normal geometry of an overlapping listed pair: n, δ, d, the radii, m_eff and v_n from the
/// relative velocity v_ij (streaming included), as the scalar paths build it (the force loop's
/// scalar body, the packing's relaxation): one definition, so that their bits cannot drift apart.
[[gnu::always_inline]] inline geometry normal_geometry(const listed_pair& pair, double ai, double aj, double mi,
                                                       double mj, const vec3& vij) noexcept {
  const double rl = std::sqrt(norm2(pair.r)), inv_r = 1.0 / rl;
  geometry g;
  g.n = inv_r * pair.r;
  g.delta = pair.rsum - rl;
  g.d = pair.rsum;
  g.ai = ai;
  g.aj = aj;
  g.meff = mi * mj / (mi + mj);
  g.vn = dot(vij, g.n);
  return g;
}

/// Whether a listed pair interacts (contact/touching.hpp: overlapping, or held by its record
/// within the range of a law that reaches beyond contact).
template <class Law, class Record>
[[gnu::always_inline]] inline bool interacting(const listed_pair& pair, const Record& rec, const typename Law::params& p,
                                               double ai, double aj) noexcept {
  return pair_interacts<Law>(norm2(pair.r), pair.rsum, p, ai, aj, [&] { return rec.touching; });
}

/// The relative tangential velocity over the step, vt_step (contact/law.hpp), of the scalar paths:
/// from the drift velocities where the integrator keeps them apart (SeparateStep), else from the
/// evaluation velocities; under a streaming field its part is that of the mid-step separation.
/// cs: the relative drift velocity (the peculiar one under a field), s_ij: the contact points'
/// spin term a_i ω_i + a_j ω_j of the drift.
template <bool SeparateStep, class Flow>
[[gnu::always_inline]] inline vec3 step_tangential(const Flow& flow, const vec3& r, const vec3& n, double dt,
                                                   vec3 cs, const vec3& spin, const vec3& vt,
                                                   const vec3& c_eval) noexcept {
  if constexpr (SeparateStep) {
    if constexpr (Flow::active) cs += flow.relative_velocity(r - (0.5 * dt) * cs);
    return cs - dot(cs, n) * n - cross(spin, n);
  } else if constexpr (Flow::active) {
    // the drift velocities are those of the evaluation; only the streaming part changes: it is
    // that of the mid-step separation r − dt/2 (c_i − c_j)
    const vec3 dv = flow.relative_velocity((0.5 * dt) * c_eval);
    (void)cs, (void)spin;
    return vt - (dv - dot(dv, n) * n);
  } else {
    (void)flow, (void)r, (void)n, (void)dt, (void)cs, (void)spin, (void)c_eval;
    return vt;
  }
}

}  // namespace rheodem::contact::loop_detail
