// One pass of a run into both its metrics and its in-memory log: what
// the Python module's simulate returns (python/simulate_binding.cc) and
// what benchmarks/simulate_log_benchmark.cc times against it. The CLI
// streams its log to a file instead (apps/simulate_command.cc).
#pragma once

#include "core/sim/run_metrics.h"
#include "core/sim/simulator.h"
#include "io/run_log_writer.h"

namespace usvtune {

struct MetricsAndLogSink {
  static constexpr bool kWantsDisturbance = true;  // for the log's tauw_* columns
  MetricsAccumulator* metrics;
  RunLogRecorder* log;
  void operator()(const StepSample& s) const {
    (*metrics)(s);
    (*log)(s);
  }
};

}  // namespace usvtune
