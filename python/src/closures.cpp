// python/src/closures.cpp — the constitutive closures over numpy arrays of states.
//
// Every function takes its state variables as numpy arrays (or scalars) that broadcast against
// each other (numpy rules), evaluates the library's closure element by element and returns arrays
// of the broadcast shape: scalars for a scalar output (a Python float when every input is a
// scalar), (..., 3, 3) arrays for stresses (row i, column j = sigma_ij, compression-positive), and
// dicts of those for closures with several outputs. The velocity gradient is given either as the
// simple-shear rate `gdot` (L_xy = gdot) or as `grad_u`, an (..., 3, 3) array L_ij = du_i/dx_j.
// A domain error names the element: "invalid nu = 0.7: must be ... (at element 3 of ...)".
#include <pybind11/stl.h>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "common.hpp"
#include "rheodem/closure/chialvo_sundaresan.hpp"
#include "rheodem/closure/flow_state.hpp"
#include "rheodem/closure/fsm.hpp"
#include "rheodem/closure/gao_objective.hpp"
#include "rheodem/closure/ktgf.hpp"
#include "rheodem/closure/losert.hpp"
#include "rheodem/closure/mu_i.hpp"
#include "rheodem/closure/pte.hpp"
#include "rheodem/closure/radial_distribution.hpp"
#include "rheodem/closure/rop.hpp"
#include "rheodem/closure/rop_compositions.hpp"

namespace rheodem::python {

namespace {

namespace rc = rheodem::closure;
using namespace pybind11::literals;
using carray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// One argument of a vectorised call: a scalar field (core 0), a 3×3 tensor field (core 2), or
/// the velocity gradient given as a simple-shear rate (core 0, shear = true).
struct arg {
  py::object value;
  int core = 0;
  bool shear = false;
  const char* name = "";
};

arg scalar(py::object v, const char* name) { return {std::move(v), 0, false, name}; }
arg tensor(py::object v, const char* name) { return {std::move(v), 2, false, name}; }
/// ∇u from `gdot` (simple shear) or `grad_u` (full tensor): exactly one of them.
arg gradient(const py::object& gdot, const py::object& grad_u) {
  if (!grad_u.is_none()) {
    if (!gdot.is_none()) throw py::value_error("give either gdot (simple shear) or grad_u (3x3), not both");
    return {grad_u, 2, false, "grad_u"};
  }
  if (gdot.is_none()) throw py::value_error("the velocity gradient is missing: give gdot (simple shear) or grad_u (3x3)");
  return {gdot, 0, true, "gdot"};
}

/// The arguments broadcast to one shape, as C-contiguous float64 arrays.
class batch {
public:
  explicit batch(const std::vector<arg>& args) {
    py::module_ np = py::module_::import("numpy");
    std::vector<py::array> raw;
    py::list shapes;
    for (const arg& a : args) {
      py::array x = np.attr("asarray")(a.value, "dtype"_a = "float64");
      if (a.core == 2) {
        if (x.ndim() < 2 || x.shape(x.ndim() - 1) != 3 || x.shape(x.ndim() - 2) != 3)
          throw py::value_error(std::string(a.name) + " must be a 3x3 array or an array of them (shape (..., 3, 3))");
        shapes.append(py::tuple(x.attr("shape"))[py::slice(0, x.ndim() - 2, 1)]);
      } else {
        shapes.append(x.attr("shape"));
      }
      raw.push_back(x);
    }
    py::tuple common = np.attr("broadcast_shapes")(*shapes);
    for (auto s : common) shape_.push_back(s.cast<py::ssize_t>());
    n_ = 1;
    for (auto s : shape_) n_ *= static_cast<std::size_t>(s);
    for (std::size_t k = 0; k < args.size(); ++k) {
      py::tuple full = common;
      if (args[k].core == 2) full = py::tuple(common.attr("__add__")(py::make_tuple(3, 3)));
      data_.push_back(carray::ensure(np.attr("ascontiguousarray")(np.attr("broadcast_to")(raw[k], full))));
      if (!data_.back()) throw py::error_already_set();
      kind_.push_back(args[k]);
    }
  }
  std::size_t size() const noexcept { return n_; }
  const std::vector<py::ssize_t>& shape() const noexcept { return shape_; }
  bool is_scalar() const noexcept { return shape_.empty(); }

  double s(std::size_t k, std::size_t i) const { return data_[k].data()[i]; }
  Eigen::Matrix3d m(std::size_t k, std::size_t i) const {
    if (kind_[k].shear) return rc::simple_shear(s(k, i));
    const double* p = data_[k].data() + 9 * i;
    Eigen::Matrix3d a;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a(r, c) = p[3 * r + c];
    return a;
  }

  /// Output arrays of the batch's shape: a scalar field and a 3×3 tensor field.
  py::array_t<double> scalar_out() const { return py::array_t<double>(shape_); }
  py::array_t<double> tensor_out() const {
    std::vector<py::ssize_t> sh = shape_;
    sh.push_back(3);
    sh.push_back(3);
    return py::array_t<double>(sh);
  }
  /// A scalar result as returned to Python: a float for scalar inputs, else the array.
  py::object finish(const py::array_t<double>& a) const {
    if (is_scalar()) return py::float_(a.data()[0]);
    return a;
  }

  /// Evaluate f(i) for every element; a rheodem::error names the element (for arrays).
  template <class F>
  void each(F&& f) const {
    for (std::size_t i = 0; i < n_; ++i) {
      try {
        f(i);
      } catch (const rheodem::error&) {
        if (is_scalar()) throw;
        rethrow_at_element(i, shape_);
      }
    }
  }

private:
  std::vector<py::ssize_t> shape_;
  std::size_t n_ = 0;
  std::vector<carray> data_;
  std::vector<arg> kind_;
};

void put(py::array_t<double>& t, std::size_t i, const Eigen::Matrix3d& a) {
  double* p = t.mutable_data() + 9 * i;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p[3 * r + c] = a(r, c);
}
void put(py::array_t<double>& t, std::size_t i, double v) { t.mutable_data()[i] = v; }

/// Several named outputs of one batch.
struct outputs {
  const batch& b;
  std::vector<std::string> names;
  std::vector<py::array_t<double>> arrays;
  std::vector<bool> tensors;
  outputs(const batch& b_, std::initializer_list<std::pair<const char*, bool>> spec) : b(b_) {
    for (const auto& [name, is_tensor] : spec) {
      names.push_back(name);
      tensors.push_back(is_tensor);
      arrays.push_back(is_tensor ? b.tensor_out() : b.scalar_out());
    }
  }
  py::array_t<double>& operator[](std::size_t k) { return arrays[k]; }
  py::dict dict() const {
    py::dict d;
    for (std::size_t k = 0; k < names.size(); ++k)
      d[py::str(names[k])] = tensors[k] ? py::object(arrays[k]) : b.finish(arrays[k]);
    return d;
  }
};

constexpr double unit_density = 6.0 / std::numbers::pi;

rc::flow_state state(double nu, double T, const Eigen::Matrix3d& L, double op, double e, double mu_p, double d,
                     double rho_s) {
  rc::flow_state s;
  s.nu = nu;
  s.T = T;
  s.grad_u = L;
  s.op = op;
  s.e = e;
  s.mu_p = mu_p;
  s.d = d;
  s.rho_s = rho_s;
  return s;
}

template <class T>
T or_default(const std::optional<T>& v) { return v ? *v : T{}; }

void bind_params(py::module_& m) {
  py::enum_<rc::g0_model>(m, "G0Model", "Radial distribution function at contact: which form of g0(nu)")
      .value("thesis_4_21", rc::g0_model::thesis_4_21)
      .value("carnahan_starling", rc::g0_model::carnahan_starling)
      .value("lun_savage", rc::g0_model::lun_savage)
      .value("chialvo_sundaresan", rc::g0_model::chialvo_sundaresan);

  py::class_<rc::radial_distribution>(m, "RadialDistribution", "g0(nu) variant and its packing limit nu_max")
      .def(py::init([](rc::g0_model model, double nu_max) { return rc::radial_distribution{model, nu_max}; }),
           "model"_a = rc::g0_model::thesis_4_21, "nu_max"_a = 0.65)
      .def_readwrite("model", &rc::radial_distribution::model)
      .def_readwrite("nu_max", &rc::radial_distribution::nu_max)
      .def("limit", &rc::radial_distribution::limit)
      .def("__call__", [](const rc::radial_distribution& g, py::object nu) {
        batch b({scalar(nu, "nu")});
        auto out = b.scalar_out();
        b.each([&](std::size_t i) { put(out, i, g(b.s(0, i))); });
        return b.finish(out);
      }, "nu"_a)
      .def("__repr__", [](const rc::radial_distribution& g) {
        return "RadialDistribution(model=" + py::repr(py::cast(g.model)).cast<std::string>() +
               ", nu_max=" + std::to_string(g.nu_max) + ")";
      });

  py::class_<rc::ktgf::params>(m, "KtgfParams", "KTGF (Lun et al.) model constants")
      .def(py::init([](rc::radial_distribution g0, double alpha_visc) { return rc::ktgf::params{g0, alpha_visc}; }),
           "g0"_a = rc::radial_distribution{}, "alpha_visc"_a = 1.3)
      .def_readwrite("g0", &rc::ktgf::params::g0)
      .def_readwrite("alpha_visc", &rc::ktgf::params::alpha_visc);

  py::enum_<rc::pte::strain_invariant>(m, "StrainInvariant")
      .value("consistent", rc::pte::strain_invariant::consistent)
      .value("gdot_squared", rc::pte::strain_invariant::gdot_squared);
  py::enum_<rc::pte::k3_form>(m, "K3Form")
      .value("mfix_2005", rc::pte::k3_form::mfix_2005)
      .value("mfix_1993", rc::pte::k3_form::mfix_1993);
  py::class_<rc::pte::options>(m, "PteOptions", "pseudo-thermal energy balance options")
      .def(py::init([](rc::ktgf::params kt, rc::pte::strain_invariant inv, rc::pte::k3_form k3) {
             return rc::pte::options{kt, inv, k3};
           }),
           "kt"_a = rc::ktgf::params{}, "invariant"_a = rc::pte::strain_invariant::consistent,
           "k3"_a = rc::pte::k3_form::mfix_2005)
      .def_readwrite("kt", &rc::pte::options::kt)
      .def_readwrite("invariant", &rc::pte::options::invariant)
      .def_readwrite("k3", &rc::pte::options::k3);
  py::class_<rc::pte::newton_options>(m, "NewtonOptions", "steady_temperature (Newton) options")
      .def(py::init([](double T0, double rel_tol, int max_iterations) {
             return rc::pte::newton_options{T0, rel_tol, max_iterations};
           }),
           "T0"_a = 0.0, "rel_tol"_a = 1e-14, "max_iterations"_a = 200)
      .def_readwrite("T0", &rc::pte::newton_options::T0)
      .def_readwrite("rel_tol", &rc::pte::newton_options::rel_tol)
      .def_readwrite("max_iterations", &rc::pte::newton_options::max_iterations);
  py::class_<rc::pte::euler_options>(m, "EulerOptions", "explicit_euler options")
      .def(py::init([](double T0, double dt, double dt_fraction, double rel_tol, long max_steps) {
             return rc::pte::euler_options{T0, dt, dt_fraction, rel_tol, max_steps};
           }),
           "T0"_a = 0.0, "dt"_a = 0.0, "dt_fraction"_a = 0.5, "rel_tol"_a = 1e-13, "max_steps"_a = 10'000'000L)
      .def_readwrite("T0", &rc::pte::euler_options::T0)
      .def_readwrite("dt", &rc::pte::euler_options::dt)
      .def_readwrite("dt_fraction", &rc::pte::euler_options::dt_fraction)
      .def_readwrite("rel_tol", &rc::pte::euler_options::rel_tol)
      .def_readwrite("max_steps", &rc::pte::euler_options::max_steps);

  py::class_<rc::fsm::params>(m, "FsmParams", "frictional stress model constants")
      .def(py::init([](double Fr, double r, double s, double nu_min, double nu_max, double phi_deg, double n_compaction,
                       double floor) { return rc::fsm::params{Fr, r, s, nu_min, nu_max, phi_deg, n_compaction, floor}; }),
           "Fr"_a = 0.05, "r"_a = 2.0, "s"_a = 5.0, "nu_min"_a = 0.5, "nu_max"_a = 0.65, "phi_deg"_a = 28.5,
           "n_compaction"_a = 1.03, "strain_rate_floor"_a = 1e-12)
      .def_readwrite("Fr", &rc::fsm::params::Fr)
      .def_readwrite("r", &rc::fsm::params::r)
      .def_readwrite("s", &rc::fsm::params::s)
      .def_readwrite("nu_min", &rc::fsm::params::nu_min)
      .def_readwrite("nu_max", &rc::fsm::params::nu_max)
      .def_readwrite("phi_deg", &rc::fsm::params::phi_deg)
      .def_readwrite("n_compaction", &rc::fsm::params::n_compaction)
      .def_readwrite("strain_rate_floor", &rc::fsm::params::strain_rate_floor);
  py::enum_<rc::rop::fsm_form>(m, "FsmForm")
      .value("reduced_4_33", rc::rop::fsm_form::reduced_4_33)
      .value("full_ss2003", rc::rop::fsm_form::full_ss2003);

  py::class_<rc::losert::params>(m, "LosertParams", "Losert et al. viscosity constants")
      .def(py::init([](double eta0, double nu_max, double exponent) { return rc::losert::params{eta0, nu_max, exponent}; }),
           "eta0"_a = 1.0, "nu_max"_a = 0.65, "exponent"_a = 1.75)
      .def_readwrite("eta0", &rc::losert::params::eta0)
      .def_readwrite("nu_max", &rc::losert::params::nu_max)
      .def_readwrite("exponent", &rc::losert::params::exponent);

  const rc::mu_i::params mi{};
  py::class_<rc::mu_i::params>(m, "MuIParams", "mu(I) rheology constants (glass beads)")
      .def(py::init([](double mu_s, double mu_2, double I0, double floor) { return rc::mu_i::params{mu_s, mu_2, I0, floor}; }),
           "mu_s"_a = mi.mu_s, "mu_2"_a = mi.mu_2, "I0"_a = mi.I0, "strain_rate_floor"_a = mi.strain_rate_floor)
      .def_readwrite("mu_s", &rc::mu_i::params::mu_s)
      .def_readwrite("mu_2", &rc::mu_i::params::mu_2)
      .def_readwrite("I0", &rc::mu_i::params::I0)
      .def_readwrite("strain_rate_floor", &rc::mu_i::params::strain_rate_floor);

  // Chialvo–Sundaresan: many constants; keyword construction from any subset of the fields.
  auto ch = py::class_<rc::chialvo::params>(m, "ChialvoParams", "Chialvo-Sundaresan constants (this project's DEM calibration)");
  ch.def(py::init([](py::kwargs kw) {
    rc::chialvo::params p;
    py::object self = py::cast(p);
    for (auto item : kw) {
      const auto key = item.first.cast<std::string>();
      if (!py::hasattr(self, key.c_str())) throw py::type_error("ChialvoParams has no field '" + key + "'");
      self.attr(key.c_str()) = item.second;
    }
    return self.cast<rc::chialvo::params>();
  }));
#define RHEODEM_CH(f) ch.def_readwrite(#f, &rc::chialvo::params::f)
  RHEODEM_CH(phi_c_0); RHEODEM_CH(phi_c_inf); RHEODEM_CH(phi_c_mu_ref); RHEODEM_CH(phi_c_override);
  RHEODEM_CH(a_qs); RHEODEM_CH(exp_qs); RHEODEM_CH(a_qs_0); RHEODEM_CH(a_qs_mu_ref); RHEODEM_CH(a_int); RHEODEM_CH(exp_int);
  RHEODEM_CH(a_inertial); RHEODEM_CH(exp_inertial); RHEODEM_CH(mu_c_0); RHEODEM_CH(mu_c_inf);
  RHEODEM_CH(mu_c_ref); RHEODEM_CH(dmu); RHEODEM_CH(I0); RHEODEM_CH(mu_exponent); RHEODEM_CH(strain_rate_floor);
  RHEODEM_CH(e_ref); RHEODEM_CH(restitution_exponent); RHEODEM_CH(restitution_mu_ref);
  RHEODEM_CH(phi_c_restitution_slope); RHEODEM_CH(restitution_distance_exponent); RHEODEM_CH(restitution_distance_ref);
  RHEODEM_CH(restitution_friction_shift); RHEODEM_CH(restitution_friction_decay);
#undef RHEODEM_CH
}

// ---------------------------------------------------------------------------------------------
void bind_ktgf_pte(py::module_& m) {
  m.def("g0", [](py::object nu, rc::g0_model model, double nu_max) {
    const rc::radial_distribution g{model, nu_max};
    batch b({scalar(nu, "nu")});
    auto out = b.scalar_out();
    b.each([&](std::size_t i) { put(out, i, g(b.s(0, i))); });
    return b.finish(out);
  }, "nu"_a, "model"_a = rc::g0_model::thesis_4_21, "nu_max"_a = 0.65,
     "Radial distribution function at contact g0(nu) (radial_distribution.hpp).");

  // Scalar KTGF coefficients at (nu, T).
  auto ktgf_scalar = [&m](const char* name, double (*f)(const rc::flow_state&, const rc::ktgf::params&), const char* doc) {
    m.def(name, [f](py::object nu, py::object T, py::object e, py::object d, py::object rho_s,
                    std::optional<rc::ktgf::params> p) {
      const auto kp = or_default(p);
      batch b({scalar(nu, "nu"), scalar(T, "T"), scalar(e, "e"), scalar(d, "d"), scalar(rho_s, "rho_s")});
      auto out = b.scalar_out();
      b.each([&](std::size_t i) {
        put(out, i, f(state(b.s(0, i), b.s(1, i), Eigen::Matrix3d::Zero(), 0, b.s(2, i), 0.5, b.s(3, i), b.s(4, i)), kp));
      });
      return b.finish(out);
    }, "nu"_a, "T"_a, "e"_a = 0.7, "d"_a = 1.0, "rho_s"_a = unit_density, "params"_a = py::none(), doc);
  };
  ktgf_scalar("ktgf_pressure", [](const rc::flow_state& s, const rc::ktgf::params& p) { return rc::ktgf::pressure(s, p); },
              "KTGF pressure p = rho_s nu (1 + 4 eta nu g0) T.");
  ktgf_scalar("ktgf_shear_viscosity",
              [](const rc::flow_state& s, const rc::ktgf::params& p) { return rc::ktgf::shear_viscosity(s, p); },
              "KTGF shear viscosity mu_s.");
  ktgf_scalar("ktgf_bulk_viscosity",
              [](const rc::flow_state& s, const rc::ktgf::params& p) { return rc::ktgf::bulk_viscosity(s, p); },
              "KTGF bulk viscosity mu_b.");
  ktgf_scalar("ktgf_conductivity",
              [](const rc::flow_state& s, const rc::ktgf::params& p) { return rc::ktgf::conductivity(s, p); },
              "KTGF pseudo-thermal conductivity kappa.");
  ktgf_scalar("ktgf_dissipation",
              [](const rc::flow_state& s, const rc::ktgf::params& p) { return rc::ktgf::dissipation(s, p); },
              "KTGF collisional dissipation rate J_coll.");

  m.def("ktgf_evaluate", [](py::object nu, py::object T, py::object e, py::object d, py::object rho_s,
                            std::optional<rc::ktgf::params> p) {
    const auto kp = or_default(p);
    batch b({scalar(nu, "nu"), scalar(T, "T"), scalar(e, "e"), scalar(d, "d"), scalar(rho_s, "rho_s")});
    outputs o(b, {{"g0", false}, {"pressure", false}, {"mu", false}, {"mu_b", false}, {"mu_s", false},
                  {"conductivity", false}, {"dissipation", false}});
    b.each([&](std::size_t i) {
      const auto c = rc::ktgf::evaluate(state(b.s(0, i), b.s(1, i), Eigen::Matrix3d::Zero(), 0, b.s(2, i), 0.5, b.s(3, i), b.s(4, i)), kp);
      const double v[] = {c.g0, c.pressure, c.mu, c.mu_b, c.mu_s, c.conductivity, c.dissipation};
      for (std::size_t k = 0; k < 7; ++k) put(o[k], i, v[k]);
    });
    return o.dict();
  }, "nu"_a, "T"_a, "e"_a = 0.7, "d"_a = 1.0, "rho_s"_a = unit_density, "params"_a = py::none(),
     "Every KTGF coefficient at (nu, T): dict g0, pressure, mu, mu_b, mu_s, conductivity, dissipation.");

  m.def("ktgf_scaled_coefficients", [](py::object nu, py::object e, py::object d, py::object rho_s,
                                       std::optional<rc::ktgf::params> p) {
    const auto kp = or_default(p);
    batch b({scalar(nu, "nu"), scalar(e, "e"), scalar(d, "d"), scalar(rho_s, "rho_s")});
    outputs o(b, {{"g0", false}, {"p_T", false}, {"mu_T", false}, {"mu_b_T", false}, {"mu_s_T", false},
                  {"eta_mu_b_T", false}, {"kappa_T", false}, {"J_T", false}});
    b.each([&](std::size_t i) {
      const auto c = rc::ktgf::scaled_coefficients(b.s(0, i), b.s(1, i), b.s(2, i), b.s(3, i), kp);
      const double v[] = {c.g0, c.p_T, c.mu_T, c.mu_b_T, c.mu_s_T, c.eta_mu_b_T, c.kappa_T, c.J_T};
      for (std::size_t k = 0; k < 8; ++k) put(o[k], i, v[k]);
    });
    return o.dict();
  }, "nu"_a, "e"_a = 0.7, "d"_a = 1.0, "rho_s"_a = unit_density, "params"_a = py::none(),
     "KTGF coefficients divided by their power of T (functions of nu alone).");

  m.def("ktgf_stress", [](py::object nu, py::object T, py::object gdot, py::object grad_u, py::object e, py::object d,
                          py::object rho_s, std::optional<rc::ktgf::params> p) {
    const auto kp = or_default(p);
    batch b({scalar(nu, "nu"), scalar(T, "T"), gradient(gdot, grad_u), scalar(e, "e"), scalar(d, "d"), scalar(rho_s, "rho_s")});
    auto out = b.tensor_out();
    b.each([&](std::size_t i) {
      put(out, i, rc::ktgf::stress(state(b.s(0, i), b.s(1, i), b.m(2, i), 0, b.s(3, i), 0.5, b.s(4, i), b.s(5, i)), kp));
    });
    return out;
  }, "nu"_a, "T"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "e"_a = 0.7, "d"_a = 1.0,
     "rho_s"_a = unit_density, "params"_a = py::none(), "KTGF fluidlike stress (..., 3, 3), compression-positive.");

  // PTE solvers.
  m.def("pte_steady_temperature", [](py::object nu, py::object gdot, py::object grad_u, py::object e, py::object d,
                                     py::object rho_s, std::optional<rc::pte::options> opt,
                                     std::optional<rc::pte::newton_options> newton) {
    const auto o = or_default(opt);
    const auto n = or_default(newton);
    batch b({scalar(nu, "nu"), gradient(gdot, grad_u), scalar(e, "e"), scalar(d, "d"), scalar(rho_s, "rho_s")});
    outputs out(b, {{"T", false}, {"iterations", false}, {"residual", false}, {"converged", false}});
    b.each([&](std::size_t i) {
      const auto r = rc::pte::steady_temperature(state(b.s(0, i), 0, b.m(1, i), 0, b.s(2, i), 0.5, b.s(3, i), b.s(4, i)), o, n);
      put(out[0], i, r.T);
      put(out[1], i, r.iterations);
      put(out[2], i, r.residual);
      put(out[3], i, r.converged ? 1.0 : 0.0);
    });
    py::dict dd = out.dict();
    return dd;
  }, "nu"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "e"_a = 0.7, "d"_a = 1.0, "rho_s"_a = unit_density,
     "options"_a = py::none(), "newton"_a = py::none(),
     "PTE steady granular temperature (safeguarded Newton): dict T, iterations, residual, converged.");

  m.def("pte_explicit_euler", [](py::object nu, py::object gdot, py::object grad_u, py::object e, py::object d,
                                 py::object rho_s, std::optional<rc::pte::options> opt,
                                 std::optional<rc::pte::euler_options> euler) {
    const auto o = or_default(opt);
    const auto eo = or_default(euler);
    batch b({scalar(nu, "nu"), gradient(gdot, grad_u), scalar(e, "e"), scalar(d, "d"), scalar(rho_s, "rho_s")});
    outputs out(b, {{"T", false}, {"iterations", false}, {"residual", false}, {"converged", false}});
    b.each([&](std::size_t i) {
      const auto r = rc::pte::explicit_euler(state(b.s(0, i), 0, b.m(1, i), 0, b.s(2, i), 0.5, b.s(3, i), b.s(4, i)), o, eo);
      put(out[0], i, r.T);
      put(out[1], i, r.iterations);
      put(out[2], i, r.residual);
      put(out[3], i, r.converged ? 1.0 : 0.0);
    });
    return out.dict();
  }, "nu"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "e"_a = 0.7, "d"_a = 1.0, "rho_s"_a = unit_density,
     "options"_a = py::none(), "euler"_a = py::none(),
     "PTE steady temperature by explicit Euler in time (the thesis' method).");

  m.def("pte_algebraic_temperature", [](py::object nu, py::object gdot, py::object grad_u, py::object e, py::object d,
                                        py::object rho_s, std::optional<rc::pte::options> opt) {
    const auto o = or_default(opt);
    batch b({scalar(nu, "nu"), gradient(gdot, grad_u), scalar(e, "e"), scalar(d, "d"), scalar(rho_s, "rho_s")});
    auto out = b.scalar_out();
    b.each([&](std::size_t i) {
      put(out, i, rc::pte::algebraic_temperature(state(b.s(0, i), 0, b.m(1, i), 0, b.s(2, i), 0.5, b.s(3, i), b.s(4, i)), o));
    });
    return b.finish(out);
  }, "nu"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "e"_a = 0.7, "d"_a = 1.0, "rho_s"_a = unit_density,
     "options"_a = py::none(), "Algebraic granular temperature (Eq. 4.28-4.32, MFIX GT_ALGEBRAIC).");
}

// ---------------------------------------------------------------------------------------------
void bind_rop_gao(py::module_& m) {
  m.def("rop_alpha", [](py::object rho) {
    batch b({scalar(rho, "rho")});
    auto out = b.scalar_out();
    b.each([&](std::size_t i) { put(out, i, rc::rop::alpha(b.s(0, i))); });
    return b.finish(out);
  }, "rho"_a, "ROP alpha(rho), Eq. 4.14.");
  m.def("rop_beta", [](py::object rho) {
    batch b({scalar(rho, "rho")});
    auto out = b.scalar_out();
    b.each([&](std::size_t i) { put(out, i, rc::rop::beta(b.s(0, i))); });
    return b.finish(out);
  }, "rho"_a, "ROP beta(rho), Eq. 4.15 (A = +0.96).");
  m.attr("ROP_BETA_ROOT") = rc::rop::beta_root;

  m.def("rop_split", [](py::object sigma, py::object rho) {
    batch b({tensor(sigma, "sigma"), scalar(rho, "rho")});
    outputs o(b, {{"fluid", true}, {"solid", true}});
    b.each([&](std::size_t i) {
      const auto p = rc::rop::split(b.m(0, i), b.s(1, i));
      put(o[0], i, p.fluid);
      put(o[1], i, p.solid);
    });
    return o.dict();
  }, "sigma"_a, "rho"_a, "ROP forward split of the total stress at order parameter rho: dict fluid, solid.");
  m.def("rop_total_from_fluid", [](py::object fluid, py::object rho) {
    batch b({tensor(fluid, "sigma_fluid"), scalar(rho, "rho")});
    auto out = b.tensor_out();
    b.each([&](std::size_t i) { put(out, i, rc::rop::total_from_fluid(b.m(0, i), b.s(1, i))); });
    return out;
  }, "fluid"_a, "rho"_a, "ROP inverse: total stress from the fluidlike part (rho < 0.891205).");
  m.def("rop_total_from_solid", [](py::object solid, py::object rho) {
    batch b({tensor(solid, "sigma_solid"), scalar(rho, "rho")});
    auto out = b.tensor_out();
    b.each([&](std::size_t i) { put(out, i, rc::rop::total_from_solid(b.m(0, i), b.s(1, i))); });
    return out;
  }, "solid"_a, "rho"_a, "ROP inverse: total stress from the solidlike part.");

  auto composed = [](const batch& b) {
    return outputs(b, {{"total", true}, {"fluid", true}, {"solid", true}, {"T", false}});
  };
  auto put_composed = [](outputs& o, std::size_t i, const rc::rop::composed& c) {
    put(o[0], i, c.total);
    put(o[1], i, c.fluid);
    put(o[2], i, c.solid);
    put(o[3], i, c.T);
  };
  m.def("rop_kt", [composed, put_composed](py::object nu, py::object T, py::object op, py::object gdot, py::object grad_u,
                                           py::object e, py::object d, py::object rho_s, std::optional<rc::ktgf::params> p) {
    const auto kp = or_default(p);
    batch b({scalar(nu, "nu"), scalar(T, "T"), scalar(op, "op"), gradient(gdot, grad_u), scalar(e, "e"), scalar(d, "d"),
             scalar(rho_s, "rho_s")});
    auto o = composed(b);
    b.each([&](std::size_t i) {
      put_composed(o, i, rc::rop::rop_kt(state(b.s(0, i), b.s(1, i), b.m(3, i), b.s(2, i), b.s(4, i), 0.5, b.s(5, i), b.s(6, i)), kp));
    });
    return o.dict();
  }, "nu"_a, "T"_a, "op"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "e"_a = 0.7, "d"_a = 1.0,
     "rho_s"_a = unit_density, "params"_a = py::none(),
     "ROP-KT at the given temperature: dict total, fluid, solid (..., 3, 3) and T.");
  m.def("rop_kt_steady", [composed, put_composed](py::object nu, py::object op, py::object gdot, py::object grad_u,
                                                  py::object e, py::object d, py::object rho_s,
                                                  std::optional<rc::pte::options> opt) {
    const auto o_ = or_default(opt);
    batch b({scalar(nu, "nu"), scalar(op, "op"), gradient(gdot, grad_u), scalar(e, "e"), scalar(d, "d"), scalar(rho_s, "rho_s")});
    auto o = composed(b);
    b.each([&](std::size_t i) {
      put_composed(o, i, rc::rop::rop_kt_steady(state(b.s(0, i), 0, b.m(2, i), b.s(1, i), b.s(3, i), 0.5, b.s(4, i), b.s(5, i)), o_));
    });
    return o.dict();
  }, "nu"_a, "op"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "e"_a = 0.7, "d"_a = 1.0,
     "rho_s"_a = unit_density, "options"_a = py::none(),
     "ROP-KT at the PTE steady temperature (the thesis' flow chart): dict total, fluid, solid, T.");
  m.def("rop_fsm", [composed, put_composed](py::object nu, py::object op, py::object gdot, py::object grad_u, py::object T,
                                            py::object d, std::optional<rc::fsm::params> p, rc::rop::fsm_form form) {
    const auto fp = or_default(p);
    batch b({scalar(nu, "nu"), scalar(op, "op"), gradient(gdot, grad_u), scalar(T, "T"), scalar(d, "d")});
    auto o = composed(b);
    b.each([&](std::size_t i) {
      put_composed(o, i, rc::rop::rop_fsm(state(b.s(0, i), b.s(3, i), b.m(2, i), b.s(1, i), 0.7, 0.5, b.s(4, i), unit_density), fp, form));
    });
    return o.dict();
  }, "nu"_a, "op"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "T"_a = 0.0, "d"_a = 1.0,
     "params"_a = py::none(), "form"_a = rc::rop::fsm_form::reduced_4_33,
     "ROP-FSM: solidlike part from the FSM, total from the solid-side inverse: dict total, fluid, solid, T.");

  m.def("gao_coefficients", [](py::object rho, py::object gamma) {
    batch b({scalar(rho, "rho"), scalar(gamma, "gamma")});
    outputs o(b, {{"alpha", false}, {"beta", false}, {"gamma", false}});
    b.each([&](std::size_t i) {
      const auto c = rc::gao::gao_coefficients(b.s(0, i), b.s(1, i));
      put(o[0], i, c.alpha);
      put(o[1], i, c.beta);
      put(o[2], i, c.gamma);
    });
    return o.dict();
  }, "rho"_a, "gamma"_a = 0.0, "Gao's coefficients alpha = (1-rho)^1.8, beta = (1-rho)^2.5, gamma.");
  m.def("gao_fluid_stress", [](py::object sigma, py::object rho, py::object gamma) {
    batch b({tensor(sigma, "sigma"), scalar(rho, "rho"), scalar(gamma, "gamma")});
    auto out = b.tensor_out();
    b.each([&](std::size_t i) {
      put(out, i, rc::gao::fluid_stress(b.m(0, i), rc::gao::gao_coefficients(b.s(1, i), b.s(2, i))));
    });
    return out;
  }, "sigma"_a, "rho"_a, "gamma"_a = 0.0, "Gao's fluidlike stress (4.2) of a total stress at order parameter rho.");
  m.def("gao_split", [](py::object sigma, py::object rho, py::object gamma) {
    batch b({tensor(sigma, "sigma"), scalar(rho, "rho"), scalar(gamma, "gamma")});
    outputs o(b, {{"fluid", true}, {"solid", true}});
    b.each([&](std::size_t i) {
      const auto p = rc::gao::split(b.m(0, i), rc::gao::gao_coefficients(b.s(1, i), b.s(2, i)));
      put(o[0], i, p.fluid);
      put(o[1], i, p.solid);
    });
    return o.dict();
  }, "sigma"_a, "rho"_a, "gamma"_a = 0.0, "Gao's split (4.2-4.3): dict fluid, solid.");
}

// ---------------------------------------------------------------------------------------------
void bind_fsm_losert_mui_chialvo(py::module_& m) {
  m.def("fsm_critical_pressure", [](py::object nu, std::optional<rc::fsm::params> p) {
    const auto fp = or_default(p);
    batch b({scalar(nu, "nu")});
    auto out = b.scalar_out();
    b.each([&](std::size_t i) { put(out, i, rc::fsm::critical_pressure(b.s(0, i), fp)); });
    return b.finish(out);
  }, "nu"_a, "params"_a = py::none(), "Johnson-Jackson critical-state pressure p_c(nu), Eq. 4.34.");
  m.def("fsm_stress", [](py::object nu, py::object gdot, py::object grad_u, std::optional<rc::fsm::params> p) {
    const auto fp = or_default(p);
    batch b({scalar(nu, "nu"), gradient(gdot, grad_u)});
    auto out = b.tensor_out();
    b.each([&](std::size_t i) { put(out, i, rc::fsm::stress(state(b.s(0, i), 0, b.m(1, i), 0, 0.7, 0.5, 1, unit_density), fp)); });
    return out;
  }, "nu"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "params"_a = py::none(), "FSM reduced form (4.33).");
  m.def("fsm_stress_full", [](py::object nu, py::object T, py::object gdot, py::object grad_u, py::object d,
                              std::optional<rc::fsm::params> p) {
    const auto fp = or_default(p);
    batch b({scalar(nu, "nu"), scalar(T, "T"), gradient(gdot, grad_u), scalar(d, "d")});
    auto out = b.tensor_out();
    b.each([&](std::size_t i) {
      put(out, i, rc::fsm::stress_full(state(b.s(0, i), b.s(1, i), b.m(2, i), 0, 0.7, 0.5, b.s(3, i), unit_density), fp));
    });
    return out;
  }, "nu"_a, "T"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "d"_a = 1.0, "params"_a = py::none(),
     "FSM full Srivastava-Sundaresan 2003 form.");

  m.def("losert_viscosity", [](py::object nu, std::optional<rc::losert::params> p) {
    const auto lp = or_default(p);
    batch b({scalar(nu, "nu")});
    auto out = b.scalar_out();
    b.each([&](std::size_t i) { put(out, i, rc::losert::viscosity(b.s(0, i), lp)); });
    return b.finish(out);
  }, "nu"_a, "params"_a = py::none(), "Losert viscosity eta0 (nu_max - nu)^-1.75.");
  m.def("losert_stress", [](py::object nu, py::object gdot, py::object grad_u, std::optional<rc::losert::params> p) {
    const auto lp = or_default(p);
    batch b({scalar(nu, "nu"), gradient(gdot, grad_u)});
    auto out = b.tensor_out();
    b.each([&](std::size_t i) { put(out, i, rc::losert::stress(state(b.s(0, i), 0, b.m(1, i), 0, 0.7, 0.5, 1, unit_density), lp)); });
    return out;
  }, "nu"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "params"_a = py::none(), "Losert stress -2 eta S.");
  m.def("losert_shear_stress", [](py::object nu, py::object gdot, py::object grad_u, std::optional<rc::losert::params> p) {
    const auto lp = or_default(p);
    batch b({scalar(nu, "nu"), gradient(gdot, grad_u)});
    auto out = b.scalar_out();
    b.each([&](std::size_t i) {
      put(out, i, rc::losert::shear_stress(state(b.s(0, i), 0, b.m(1, i), 0, 0.7, 0.5, 1, unit_density), lp));
    });
    return b.finish(out);
  }, "nu"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "params"_a = py::none(), "Losert shear stress eta |gdot|.");

  m.def("mu_i_inertial_number", [](py::object gdot_abs, py::object P, py::object d, py::object rho_s) {
    batch b({scalar(gdot_abs, "gdot"), scalar(P, "pressure"), scalar(d, "d"), scalar(rho_s, "rho_s")});
    auto out = b.scalar_out();
    b.each([&](std::size_t i) { put(out, i, rc::mu_i::inertial_number(b.s(0, i), b.s(1, i), b.s(2, i), b.s(3, i))); });
    return b.finish(out);
  }, "gdot"_a, "pressure"_a, "d"_a = 1.0, "rho_s"_a = unit_density, "Inertial number I = |gdot| d / sqrt(P/rho_s).");
  m.def("mu_i_friction", [](py::object I, std::optional<rc::mu_i::params> p) {
    const auto mp = or_default(p);
    batch b({scalar(I, "I")});
    auto out = b.scalar_out();
    b.each([&](std::size_t i) { put(out, i, rc::mu_i::friction(b.s(0, i), mp)); });
    return b.finish(out);
  }, "I"_a, "params"_a = py::none(), "mu(I) = mu_s + (mu_2 - mu_s) I / (I0 + I), Eq. 4.39.");
  auto mui_out = [](const batch& b) {
    return outputs(b, {{"stress", true}, {"inertial_number", false}, {"friction", false}, {"pressure", false},
                       {"shear_stress", false}});
  };
  auto mui_put = [](outputs& o, std::size_t i, const rc::mu_i::response& r) {
    put(o[0], i, r.stress);
    put(o[1], i, r.inertial_number);
    put(o[2], i, r.friction);
    put(o[3], i, r.pressure);
    put(o[4], i, r.shear_stress);
  };
  m.def("mu_i_evaluate", [mui_out, mui_put](py::object P, py::object gdot, py::object grad_u, py::object d, py::object rho_s,
                                            std::optional<rc::mu_i::params> p) {
    const auto mp = or_default(p);
    batch b({scalar(P, "pressure"), gradient(gdot, grad_u), scalar(d, "d"), scalar(rho_s, "rho_s")});
    auto o = mui_out(b);
    b.each([&](std::size_t i) {
      mui_put(o, i, rc::mu_i::evaluate(state(0, 0, b.m(1, i), 0, 0.7, 0.5, b.s(2, i), b.s(3, i)), b.s(0, i), mp));
    });
    return o.dict();
  }, "pressure"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "d"_a = 1.0, "rho_s"_a = unit_density,
     "params"_a = py::none(),
     "mu(I) stress at a given pressure (Jop-DEM): dict stress, inertial_number, friction, pressure, shear_stress.");
  m.def("mu_i_evaluate_kt", [mui_out, mui_put](py::object nu, py::object gdot, py::object grad_u, py::object e, py::object d,
                                               py::object rho_s, std::optional<rc::pte::options> opt,
                                               std::optional<rc::mu_i::params> p) {
    const auto o_ = or_default(opt);
    const auto mp = or_default(p);
    batch b({scalar(nu, "nu"), gradient(gdot, grad_u), scalar(e, "e"), scalar(d, "d"), scalar(rho_s, "rho_s")});
    auto o = mui_out(b);
    b.each([&](std::size_t i) {
      mui_put(o, i, rc::mu_i::evaluate_kt(state(b.s(0, i), 0, b.m(1, i), 0, b.s(2, i), 0.5, b.s(3, i), b.s(4, i)), o_, mp));
    });
    return o.dict();
  }, "nu"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "e"_a = 0.7, "d"_a = 1.0, "rho_s"_a = unit_density,
     "options"_a = py::none(), "params"_a = py::none(),
     "Jop-KT: mu(I) at the KTGF pressure of the PTE steady temperature.");

  m.def("chialvo_jamming_fraction", [](py::object mu_p, std::optional<rc::chialvo::params> p, py::object e) {
    const auto cp = or_default(p);
    if (e.is_none()) {
      batch b({scalar(mu_p, "mu_p")});
      auto out = b.scalar_out();
      b.each([&](std::size_t i) { put(out, i, rc::chialvo::jamming_fraction(b.s(0, i), cp)); });
      return b.finish(out);
    }
    batch b({scalar(mu_p, "mu_p"), scalar(e, "e")});
    auto out = b.scalar_out();
    b.each([&](std::size_t i) { put(out, i, rc::chialvo::jamming_fraction(b.s(0, i), b.s(1, i), cp)); });
    return b.finish(out);
  }, "mu_p"_a, "params"_a = py::none(), "e"_a = py::none(),
     "Jamming fraction phi_c(mu_p), or phi_c(mu_p, e) = phi_c(mu_p) + phi_c_restitution_slope (e - e_ref) with e.");
  m.def("chialvo_critical_friction", [](py::object mu_p, std::optional<rc::chialvo::params> p) {
    const auto cp = or_default(p);
    batch b({scalar(mu_p, "mu_p")});
    auto out = b.scalar_out();
    b.each([&](std::size_t i) { put(out, i, rc::chialvo::critical_friction(b.s(0, i), cp)); });
    return b.finish(out);
  }, "mu_p"_a, "params"_a = py::none(), "Critical stress ratio mu_c(mu_p).");
  m.def("chialvo_stress_ratio", [](py::object mu_p, py::object I, std::optional<rc::chialvo::params> p) {
    const auto cp = or_default(p);
    batch b({scalar(mu_p, "mu_p"), scalar(I, "I")});
    auto out = b.scalar_out();
    b.each([&](std::size_t i) { put(out, i, rc::chialvo::stress_ratio(b.s(0, i), b.s(1, i), cp)); });
    return b.finish(out);
  }, "mu_p"_a, "I"_a, "params"_a = py::none(), "Stress ratio mu(mu_p, I).");
  m.def("chialvo_pressure_hat", [](py::object delta_phi, py::object gamma_hat, std::optional<rc::chialvo::params> p,
                                   py::object mu_p) {
    const auto cp = or_default(p);
    const bool with_mu = !mu_p.is_none();  // the friction law of a_qs; without mu_p, a_qs as given
    batch b = with_mu ? batch({scalar(delta_phi, "delta_phi"), scalar(gamma_hat, "gamma_hat"), scalar(mu_p, "mu_p")})
                      : batch({scalar(delta_phi, "delta_phi"), scalar(gamma_hat, "gamma_hat")});
    outputs o(b, {{"p_hat", false}, {"dominant", false}});
    b.each([&](std::size_t i) {
      const double qf = with_mu ? rc::chialvo::quasi_static_factor(b.s(2, i), cp) : 1.0;
      const auto r = rc::chialvo::pressure_hat(b.s(0, i), b.s(1, i), cp, 1.0, qf);
      put(o[0], i, r.p_hat);
      put(o[1], i, static_cast<double>(static_cast<int>(r.dominant)));
    });
    return o.dict();
  }, "delta_phi"_a, "gamma_hat"_a, "params"_a = py::none(), "mu_p"_a = py::none(),
     "Blended dimensionless pressure p_hat; dominant = index into CHIALVO_REGIMES. With mu_p, the "
     "quasi-static asymptote has the friction law a_qs(mu_p) (params.a_qs_0, a_qs_mu_ref) as in "
     "chialvo_evaluate; without it, params.a_qs (the mu_p -> infinity value of that law). The inertial "
     "asymptote is without the restitution factor (chialvo_restitution_factor), which chialvo_evaluate applies.");
  m.def("chialvo_restitution_factor", [](py::object e, py::object mu_p, py::object delta_phi,
                                         std::optional<rc::chialvo::params> p) {
    const auto cp = or_default(p);
    batch b({scalar(e, "e"), scalar(mu_p, "mu_p"), scalar(delta_phi, "delta_phi")});
    auto out = b.scalar_out();
    b.each([&](std::size_t i) { put(out, i, rc::chialvo::restitution_factor(b.s(0, i), b.s(1, i), cp, b.s(2, i))); });
    return b.finish(out);
  }, "e"_a, "mu_p"_a, "delta_phi"_a = std::numeric_limits<double>::quiet_NaN(), "params"_a = py::none(),
     "Restitution factor F(e, mu_p, delta_phi) of the inertial asymptote, with the effective restitution "
     "e_eff = e - a_f mu_p exp(-b_f mu_p) (params.restitution_friction_shift, _decay); delta_phi = nu - phi_c "
     "(NaN: at the reference distance of the distance weight).");
  m.attr("CHIALVO_REGIMES") = py::make_tuple(rc::chialvo::regime_name(rc::chialvo::regime::quasi_static),
                                             rc::chialvo::regime_name(rc::chialvo::regime::intermediate),
                                             rc::chialvo::regime_name(rc::chialvo::regime::inertial));
  auto ch_out = [](const batch& b) {
    return outputs(b, {{"stress", true}, {"pressure", false}, {"shear_stress", false}, {"gamma_hat", false},
                       {"phi_c", false}, {"inertial_number", false}, {"friction", false}, {"dominant", false}});
  };
  auto ch_put = [](outputs& o, std::size_t i, const rc::chialvo::response& r) {
    put(o[0], i, r.stress);
    const double v[] = {r.pressure, r.shear_stress, r.gamma_hat, r.phi_c, r.inertial_number, r.friction,
                        static_cast<double>(static_cast<int>(r.dominant))};
    for (std::size_t k = 0; k < 7; ++k) put(o[k + 1], i, v[k]);
  };
  m.def("chialvo_evaluate", [ch_out, ch_put](py::object nu, py::object k_n, py::object gdot, py::object grad_u,
                                             py::object mu_p, py::object e, py::object d, py::object rho_s,
                                             std::optional<rc::chialvo::params> p) {
    const auto cp = or_default(p);
    batch b({scalar(nu, "nu"), scalar(k_n, "k_n"), gradient(gdot, grad_u), scalar(mu_p, "mu_p"), scalar(e, "e"),
             scalar(d, "d"), scalar(rho_s, "rho_s")});
    auto o = ch_out(b);
    b.each([&](std::size_t i) {
      ch_put(o, i, rc::chialvo::evaluate(state(b.s(0, i), 0, b.m(2, i), 0, b.s(4, i), b.s(3, i), b.s(5, i), b.s(6, i)), b.s(1, i), cp));
    });
    return o.dict();
  }, "nu"_a, "k_n"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "mu_p"_a = 0.5, "e"_a = 0.7, "d"_a = 1.0,
     "rho_s"_a = unit_density, "params"_a = py::none(),
     "Chialvo-Sundaresan stress for particles of normal stiffness k_n: dict stress, pressure, shear_stress, "
     "gamma_hat, phi_c, inertial_number, friction, dominant (index into CHIALVO_REGIMES).");
  m.def("chialvo_evaluate_kstar", [ch_out, ch_put](py::object nu, py::object kstar, py::object gdot, py::object grad_u,
                                                   py::object mu_p, py::object e, py::object d, py::object rho_s,
                                                   std::optional<rc::chialvo::params> p) {
    const auto cp = or_default(p);
    batch b({scalar(nu, "nu"), scalar(kstar, "kstar"), gradient(gdot, grad_u), scalar(mu_p, "mu_p"), scalar(e, "e"),
             scalar(d, "d"), scalar(rho_s, "rho_s")});
    auto o = ch_out(b);
    b.each([&](std::size_t i) {
      ch_put(o, i, rc::chialvo::evaluate_kstar(state(b.s(0, i), 0, b.m(2, i), 0, b.s(4, i), b.s(3, i), b.s(5, i), b.s(6, i)), b.s(1, i), cp));
    });
    return o.dict();
  }, "nu"_a, "kstar"_a, "gdot"_a = py::none(), "grad_u"_a = py::none(), "mu_p"_a = 0.5, "e"_a = 0.7, "d"_a = 1.0,
     "rho_s"_a = unit_density, "params"_a = py::none(), "Chialvo-Sundaresan stress with the stiffness given as k*.");
}

}  // namespace

void init_closures(py::module_& m) {
  bind_params(m);
  bind_ktgf_pte(m);
  bind_rop_gao(m);
  bind_fsm_losert_mui_chialvo(m);
}

}  // namespace rheodem::python
