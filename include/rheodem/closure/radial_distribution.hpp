// rheodem/closure/radial_distribution.hpp — radial distribution function at contact g0(ν)
// (docs/physics.md). The thesis' Eq. 4.21 (Sinclair–Jackson form) is the default; the others are
// selectable for comparison. Every variant diverges at its own packing limit and throws there.
#pragma once

#include <cmath>
#include <string>

#include "rheodem/core/error.hpp"

namespace rheodem::closure {

enum class g0_model {
  thesis_4_21,        ///< 1/[1 − (ν/ν_max)^{1/3}]            (thesis 4.21; OpenFOAM SinclairJackson)
  carnahan_starling,  ///< (1 − ν/2)/(1 − ν)³                 (diverges only at ν = 1)
  lun_savage,         ///< (1 − ν/ν_max)^{−2.5 ν_max}
  chialvo_sundaresan  ///< CS + 0.58 ν²/(φ_c − ν)^{3/2}       (Chialvo & Sundaresan 2013 Eq. 31)
};

/// Selects a g0 variant and its packing limit.
struct radial_distribution {
  g0_model model = g0_model::thesis_4_21;
  double nu_max = 0.65;  ///< packing limit ν_max; for chialvo_sundaresan it is the jamming φ_c

  /// Upper end of the open domain (0, limit) of ν.
  double limit() const noexcept { return model == g0_model::carnahan_starling ? 1.0 : nu_max; }

  /// g0(ν); throws domain_error for ν ∉ [0, limit) or ν_max ∉ (0, 1).
  double operator()(double nu) const {
    rheodem::detail::require_open("nu_max", nu_max, 0.0, 1.0);
    const double lim = limit();
    rheodem::detail::require_finite("nu", nu);
    if (!(nu >= 0.0 && nu < lim)) {
      throw domain_error("nu", nu, "in [0, " + std::to_string(lim) + ") (g0 diverges at the packing limit)");
    }
    switch (model) {
      case g0_model::thesis_4_21: return 1.0 / (1.0 - std::cbrt(nu / nu_max));
      case g0_model::carnahan_starling: return carnahan_starling(nu);
      case g0_model::lun_savage: return std::pow(1.0 - nu / nu_max, -2.5 * nu_max);
      case g0_model::chialvo_sundaresan:
        return carnahan_starling(nu) + 0.58 * nu * nu / std::pow(nu_max - nu, 1.5);
    }
    return 0.0;  // unreachable: every enumerator is handled above
  }

private:
  static double carnahan_starling(double nu) noexcept {
    const double q = 1.0 - nu;
    return (1.0 - 0.5 * nu) / (q * q * q);
  }
};

}  // namespace rheodem::closure
