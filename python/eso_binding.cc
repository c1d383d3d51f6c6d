// usvtune.design_eso: the discrete ESO design of core/estimation
// (equations.md §8), as NumPy arrays.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "core/estimation/eso_design.h"
#include "io/json_path.h"
#include "python/bindings.h"

namespace usvtune::python {

namespace py = pybind11;
namespace {

constexpr ObserverKind kKinds[] = {ObserverKind::kLeso,  ObserverKind::kGeso,
                                   ObserverKind::kHeso,  ObserverKind::kNleso,
                                   ObserverKind::kNgeso, ObserverKind::kNheso};

ObserverKind ParseKind(const std::string& name) {
  std::string names;
  for (ObserverKind k : kKinds) {
    if (name == ObserverName(k)) return k;
    names += std::string(names.empty() ? "" : ", ") + ObserverName(k);
  }
  throw ConfigError("design_eso: variant: \"" + name + "\" is not one of " + names);
}

std::tuple<Eigen::MatrixXd, Eigen::VectorXd, Eigen::VectorXd> DesignEso(const std::string& variant,
                                                                        double omega0, double Ts,
                                                                        const std::string& form,
                                                                        py::handle omegad, int m,
                                                                        double b0) {
  if (!(omega0 > 0) || !std::isfinite(omega0))
    throw ConfigError("design_eso: omega0 must be a finite number > 0 [rad/s]");
  if (!(Ts > 0) || !std::isfinite(Ts))
    throw ConfigError("design_eso: Ts must be a finite number > 0 [s]");
  if (form != "current" && form != "predictive")
    throw ConfigError("design_eso: form: \"" + form + "\" is not one of current, predictive");
  ObserverSpec spec;
  spec.kind = ParseKind(variant);
  spec.geso_order = m;
  spec.b0 = b0;
  if (!omegad.is_none()) {
    if (py::isinstance<py::float_>(omegad) || py::isinstance<py::int_>(omegad))
      spec.omegad = {py::cast<double>(omegad)};
    else
      spec.omegad = py::cast<std::vector<double>>(omegad);
  }
  std::string why;
  if (!spec.IsValid(&why)) throw ConfigError("design_eso: " + why);
  const DiscreteEso<double> d = DesignDiscreteEso<double>(
      spec, omega0, Ts, form == "current" ? ObserverForm::kCurrent : ObserverForm::kPredictive);
  return {d.Ad, d.Bd, d.L};
}

}  // namespace

void RegisterEso(py::module_& m) {
  m.def(
      "design_eso", &DesignEso, py::arg("variant"), py::arg("omega0"), py::arg("Ts"),
      py::arg("form") = "current", py::arg("omegad") = py::none(), py::arg("m") = 3,
      py::arg("b0") = 1.0,
      "design_eso(variant, omega0, Ts, form='current', omegad=None, m=3, b0=1.0) -> (Ad, Bd, L)\n\n"
      "The discrete extended state observer of one channel (equations.md §8): the ZOH model "
      "Ad = e^(A Ts), Bd = int_0^Ts e^(A s) ds B b0 and the gain L that puts every eigenvalue "
      "of the error dynamics at exp(-omega0 Ts): Ad - L C Ad (form='current') or Ad - L C "
      "(form='predictive'), C = [1, 0, ..., 0].\n\n"
      "variant: 'LESO', 'GESO', 'HESO', 'NLESO', 'NGESO' or 'NHESO'.\n"
      "omega0: observer bandwidth [rad/s]; Ts: sample period [s].\n"
      "omegad: the embedded frequencies of HESO/NHESO [rad/s], a number or a list (default "
      "1.0).\n"
      "m: the GESO/NGESO order (f^(m) = 0).\n"
      "b0: the nominal input gain of y'' = f + b0 U.\n\n"
      "Returns Ad (n x n), Bd (n,), L (n,) as float64 arrays. Raises ConfigError on a bad "
      "argument.");
}

}  // namespace usvtune::python
