// rheodem/io/measure_json.hpp — writing measured means with their standard errors in the JSON of
// The examples' JSON: every mean `key` comes with `key_err`; a tensor is an object {xx, yy, zz, xy, xz, yz}
// and its error an object `key_err` with the same components.
#pragma once

#include <string>
#include <string_view>

#include "rheodem/io/json.hpp"
#include "rheodem/measure/time_average.hpp"

namespace rheodem::io {

inline void write_estimate(json_writer& j, std::string_view key, const measure::estimate& e) {
  j.value(key, e.value);
  j.value(std::string(key) + "_err", e.error);
}

inline void write_tensor(json_writer& j, std::string_view key, const measure::tensor_estimate& t) {
  j.begin_object(key);
  for (std::size_t k = 0; k < 6; ++k) j.value(measure::component_names[k], t[k].value);
  j.end_object();
  j.begin_object(std::string(key) + "_err");
  for (std::size_t k = 0; k < 6; ++k) j.value(measure::component_names[k], t[k].error);
  j.end_object();
}

inline void write_tensor(json_writer& j, std::string_view key, const mat3& t) {
  j.begin_object(key);
  for (std::size_t k = 0; k < 6; ++k) j.value(measure::component_names[k], t(measure::component_index[k][0], measure::component_index[k][1]));
  j.end_object();
}

/// All the stress parts and scalar means of a time average (the measurement keys of the examples' JSON).
inline void write_measurements(json_writer& j, const measure::time_average& avg) {
  for (auto p : measure::all_parts) write_tensor(j, measure::part_name(p), avg.stress(p));
  write_estimate(j, "pressure", avg.pressure());
  write_estimate(j, "shear_stress", avg.shear_stress());
  write_estimate(j, "mu_eff", avg.mu_eff());
  write_estimate(j, "temperature", avg.temperature());
  write_estimate(j, "rotational_temperature", avg.rotational_temperature());
  write_estimate(j, "order_parameter", avg.order_parameter());
  write_estimate(j, "coordination", avg.coordination());
}

/// Steady-state evidence of the averaging window: for the shear stress, pressure, temperature and
/// the enduring-contact count, the means of the two halves of the sampled series and
/// z = |m₂ − m₁| / SE(m₂ − m₁) (measure::steady_state; steady when z < 3).
inline void write_steady_state(json_writer& j, const measure::time_average& avg) {
  j.begin_object("steady_state");
  const auto one = [&](const char* key, std::span<const double> series) {
    const auto r = measure::steady_state(series);
    j.begin_object(key)
        .value("steady", r.steady)
        .value("z", r.z)
        .value("first_half", r.first_mean)
        .value("second_half", r.second_mean)
        .end_object();
  };
  one("shear_stress", avg.series(measure::quantity::shear_stress));
  one("pressure", avg.series(measure::quantity::pressure));
  one("temperature", avg.series(measure::quantity::temperature));
  one("enduring_contacts", avg.series(measure::quantity::enduring));
  j.end_object();
}

}  // namespace rheodem::io
