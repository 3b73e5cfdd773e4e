// rheodem/measure/time_average.hpp — time averages of sampled snapshots with standard errors.
//
// Box quantities are kept as time series (one value per sample) so that their errors come from
// blocking (measure/block_average.hpp) and a steady-state test can be run on any of them.
// Ratios — the order parameter ρ = Σ Z_s / Σ Z (4.1) and μ_eff = τ̄ / σ̄_yy — are ratios of
// means with delta-method errors. Slab profiles are kept as running sums of region_state, so a
// profile value is a space–time mean and the per-slab ρ is again a ratio of sums.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "rheodem/measure/block_average.hpp"
#include "rheodem/measure/snapshot.hpp"

namespace rheodem::measure {

/// Which stress of a stress_parts.
enum class part { total, kinetic, contact, solidlike, fluidlike };
inline constexpr std::array<part, 5> all_parts{part::total, part::kinetic, part::contact, part::solidlike, part::fluidlike};
inline constexpr const char* part_name(part p) noexcept {
  constexpr const char* names[] = {"stress", "stress_kinetic", "stress_contact", "stress_solidlike", "stress_fluidlike"};
  return names[static_cast<int>(p)];
}
inline mat3 select(const stress_parts& s, part p) noexcept {
  switch (p) {
    case part::kinetic: return s.kinetic;
    case part::contact: return s.contact;
    case part::solidlike: return s.solidlike();
    case part::fluidlike: return s.fluidlike();
    default: return s.total();
  }
}

/// The six components reported for a tensor: xx, yy, zz, xy, xz, yz (σ_ab = element (a, b); the
/// contact stress of frictional contacts is not exactly symmetric, see docs/measurements.md).
inline constexpr std::array<const char*, 6> component_names{"xx", "yy", "zz", "xy", "xz", "yz"};
inline constexpr std::array<std::array<int, 2>, 6> component_index{{{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}}};

struct tensor_estimate {
  std::array<estimate, 6> c;  // in component_names order
  const estimate& operator[](std::size_t k) const noexcept { return c[k]; }
};

/// Scalar series kept per sample.
enum class quantity : std::size_t {
  pressure, shear_stress, temperature, rotational_temperature, coordination, contacts, enduring,
  solid_fraction, count_
};

class time_average {
public:
  static constexpr std::size_t n_scalars = static_cast<std::size_t>(quantity::count_);

  void add(const snapshot& s) {
    const auto& b = s.box;
    for (part p : all_parts) {
      const mat3 t = select(b.stress, p);
      for (std::size_t k = 0; k < 6; ++k)
        append(tensor_[static_cast<std::size_t>(p)][k], t(component_index[k][0], component_index[k][1]));
    }
    const mat3 tot = b.stress.total();
    push(quantity::pressure, measure::pressure(tot));
    push(quantity::shear_stress, measure::shear_stress(tot));
    push(quantity::temperature, b.temperature());
    push(quantity::rotational_temperature, b.rotational_temperature());
    push(quantity::coordination, b.coordination());
    push(quantity::contacts, b.contacts);
    push(quantity::enduring, b.enduring);
    push(quantity::solid_fraction, b.solid_fraction());
    if (profile_.size() != s.slab.size()) profile_.assign(s.slab.size(), region_state{});
    for (std::size_t k = 0; k < s.slab.size(); ++k) profile_[k] += s.slab[k];
    ++n_;
  }

  std::size_t samples() const noexcept { return n_; }
  void clear() { *this = time_average{}; }

  /// The series of a scalar (one value per sample, in sampling order).
  std::span<const double> series(quantity q) const noexcept { return scalar_[static_cast<std::size_t>(q)]; }
  /// The series of component k (component_names order) of a stress part.
  std::span<const double> series(part p, std::size_t k) const noexcept { return tensor_[static_cast<std::size_t>(p)][k]; }

  tensor_estimate stress(part p) const {
    tensor_estimate t;
    for (std::size_t k = 0; k < 6; ++k) t.c[k] = mean_with_error(series(p, k));
    return t;
  }
  estimate mean(quantity q) const { return mean_with_error(series(q)); }
  estimate pressure() const { return mean(quantity::pressure); }
  estimate shear_stress() const { return mean(quantity::shear_stress); }
  estimate temperature() const { return mean(quantity::temperature); }
  estimate rotational_temperature() const { return mean(quantity::rotational_temperature); }
  estimate coordination() const { return mean(quantity::coordination); }
  /// ν = solid volume / region volume (it varies in a pressure-controlled box).
  estimate solid_fraction() const { return mean(quantity::solid_fraction); }
  /// ρ = Σ Z_s / Σ Z over all samples (4.1).
  estimate order_parameter() const { return ratio_of_means(series(quantity::enduring), series(quantity::contacts)); }
  /// μ_eff = τ̄ / σ̄_yy.
  estimate mu_eff() const { return ratio_of_means(series(quantity::shear_stress), series(part::total, 1)); }

  /// Time-mean of each slab (every field divided by the number of samples). Its
  /// order_parameter() is the space–time ratio Σ Z_s / Σ Z of the slab.
  std::vector<region_state> profile() const {
    std::vector<region_state> out = profile_;
    if (n_ > 0)
      for (auto& r : out) r *= 1.0 / static_cast<double>(n_);
    return out;
  }

  /// The whole state by name (core/fields.hpp): every stored array, then "samples" (the sample
  /// count), so that a checkpoint saves and restores the averages exactly
  /// (io::save_checkpoint(path, sim, io::named("avg", averages))).
  template <class F>
  void for_each_field(F&& f) {
    for_each_array_of(*this, f);
    f("samples", n_);
  }
  template <class F>
  void for_each_field(F&& f) const {
    for_each_array_of(*this, f);
    f("samples", n_);
  }
  /// Every stored array with its name, f(name, std::vector<T>&), without the sample count.
  template <class F>
  void for_each_array(F&& f) {
    for_each_array_of(*this, f);
  }
  template <class F>
  void for_each_array(F&& f) const {
    for_each_array_of(*this, f);
  }
  std::size_t& sample_count() noexcept { return n_; }
  std::size_t sample_count() const noexcept { return n_; }

private:
  template <class Self, class F>
  static void for_each_array_of(Self& self, F& f) {
    for (part p : all_parts)
      for (std::size_t k = 0; k < 6; ++k)
        f(std::string(part_name(p)) + "." + component_names[k], self.tensor_[static_cast<std::size_t>(p)][k]);
    for (std::size_t q = 0; q < n_scalars; ++q) f("scalar." + std::to_string(q), self.scalar_[q]);
    f(std::string("profile"), self.profile_);
  }
  void push(quantity q, double v) { append(scalar_[static_cast<std::size_t>(q)], v); }
  // One out-of-line push_back for the 38 series rather than 38 inlined copies (compile time).
  [[gnu::noinline]] static void append(std::vector<double>& series, double v) { series.push_back(v); }
  std::array<std::array<std::vector<double>, 6>, 5> tensor_;
  std::array<std::vector<double>, n_scalars> scalar_;
  std::vector<region_state> profile_;
  std::size_t n_ = 0;
};

}  // namespace rheodem::measure
