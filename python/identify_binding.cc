// usvtune.identify: `usvtune identify --out` from Python, the same hull.json
// (io/identification/hull_file.h) as a dict. The fit runs without the GIL
// (docs/python.md, "identify").
#include <glog/logging.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "io/identification/hull_file.h"
#include "io/identification/ident_config_reader.h"
#include "io/identification/identification_run.h"
#include "optimizers/identification/solver/hull_identifier.h"
#include "python/bindings.h"
#include "python/config_argument.h"

namespace usvtune::python {
namespace {

struct IdentificationFailedTag {};            // names the Python type only
py::object* identification_failed = nullptr;  // usvtune.IdentificationFailed

// One path (str or os.PathLike) or a sequence of them, as given: hull.json
// records them as the CLI records its --log arguments.
std::vector<std::string> ReadLogPaths(py::handle logs) {
  const py::module_ os = py::module_::import("os");
  if (py::isinstance<py::str>(logs) || py::hasattr(logs, "__fspath__"))
    return {py::cast<std::string>(os.attr("fspath")(logs))};
  std::vector<std::string> paths;
  for (py::handle l : py::iter(logs)) paths.push_back(py::cast<std::string>(os.attr("fspath")(l)));
  if (paths.empty()) throw py::value_error("identify: logs is empty (give at least one CSV)");
  return paths;
}

py::object Identify(py::handle logs, py::handle config, py::handle set) {
  const std::vector<std::string> paths = ReadLogPaths(logs);
  const std::vector<std::string> sets = ReadSetArgument(set);
  IdentConfig c;
  if (config.is_none()) {
    c = LoadIdentConfigFile("", sets);
  } else {
    const ConfigArgument a = ReadConfigArgument(config);
    c = a.path ? LoadIdentConfigFile(*a.path, sets) : LoadIdentConfigText(a.text, a.source, sets);
  }
  HullIdentificationResult result;
  std::vector<IdentificationLog> data;
  {
    py::gil_scoped_release release;
    data = ReadIdentificationLogs(paths, c);
    // As in `usvtune identify`: the warnings and the failure message say
    // what Ceres would print through glog; only FATAL stays.
    FLAGS_minloglevel = google::GLOG_FATAL;
    result = IdentifyHull(data, c.identifier);
  }
  if (result.failure != HullFitFailure::kNone) {
    RaiseWithAttribute(*identification_failed,
                       "identify: the fit failed: " + result.failure_message, "table",
                       py::str(IdentificationTable(result, data)));
  }
  return ToPython(HullResultJson(result, paths, c.resolved));
}

}  // namespace

void RegisterIdentify(py::module_& m) {
  static py::exception<IdentificationFailedTag> failed(m, "IdentificationFailed",
                                                       PyExc_RuntimeError);
  failed.doc() =
      "identify() reached no usable θ (the fit failed or left parameters undetermined, the "
      "CLI's exit 3): the message names them, .table is the CLI's table of what the fit reached.";
  identification_failed = &failed;
  m.def("identify", &Identify, py::arg("logs"), py::arg("config") = py::none(), py::kw_only(),
        py::arg("set") = py::none(),
        "identify(logs, config=None, *, set=None) -> dict\n\n"
        "Identify the hull parameters m11 … Nrr (equations.md §13) from logged data, as "
        "`usvtune identify --log LOG... -c CONFIG --out hull.json`: returns the same JSON as a "
        "dict (params [kg, kg m^2, kg/s, …, as vessel.params], std, ci95, flags, correlation, "
        "noise_std, nrmse, samples, solver (time_s [s]), warnings, logs, config). "
        "dict[\"params\"] is usable as a config's vessel.params; json.dump it for "
        "vessel.params_file.\n\n"
        "logs: a CSV path (str or os.PathLike) or a list of them, fitted jointly with one θ "
        "(t, tau_* or actuator columns, and x,y,psi and/or u,v,r; a simulate --out log works).\n"
        "config: an identification config (docs/config_reference.md, \"identify config\") as "
        "a path, a JSON string or a dict; None: every key at its default.\n"
        "set: --set overrides, as for simulate().\n\n"
        "A bad config or log raises ConfigError naming the file, line or JSON path. A failed "
        "fit raises IdentificationFailed (nothing is returned, as the CLI writes no hull.json). "
        "The GIL is released during the fit. Same logs and config: same numbers.");
}

}  // namespace usvtune::python
