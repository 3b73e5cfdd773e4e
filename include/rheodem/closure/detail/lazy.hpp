// rheodem/closure/detail/lazy.hpp — Eigen types made dependent on a template parameter, so that
// the Eigen expressions in a closure's body are instantiated only where the closure is called.
//
// The closures' Eigen-using functions are templates (template <int Lazy = 0>, called as f(x))
// for compile time: a header-only library's inline bodies are compiled in every user's translation
// unit. A template alone is not enough, because an expression whose types do not depend on a
// template parameter is checked, and the Eigen class templates of its expression tree
// instantiated, where the template is defined. Written with these aliases (lazy::mat3<Lazy> is
// Eigen::Matrix3d, lazy::type<flow_state, Lazy> is flow_state) the expressions depend on Lazy, and
// a TU that includes the closures without calling them skips that work: 1 s of the 3.4 s that
// closure/closure.hpp cost (docs/performance.md, Compile time). Lazy is never deduced: it takes its
// default, so calls and overloads are as with the plain types.
#pragma once

#include <type_traits>

#include <Eigen/Core>

namespace rheodem::closure::lazy {

/// T, named through a template parameter D (a type): dependent on it, whatever T is.
template <class T, class D>
struct dependent_on {
  using type = T;
};
/// For a function template on a type (a solver on its model's type).
template <class T, class D>
using type_for = typename dependent_on<T, D>::type;
/// For the closures' template <int Lazy = 0> functions.
template <class T, int D>
using type = type_for<T, std::integral_constant<int, D>>;

template <int D>
using mat3 = type<Eigen::Matrix3d, D>;
template <int D>
using vec3 = type<Eigen::Vector3d, D>;
template <int D>
using vecx = type<Eigen::VectorXd, D>;
template <int D>
using matx = type<Eigen::MatrixXd, D>;

}  // namespace rheodem::closure::lazy
