// usvtune.tune: `usvtune tune --out` from Python, the same JSON
// (io/tuning/tune_results_writer.h) as a dict. The search runs without the
// GIL; Ctrl-C is honoured between evaluations (docs/python.md, "tune").
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "io/tuning/tune_config_reader.h"
#include "io/tuning/tune_results_writer.h"
#include "optimizers/tuning/tune_variants.h"
#include "python/bindings.h"
#include "python/config_argument.h"

namespace usvtune::python {
namespace {

using Clock = std::chrono::steady_clock;

// Python runs its signal handlers (KeyboardInterrupt for SIGINT) only when
// the main thread holds the GIL, which the search has released: every
// kSignalPoll the progress callback takes the GIL back for
// PyErr_CheckSignals and, on an exception, sets the stop flag that the
// tuner reads before its next evaluation (the best point is kept). Not
// every evaluation: waiting for the GIL while another Python thread holds
// it (up to the 5 ms switch interval) would slow the search.
constexpr auto kSignalPoll = std::chrono::milliseconds(50);

struct TuneInterruptedTag {};            // names the Python type only
py::object* tune_interrupted = nullptr;  // usvtune.TuneInterrupted

py::object Tune(py::handle config, py::handle variants, py::handle set, py::handle max_time,
                py::handle progress) {
  ConfigArgument arg = ReadConfigArgument(config);
  const std::vector<std::string> sets = ReadSetArgument(set);
  TuneConfig tc = arg.path ? LoadTuneConfigFile(*arg.path, sets)
                           : LoadTuneConfigText(arg.text, arg.source, arg.base_dir, sets);
  const std::string source = arg.path ? *arg.path : arg.source;
  if (!variants.is_none())
    tc.variants =
        ParseVariantList(py::isinstance<py::str>(variants)
                             ? py::cast<std::string>(variants)
                             : py::cast<std::string>(py::str(",").attr("join")(variants)));
  TuneVariantsOptions options =
      TuneSearchOptions(tc, max_time.is_none() ? -1.0 : py::cast<double>(max_time));
  std::string why;
  if (!options.IsValid(&why)) throw ConfigError(source + ": tune: " + why);

  std::atomic<bool> stop{false};
  std::optional<py::error_already_set> signal_error;
  Clock::time_point last_poll = Clock::now();
  const char* variant = "";
  options.stop = &stop;
  options.begin = [&variant](ControllerVariant v) { variant = v.name(); };
  options.progress = [&](const TuneProgress& p) {
    if (Clock::now() - last_poll < kSignalPoll || stop.load()) return;
    last_poll = Clock::now();
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!progress.is_none())
        progress(py::dict(py::arg("variant") = variant, py::arg("phase") = p.phase,
                          py::arg("evaluations") = p.evaluations, py::arg("budget") = p.budget,
                          py::arg("best_cost") = p.best_cost, py::arg("elapsed_s") = p.elapsed_s));
    } catch (py::error_already_set& e) {
      signal_error.emplace(std::move(e));
      stop.store(true);
    }
  };
  std::vector<Scenario> scenarios;
  for (const LoadedConfig& c : tc.scenarios) scenarios.push_back(c.scenario);
  TuneVariantsSummary results;
  {
    py::gil_scoped_release release;
    results = TuneVariants(scenarios, tc.base.scenario.controller, options);
  }
  py::object out = ToPython(TuneResultsToJson(results, tc, source));
  if (signal_error) {
    if (!signal_error->matches(PyExc_KeyboardInterrupt)) throw std::move(*signal_error);
    RaiseWithAttribute(*tune_interrupted,
                       "tune interrupted: the best gains so far are in this exception's .result",
                       "result", out);
  }
  return out;
}

}  // namespace

void RegisterTune(py::module_& m) {
  static py::exception<TuneInterruptedTag> interrupted(m, "TuneInterrupted",
                                                       PyExc_KeyboardInterrupt);
  interrupted.doc() =
      "A KeyboardInterrupt during tune(): .result holds the results dict of the search so far "
      "(\"interrupted\": true), the best point of each variant tuned until then.";
  tune_interrupted = &interrupted;
  m.def("tune", &Tune, py::arg("config"), py::arg("variants") = py::none(), py::kw_only(),
        py::arg("set") = py::none(), py::arg("max_time") = py::none(),
        py::arg("progress") = py::none(),
        "tune(config, variants=None, *, set=None, max_time=None, progress=None) -> dict\n\n"
        "Tune omega0, omegac (and omegad) of each observer variant, as `usvtune tune -c CONFIG "
        "--out FILE`: returns the same JSON as a dict (per variant: gains [rad/s], cost, "
        "channel metrics, evaluations, wall_time_s [s], NLopt codes; best and best_config, a "
        "ready-to-run config for simulate() or Controller()).\n\n"
        "config: a tune config (a scenario config with a \"tune\" section) as a path, a JSON "
        "string or a dict.\n"
        "variants: 'LESO,GESO' or a list of names (default: the config's tune.variants).\n"
        "set: --set overrides, as for simulate() (tune.* keys too).\n"
        "max_time: wall-clock limit [s] over all variants (default tune.max_time; 0: none).\n"
        "progress: a callable given a dict (variant, phase, evaluations, budget, best_cost, "
        "elapsed_s [s]) at most every 50 ms; an exception it raises stops the search and is "
        "re-raised.\n\n"
        "The GIL is released during the search, so other Python threads run meanwhile. "
        "Ctrl-C (KeyboardInterrupt) stops the search at the next evaluation and raises "
        "TuneInterrupted, a KeyboardInterrupt whose .result is the dict of the search so far. "
        "Same config and seed: same result.");
}

}  // namespace usvtune::python
