// usvtune.simulate and usvtune.Run: one run of a config, as `usvtune
// simulate --out --summary` writes it (io/run_log_writer.h,
// io/summary_writer.h), the log kept in memory instead of a CSV.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "core/sim/run_metrics.h"
#include "core/sim/simulator.h"
#include "io/config_reader.h"
#include "io/run_log_writer.h"
#include "io/run_recorder.h"
#include "io/summary_writer.h"
#include "python/bindings.h"
#include "python/config_argument.h"

namespace usvtune::python {
namespace {

// The rows of the log (row-major, kRunLogColumns doubles each) and the
// summary; a column is a strided view of `rows`, no copy.
// The recorder itself, not a copy of its rows: a 100 s run's log is 1.8 MB,
// and copying it was most of the call's overhead (benchmarks/RESULTS.md).
struct Run {
  explicit Run(long periods) : log(periods) {}
  RunLogRecorder log;
  py::object summary;
  const std::vector<RunLogRow>& rows() const { return log.rows(); }
};

Run Simulate(py::handle config, py::handle set) {
  const LoadedConfig loaded = LoadScenarioArgument(config, set);
  const SimOptions& sim = loaded.scenario.sim;
  MetricsAccumulator metrics(sim.Ts, sim.steps(), loaded.steady_start);
  Run run(sim.steps());
  RunStatus status;
  {
    // The run touches no Python object: other threads may run meanwhile.
    py::gil_scoped_release release;
    const Simulator simulator(loaded.scenario);
    status = simulator.Run(MetricsAndLogSink{&metrics, &run.log});
  }
  run.summary = ToPython(SummaryToJson(metrics.Finish(status), loaded));
  return run;
}

// Column `c` of the log: a read-only view into the Run, which it keeps alive.
py::array Column(py::object self, int c) {
  const Run& run = py::cast<const Run&>(self);
  const double* first = run.rows().empty() ? nullptr : run.rows().front().data() + c;
  py::array a(py::dtype::of<double>(), {static_cast<py::ssize_t>(run.rows().size())},
              {static_cast<py::ssize_t>(sizeof(RunLogRow))}, first, self);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace

void RegisterSimulate(py::module_& m) {
  py::class_<Run> run(m, "Run",
                      "One simulation: the log as NumPy arrays named like the columns of "
                      "`usvtune simulate --out` (one value per controller period), and the "
                      "summary of `--summary` as a dict.\n\n"
                      "Columns: t [s]; x, y [m], psi [rad] (earth frame); u, v [m/s], r [rad/s] "
                      "(body frame); xd, yd [m], psid [rad] (the reference); tau_x, tau_y [N], "
                      "tau_n [N m] (the command, body frame); tauw_x, tauw_y [N], tauw_n [N m] "
                      "(the disturbance, body frame); fhat_x, fhat_y [m/s^2], fhat_n [rad/s^2] "
                      "(the observers' estimates, earth frame); x_meas, y_meas [m], psi_meas "
                      "[rad] (the measured pose). Each array is a read-only view of the run's "
                      "buffer (no copy).");
  for (int c = 0; c < kRunLogColumns; ++c)
    run.def_property_readonly(
        std::string(kRunLogHeader[c]).c_str(), [c](py::object self) { return Column(self, c); },
        ("Column " + std::string(kRunLogHeader[c]) + " of the log").c_str());
  py::tuple names(kRunLogColumns);
  for (int c = 0; c < kRunLogColumns; ++c) names[c] = py::str(std::string(kRunLogHeader[c]));
  run.attr("columns") = names;
  run.def_readonly("summary", &Run::summary,
                   "The run summary (the `simulate --summary` JSON): stable, per-channel "
                   "rms_error [m|rad], max_steady_error, iae [m s|rad s], effort, tau_rms "
                   "[N|N m], the resolved config.");
  run.def(
      "__len__", [](const Run& r) { return r.rows().size(); }, "Rows of the log.");
  run.def(
      "to_pandas",
      [](py::object self) {
        const py::module_ pandas = py::module_::import("pandas");
        py::dict data;
        for (int c = 0; c < kRunLogColumns; ++c)
          data[py::str(std::string(kRunLogHeader[c]))] = Column(self, c);
        return pandas.attr("DataFrame")(data);
      },
      "The log as a pandas.DataFrame, one column per log column (needs pandas).");
  run.def("__repr__", [](const Run& r) {
    return "<usvtune.Run " + std::to_string(r.rows().size()) +
           " rows, stable=" + py::cast<std::string>(py::str(r.summary["stable"])) + ">";
  });

  m.def("simulate", &Simulate, py::arg("config"), py::arg("set") = py::none(),
        "simulate(config, set=None) -> Run\n\n"
        "Run one simulation of a scenario config, as `usvtune simulate -c CONFIG --set ...`.\n\n"
        "config: a path to a JSON config (docs/config_reference.md), a JSON string or a dict; "
        "relative file names in a string or dict resolve against the working directory.\n"
        "set: the --set overrides: 'PATH=VALUE', a list of them, or a dict {PATH: value}, "
        "e.g. {'controller.observer': 'GESO', 'sim.T': 200}.\n\n"
        "Returns a Run: the log columns as NumPy arrays (same doubles as the CLI's CSV) and "
        ".summary. Raises ConfigError on a bad config. The GIL is released during the run.");
}

}  // namespace usvtune::python
