// rheodem/core/eigen_interop.hpp — conversions between the hot-loop aggregates and Eigen.
// Templates (template <int = 0>) so that only the conversions a TU calls are instantiated
// (closure/flow_state.hpp; docs/performance.md, Compile time).
#pragma once

#include <Eigen/Core>

#include "rheodem/core/vec3.hpp"

namespace rheodem {

template <int = 0>
inline Eigen::Vector3d to_eigen(const vec3& v) { return {v.x, v.y, v.z}; }
template <int = 0>
inline vec3 from_eigen(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
template <int = 0>
inline Eigen::Matrix3d to_eigen(const mat3& t) {
  Eigen::Matrix3d e;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e(i, j) = t.m[i][j];
  return e;
}
template <int = 0>
inline mat3 from_eigen(const Eigen::Matrix3d& e) {
  mat3 t;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t.m[i][j] = e(i, j);
  return t;
}

}  // namespace rheodem
