// usvtune.verify: `usvtune verify --out DIR` from Python, its verify.json
// (io/verification/verify_report_writer.h) as a dict. The draws run without
// the GIL (docs/python.md, "verify").
#include <pybind11/pybind11.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/monte_carlo.h"
#include "analysis/uncertainty.h"
#include "io/tuning/tuned_gains_reader.h"
#include "io/verification/verify_config_reader.h"
#include "io/verification/verify_report_writer.h"
#include "python/bindings.h"
#include "python/config_argument.h"

namespace usvtune::python {
namespace {

std::optional<std::string> OptionalPath(py::handle p) {
  if (p.is_none()) return std::nullopt;
  return py::cast<std::string>(py::module_::import("os").attr("fspath")(p));
}

py::object Verify(py::handle config, py::handle gains, py::handle variant, py::handle samples,
                  int threads) {
  const ConfigArgument arg = ReadConfigArgument(config);
  const std::string source = arg.path ? *arg.path : arg.source;
  const std::optional<std::string> gains_path = OptionalPath(gains);
  std::optional<TunedGains> tuned;
  if (gains_path) tuned = LoadTunedGainsFile(*gains_path);
  VerifyConfigOptions o;
  o.tuned = tuned ? &*tuned : nullptr;
  if (!variant.is_none()) o.variant = py::cast<std::string>(variant);
  if (!samples.is_none()) o.samples = py::cast<long long>(samples);
  const VerifyConfig c = arg.path ? LoadVerifyConfigFile(*arg.path, o)
                                  : LoadVerifyConfigText(arg.text, arg.source, arg.base_dir, o);
  std::vector<Scenario> draws;
  std::vector<MonteCarloRun> runs;
  long rejected = 0;
  {
    py::gil_scoped_release release;
    try {
      // As the CLI (apps/verify_command.cc): a draw the simulator rejects
      // is a config error.
      draws = DrawScenarios(c.scenario.scenario, c.uncertainty, &rejected);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(source + ": " + e.what());
    }
    MonteCarloOptions options;
    options.threads = threads;
    options.steady_start = c.scenario.steady_start;
    runs = RunMonteCarlo(draws, options);
  }
  const VerifyResults res{source, gains_path.value_or("config"), draws,
                          runs,   SummarizeMonteCarlo(runs),     rejected};
  return ToPython(VerifyJson(c, res));
}

}  // namespace

void RegisterVerify(py::module_& m) {
  m.def("verify", &Verify, py::arg("config"), py::arg("gains") = py::none(),
        py::arg("variant") = py::none(), py::arg("samples") = py::none(), py::kw_only(),
        py::arg("threads") = 0,
        "verify(config, gains=None, variant=None, samples=None, *, threads=0) -> dict\n\n"
        "Monte Carlo verification, as `usvtune verify -c CONFIG --out DIR`: returns the "
        "verify.json of DIR as a dict (the resolved config and uncertainty, P(stable) with its "
        "Wilson interval, percentiles of the errors [m, rad] and forces [N, N m], the worst draw "
        "and every run).\n\n"
        "config: a verify config (a scenario config with an \"uncertainty\" section, e.g. "
        "configs/verify_paper.json) as a path, a JSON string or a dict.\n"
        "gains: the path of a `usvtune tune --out` results file whose tuned gains [rad/s] "
        "replace the config's (default: the config's own controller).\n"
        "variant: the variant to verify ('LESO', …, or 'PID'; default: the config's "
        "controller).\n"
        "samples: the number of draws, in place of uncertainty.samples.\n"
        "threads: worker threads (0: all cores); the result is the same for any count.\n\n"
        "The GIL is released while the draws run. Same config and seed: same result.");
}

}  // namespace usvtune::python
