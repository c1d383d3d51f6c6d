// usvtune.export: `usvtune export --format F --out FILE` from Python, the
// file's text as a str (io/export/export_format.h; docs/python.md,
// "export").
#include <pybind11/pybind11.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "io/export/export_format.h"
#include "io/tuning/controller_source.h"
#include "python/bindings.h"
#include "python/config_argument.h"

namespace usvtune::python {
namespace {

std::string PathArgument(py::handle p, const char* what) {
  if (!py::hasattr(p, "__fspath__") && !py::isinstance<py::str>(p))
    throw py::type_error(std::string(what) + " must be a path (str or os.PathLike)");
  return py::cast<std::string>(py::module_::import("os").attr("fspath")(p));
}

// A tune results file (io/tuning/tune_results_writer.h) is the only input
// with a top-level "variants" array; anything else (unreadable or not JSON
// too) is read as a config, whose reader then names the problem.
bool IsTuneResultsFile(const std::string& path) {
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() && j.contains("variants") && j["variants"].is_array();
}

std::string Export(py::handle gains_or_config, const std::string& format, py::handle variant,
                   py::handle config, py::handle set, const std::string& node_name) {
  CheckExportFormat(format, node_name);
  ControllerSourceSpec spec;
  const std::string first = PathArgument(gains_or_config, "gains_or_config");
  if (IsTuneResultsFile(first)) {
    spec.gains = first;
    if (!config.is_none()) spec.config = PathArgument(config, "config");
  } else {
    if (!config.is_none())
      throw ConfigError(first + ": not a tune results file, so config= has nothing to apply");
    spec.config = first;
  }
  if (!variant.is_none()) spec.variant = py::cast<std::string>(variant);
  spec.sets = ReadSetArgument(set);
  const ControllerSource src = LoadControllerSource(spec);
  return ExportText(src.params, ExportInfo{src.source, src.variant, std::nullopt, ""}, format,
                    node_name);
}

}  // namespace

void RegisterExport(py::module_& m) {
  m.def("export", &Export, py::arg("gains_or_config"), py::arg("format") = "json",
        py::arg("variant") = py::none(), py::kw_only(), py::arg("config") = py::none(),
        py::arg("set") = py::none(), py::arg("node_name") = kDefaultRos2NodeName,
        "export(gains_or_config, format='json', variant=None, *, config=None, set=None, "
        "node_name='usvtune_controller') -> str\n\n"
        "The designed discrete controller (A_d, B_d, L, gains [rad/s], limits [N, N m], Ts [s] "
        "per channel; SPEC §14), as the text `usvtune export --format FORMAT --out FILE` "
        "writes.\n\n"
        "gains_or_config: the path of a `usvtune tune --out` results file (its variant's gains "
        "on its best_config, or on config=) or of a scenario config (its ADRC).\n"
        "format: 'json' (the runtime's controller file), 'c-header', 'ros2-yaml' or 'matlab'.\n"
        "variant: the variant of the results file (default: its best).\n"
        "config: with a results file, the scenario config path the gains are applied to.\n"
        "set: --set overrides of the config, as for simulate().\n"
        "node_name: ros2-yaml: the node the parameters belong to.");
}

}  // namespace usvtune::python
