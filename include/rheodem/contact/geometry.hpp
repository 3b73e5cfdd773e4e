// rheodem/contact/geometry.hpp — what the force loop computes once per touching pair and hands
// to a contact law (Appendix A, Eqs. A.1–A.3). Laws never see particle indices or images.
#pragma once

#include "rheodem/core/vec3.hpp"

namespace rheodem::contact {

struct geometry {
  vec3 n;          // unit normal n_ij = r_ij / |r_ij|, pointing from j to i
  double delta;    // overlap δ = a_i + a_j − |r_ij| > 0 (A.1)
  double d;        // a_i + a_j: the length in f(δ/d); the diameter for equal spheres
  double meff;     // m_i m_j / (m_i + m_j); m_i for an infinite-mass wall
  double vn;       // v_ij · n (negative while approaching)
  vec3 vt;         // relative tangential velocity at the contact point (A.3), as the damping sees it
  vec3 vt_step;    // the same over the step: the history advances by dt · vt_step (see below)
};
// vt and vt_step differ where the integrator's force evaluation sees other velocities than its
// drift (leapfrog and Gear see predicted end-of-step velocities; the history must follow the
// relative displacement over the step, i.e. the drift velocities), and under shear, where the
// relative streaming velocity over the step is that of the mid-step separation.

/// Normal and tangential parts of the force on i, kept apart because the stress split and the
/// energy audit need them separately.
struct force_pair {
  vec3 fn;
  vec3 ft;
  bool stuck = false;  // untruncated |F_t| < μ|F_n| (a contact is stuck, else sliding)
};

}  // namespace rheodem::contact
