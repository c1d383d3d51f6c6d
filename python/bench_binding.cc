// usvtune.bench: `usvtune bench` from Python without its directory: the
// bench.json manifest (io/bench/bench_report_writer.h) and the main runs'
// metrics (results.csv) as one dict; no logs, report.md or figures
// (docs/python.md, "bench"). The runs go without the GIL.
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "analysis/observer_bench.h"
#include "io/bench/bench_config_reader.h"
#include "io/bench/bench_report_writer.h"
#include "io/bench/bench_run.h"
#include "io/tuning/tuned_gains_reader.h"
#include "python/bindings.h"
#include "python/config_argument.h"

namespace usvtune::python {
namespace {

py::object Bench(py::handle config, py::handle set, py::handle gains, py::handle threads) {
  std::optional<TunedGains> tuned;
  if (!gains.is_none()) {
    const ConfigArgument g = ReadConfigArgument(gains);
    tuned = g.path ? LoadTunedGainsFile(*g.path) : ReadTunedGainsText(g.text, g.source);
  }
  const TunedGains* t = tuned ? &*tuned : nullptr;
  const BenchConfig c = LoadConfigArgument(
      config, set,
      [t](const std::string& p, const auto& s) { return LoadBenchConfigFile(p, s, t); },
      [t](const std::string& text, const std::string& src, const auto& dir, const auto& s) {
        return LoadBenchConfigText(text, src, dir, s, t);
      });
  BenchOptions options;
  options.threads = threads.is_none() ? c.threads : py::cast<int>(threads);
  if (options.threads < 0) throw py::value_error("bench: threads must be >= 0 (0: all cores)");
  BenchTiming timing;
  timing.threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  std::vector<BenchResult> results;
  {
    py::gil_scoped_release release;
    results = RunBenchConfig(c, options, nullptr, &timing);
  }
  nlohmann::ordered_json out = BenchManifestJson(c, results, timing);
  out["results"] = BenchResultsJson(c, results);
  return ToPython(out);
}

}  // namespace

void RegisterBench(py::module_& m) {
  m.def("bench", &Bench, py::arg("config"), py::kw_only(), py::arg("set") = py::none(),
        py::arg("gains") = py::none(), py::arg("threads") = py::none(),
        "bench(config, *, set=None, gains=None, threads=None) -> dict\n\n"
        "Benchmark the observers, as `usvtune bench -c CONFIG`: every variant of a bench "
        "config on every scenario, the paper's Table 3 metric and more. Returns the content of "
        "the CLI's bench.json (config, gains, logs, channels, metrics, scenarios with their "
        "stability, studies, timing: matrix_s, total_s [s], threads) with one more key, "
        "\"results\": {scenario: {variant: {channel: {metric: value, ..., \"stable\": bool}}}}, "
        "results.csv's numbers (errors in m for x, y and rad for psi; None where a metric is "
        "undefined).\n\n"
        "Nothing is written: no logs, report.md, study CSVs or figures (bench.json's \"logs\" "
        "still names the config's choice); use the CLI for the directory.\n\n"
        "config: a bench config (docs/config_reference.md, \"bench\") as a path, a JSON string "
        "or a dict.\n"
        "set: --set overrides of the bench document, as for simulate().\n"
        "gains: the tuned gains of a `usvtune tune --out` file or a tune() result (a path, a "
        "JSON string or a dict), used for every variant instead of the config's shared gains.\n"
        "threads: worker threads (default: the config's \"threads\"; 0: all cores).\n\n"
        "A bad config raises ConfigError naming the file and JSON path. The GIL is released "
        "during the runs. Same config: same numbers, whatever the threads.");
}

}  // namespace usvtune::python
