// rheodem/closure/rop_compositions.hpp — the ROP model closed by a model for one of its parts
// (thesis §4.5.1, Fig. 4.6): the total stress from the ROP inverse (rop.hpp) of
//   ROP-KT : σ^f from the KTGF (ktgf.hpp) at the state's T, or at the PTE steady T;
//   ROP-FSM: σ^s from the FSM (fsm.hpp), reduced 4.33 form or full S&S form;
//   ROP-DEM: σ^f or σ^s measured in DEM.
// Eigen-using functions are templates (template <int Lazy = 0>), instantiated only where called: flow_state.hpp.
#pragma once

#include <Eigen/Core>

#include "rheodem/closure/flow_state.hpp"
#include "rheodem/closure/fsm.hpp"
#include "rheodem/closure/ktgf.hpp"
#include "rheodem/closure/pte.hpp"
#include "rheodem/closure/rop.hpp"

namespace rheodem::closure::rop {

struct composed {
  Eigen::Matrix3d total, fluid, solid;
  double T;  ///< temperature used (KT) or the state's (FSM)
};

/// ROP-KT at the state's temperature.
template <int Lazy = 0>
inline composed rop_kt(const lazy::type<flow_state, Lazy>& s, const ktgf::params& kt = {}) {
  composed c;
  c.fluid = ktgf::stress(s, kt);
  c.total = total_from_fluid(c.fluid, s.op);
  c.solid = c.total - c.fluid;
  c.T = s.T;
  return c;
}

/// ROP-KT at the PTE steady temperature (the thesis' flow chart, Fig. 4.6); state.T is ignored.
template <int Lazy = 0>
inline composed rop_kt_steady(const lazy::type<flow_state, Lazy>& s, const pte::options& o = {}) {
  return rop_kt(pte::with_steady_temperature(s, o), o.kt);
}

enum class fsm_form { reduced_4_33, full_ss2003 };

/// ROP-FSM: σ^s from the FSM, total from the solid-side inverse.
template <int Lazy = 0>
inline composed rop_fsm(const lazy::type<flow_state, Lazy>& s, const fsm::params& f = {}, fsm_form form = fsm_form::reduced_4_33) {
  composed c;
  c.solid = form == fsm_form::reduced_4_33 ? fsm::stress(s, f) : fsm::stress_full(s, f);
  c.total = total_from_solid(c.solid, s.op);
  c.fluid = c.total - c.solid;
  c.T = s.T;
  return c;
}

/// ROP-DEM: total stress from a measured fluidlike part at order parameter ρ.
template <int Lazy = 0>
inline lazy::mat3<Lazy> rop_dem_from_fluid(const lazy::mat3<Lazy>& fluid, double rho) { return total_from_fluid(fluid, rho); }
/// ROP-DEM: total stress from a measured solidlike part at order parameter ρ.
template <int Lazy = 0>
inline lazy::mat3<Lazy> rop_dem_from_solid(const lazy::mat3<Lazy>& solid, double rho) { return total_from_solid(solid, rho); }

}  // namespace rheodem::closure::rop
