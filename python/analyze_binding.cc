// usvtune.analyze: `usvtune analyze --out DIR` from Python, its
// analysis.json (io/tuning/loop_analysis_writer.h) as a dict
// (docs/python.md, "analyze").
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "io/tuning/analyzed_controllers.h"
#include "io/tuning/loop_analysis_writer.h"
#include "python/bindings.h"
#include "python/config_argument.h"

namespace usvtune::python {
namespace {

py::object Analyze(py::handle config, py::handle gains, py::handle variant) {
  const ConfigArgument arg = ReadConfigArgument(config);
  const std::string source = arg.path ? *arg.path : arg.source;
  const std::string gains_path =
      gains.is_none() ? "" : py::cast<std::string>(py::module_::import("os").attr("fspath")(gains));
  const std::string variant_name = variant.is_none() ? "" : py::cast<std::string>(variant);
  const LoadedConfig loaded =
      arg.path ? LoadConfigFile(*arg.path) : LoadConfigText(arg.text, arg.source, arg.base_dir, {});
  std::vector<AnalyzedController> analysed;
  {
    py::gil_scoped_release release;
    analysed = AnalyzeControllers(loaded, source, gains_path, variant_name);
  }
  return ToPython(LoopAnalysisToJson(analysed, source, gains_path));
}

}  // namespace

void RegisterAnalyze(py::module_& m) {
  m.def("analyze", &Analyze, py::arg("config"), py::arg("gains") = py::none(),
        py::arg("variant") = py::none(),
        "analyze(config, gains=None, variant=None) -> dict\n\n"
        "Loop margins of the linearized discrete ADRC or PID loop per channel x, y, psi "
        "(docs/equations.md §16), as `usvtune analyze -c CONFIG --out DIR`: returns the "
        "analysis.json of DIR as a dict (per variant: gains [rad/s]; per channel: gain margins "
        "[dB], phase margin [deg], delay margin [s and samples], Ms, Mt, the noise-to-control "
        "gains [N/m, N m/rad], the closed-loop spectral radius).\n\n"
        "config: a scenario (or tune) config as a path, a JSON string or a dict.\n"
        "gains: the path of a `usvtune tune --out` results file: each of its variants, its "
        "gains applied to the config's controller (default: the config's controller).\n"
        "variant: only this variant of the gains file.\n\n"
        "The GIL is released during the analysis.");
}

}  // namespace usvtune::python
