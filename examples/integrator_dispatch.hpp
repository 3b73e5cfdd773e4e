// examples/integrator_dispatch.hpp — map the --integrator / --contact flags of the examples onto
// the compile-time policies (the one place where a run-time choice meets the templates).
#pragma once

#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "rheodem/contact/spring_dashpot.hpp"
#include "rheodem/integrate/all.hpp"

namespace rheodem::cli {

/// The --integrator choices: the names the integrators give themselves (integrate/all.hpp).
inline const std::vector<std::string> integrator_names = integrate::all::names();
inline const std::vector<std::string> contact_names{"linear", "hertz"};

/// Calls f.template operator()<Law, Integrator>() for the named integrator (velocity Verlet for
/// a name that is none of them; the command lines have checked it against integrator_names).
template <class Law, class F>
decltype(auto) dispatch_integrator(const std::string& integrator, F&& f) {
  using result = decltype(f.template operator()<Law, integrate::velocity_verlet>());
  if constexpr (std::is_void_v<result>) {
    if (!integrate::all::visit(integrator, [&]<class I>() { f.template operator()<Law, I>(); }))
      f.template operator()<Law, integrate::velocity_verlet>();
  } else {
    std::optional<result> out;
    if (!integrate::all::visit(integrator, [&]<class I>() { out.emplace(f.template operator()<Law, I>()); }))
      out.emplace(f.template operator()<Law, integrate::velocity_verlet>());
    result r = std::move(*out);  // by value: decltype(auto) of std::move(*out) would be a dangling result&&
    return r;
  }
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
