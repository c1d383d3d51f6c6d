// usvtune.Controller: the deployable runtime controller
// (runtime/adrc_controller.h, SPEC §14) in double, stepped from Python as
// `usvtune replay` steps it on a log.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/model/reference.h"
#include "core/sim/runtime_params.h"
#include "core/sim/simulator.h"
#include "io/config_reader.h"
#include "io/export/controller_file_reader.h"
#include "python/bindings.h"
#include "python/config_argument.h"

namespace usvtune::python {
namespace {

using Vec3 = std::array<double, 3>;

class Controller {
 public:
  Controller(const runtime::AdrcParams<double>& params, std::optional<Reference> reference)
      : controller_(params), Ts_(params.Ts), reference_(std::move(reference)) {}

  // What the simulator runs for this config: its ADRC's runtime parameters
  // (core/sim/runtime_params.h), as `usvtune export`/`replay --config`.
  static Controller FromConfig(py::handle config, py::handle set) {
    const LoadedConfig c = LoadScenarioArgument(config, set);
    const std::string source = c.input_files.empty() ? "the config" : c.input_files[0].path;
    if (c.scenario.controller.type != ControllerOptions::Type::kAdrc)
      throw ConfigError(source + ": controller.type: the runtime controller is the ADRC");
    runtime::AdrcParams<double> params;
    try {
      const Simulator sim(c.scenario);
      params = AdrcRuntimeParams(c.scenario, {sim.design(0), sim.design(1), sim.design(2)});
    } catch (const std::invalid_argument& e) {
      throw ConfigError(source + ": " + e.what());
    }
    return Controller(params, Reference(c.scenario.reference));
  }

  Vec3 Step(const Vec3& y, const Vec3& r, const Vec3& rd, const Vec3& rdd) {
    Vec3 tau;
    controller_.Step(y.data(), r.data(), rd.data(), rdd.data(), tau.data());
    return tau;
  }

  // The config's reference r, ṙ, r̈ at t, then one step on it.
  Vec3 StepAt(double t, const Vec3& y) {
    if (!reference_)
      throw ConfigError(
          "Controller.step_at: a controller file has no reference; use step(y, r, rd, rdd)");
    const ReferenceSample s = reference_->Evaluate(t);
    return Step(y, {s.r[0], s.r[1], s.r[2]}, {s.rd[0], s.rd[1], s.rd[2]},
                {s.rdd[0], s.rdd[1], s.rdd[2]});
  }

  Vec3 Disturbance() const {
    return {controller_.disturbance(0), controller_.disturbance(1), controller_.disturbance(2)};
  }
  void Reset() { controller_.Reset(); }
  double Ts() const { return Ts_; }

 private:
  runtime::AdrcController<double> controller_;
  double Ts_;
  std::optional<Reference> reference_;
};

py::array_t<double> ToArray(const Vec3& v) { return py::array_t<double>(3, v.data()); }

}  // namespace

void RegisterController(py::module_& m) {
  py::class_<Controller>(
      m, "Controller",
      "The deployable ADRC (the runtime of `usvtune export`, in double), stepped once per "
      "controller period Ts from your own simulation.\n\n"
      "Controller(config, set=None): the controller a scenario config runs (a path, a JSON "
      "string or a dict, e.g. a tune result's best_config), exactly what `usvtune simulate` "
      "steps.\n"
      "Controller.from_file(path): a controller file of `usvtune export --format json`.")
      .def(py::init(&Controller::FromConfig), py::arg("config"), py::arg("set") = py::none())
      .def_static(
          "from_file",
          [](const std::string& path) {
            return Controller(LoadControllerFile(path).params, std::nullopt);
          },
          py::arg("path"), "The controller of an `usvtune export --format json` file.")
      .def(
          "step",
          [](Controller& c, const Vec3& y, const Vec3& r, const Vec3& rd, const Vec3& rdd) {
            return ToArray(c.Step(y, r, rd, rdd));
          },
          py::arg("y_meas"), py::arg("r"), py::arg("rd"), py::arg("rdd"),
          "step(y_meas, r, rd, rdd) -> tau\n\n"
          "One period: y_meas the measured pose [x, y, psi] (earth frame [m, m, rad]); r, rd, "
          "rdd the reference and its first and second time derivatives at this instant "
          "([m, m, rad], per s, per s^2). Returns tau [tau_x, tau_y, tau_n] (body frame "
          "[N, N, N m]). The first step initialises the observers from y_meas.")
      .def(
          "step_at", [](Controller& c, double t, const Vec3& y) { return ToArray(c.StepAt(t, y)); },
          py::arg("t"), py::arg("y_meas"),
          "step_at(t, y_meas) -> tau\n\n"
          "step() on the config's own reference at time t [s] (as `usvtune replay` on a log "
          "without derivative columns). Only for a controller built from a config.")
      .def_property_readonly(
          "disturbance", [](const Controller& c) { return ToArray(c.Disturbance()); },
          "The observers' total-disturbance estimates f_hat after the last step "
          "(earth-frame channel units [m/s^2, m/s^2, rad/s^2]).")
      .def_property_readonly("Ts", &Controller::Ts, "The controller period [s].")
      .def("reset", &Controller::Reset, "Back to before the first step.");
}

}  // namespace usvtune::python
