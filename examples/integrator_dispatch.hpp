// examples/integrator_dispatch.hpp — map the --integrator / --contact flags of the examples onto
// the compile-time policies (the one place where a run-time choice meets the templates).
#pragma once

#include <string>

#include "rheodem/contact/spring_dashpot.hpp"
#include "rheodem/integrate/gear.hpp"
#include "rheodem/integrate/leapfrog.hpp"
#include "rheodem/integrate/symplectic_euler.hpp"
#include "rheodem/integrate/velocity_verlet.hpp"

namespace rheodem::cli {

inline const std::vector<std::string> integrator_names{"velocity_verlet", "leapfrog", "gear", "symplectic_euler"};
inline const std::vector<std::string> contact_names{"linear", "hertz"};

/// Calls f.template operator()<Law, Integrator>() for the named integrator.
template <class Law, class F>
decltype(auto) dispatch_integrator(const std::string& integrator, F&& f) {
  if (integrator == "leapfrog") return f.template operator()<Law, integrate::leapfrog>();
  if (integrator == "gear") return f.template operator()<Law, integrate::gear>();
  if (integrator == "symplectic_euler") return f.template operator()<Law, integrate::symplectic_euler>();
  return f.template operator()<Law, integrate::velocity_verlet>();
}

/// Calls f.template operator()<Law, Integrator>() for the named pair (the spring–dashpot laws).
template <bool Frictional = true, class F>
decltype(auto) dispatch(const std::string& contact, const std::string& integrator, F&& f) {
  auto with_law = [&]<class Law>() -> decltype(auto) { return dispatch_integrator<Law>(integrator, f); };
  using linear = contact::spring_dashpot<contact::linear_shape, Frictional>;
  using hertz = contact::spring_dashpot<contact::hertz_shape, Frictional>;
  if (contact == "hertz") return with_law.template operator()<hertz>();
  return with_law.template operator()<linear>();
}

}  // namespace rheodem::cli
