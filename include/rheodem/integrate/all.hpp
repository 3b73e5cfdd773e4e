// rheodem/integrate/all.hpp — the library's integrators as one list: the examples' --integrator
// choices are read from it (examples/integrator_dispatch.hpp). A user's integrator needs none
// of this (it is a template argument of simulation); adding one here makes it a choice of the
// example programs.
#pragma once

#include "rheodem/integrate/gear.hpp"
#include "rheodem/integrate/integrator.hpp"
#include "rheodem/integrate/leapfrog.hpp"
#include "rheodem/integrate/symplectic_euler.hpp"
#include "rheodem/integrate/velocity_verlet.hpp"

namespace rheodem::integrate {

using all = integrator_list<velocity_verlet, leapfrog, gear, symplectic_euler>;

static_assert(integrator<velocity_verlet> && integrator<leapfrog> && integrator<gear> && integrator<symplectic_euler>);

}  // namespace rheodem::integrate
