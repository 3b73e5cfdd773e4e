// rheodem/closure/closure.hpp — umbrella header of the constitutive closures (docs/physics.md,
// Constitutive closures; API in docs/closures_api.md).
#pragma once

#include "rheodem/closure/flow_state.hpp"
#include "rheodem/closure/radial_distribution.hpp"
#include "rheodem/closure/ktgf.hpp"
#include "rheodem/closure/pte.hpp"
#include "rheodem/closure/rop.hpp"
#include "rheodem/closure/rop_compositions.hpp"
#include "rheodem/closure/gao_objective.hpp"
#include "rheodem/closure/fit.hpp"
#include "rheodem/closure/fsm.hpp"
#include "rheodem/closure/losert.hpp"
#include "rheodem/closure/mu_i.hpp"
#include "rheodem/closure/chialvo_sundaresan.hpp"
#include "rheodem/closure/chialvo_fit.hpp"
#include "rheodem/closure/mu_i_fit.hpp"
#include "rheodem/closure/order_parameter_closure.hpp"
#include "rheodem/closure/order_parameter_closure_fit.hpp"
