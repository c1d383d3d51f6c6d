#include "apps/simulate_command.h"

#include <iostream>
#include <memory>
#include <optional>

#include "apps/cli_checks.h"
#include "apps/exit_codes.h"
#include "apps/stop_signals.h"
#include "core/sim/run_metrics.h"
#include "core/sim/simulator.h"
#include "io/atomic_file.h"
#include "io/config_reader.h"
#include "io/output_paths.h"
#include "io/run_log_writer.h"
#include "io/summary_writer.h"

namespace usvtune::cli {
namespace {

// One pass feeds both the metrics and the log, each row written out as it
// is produced (a long run's log never sits in memory). Declaring
// kWantsDisturbance makes the simulator compute τ_w for the log's tauw_*
// columns, a cost the metrics-only run does not pay.
struct LoggingSink {
  static constexpr bool kWantsDisturbance = true;
  MetricsAccumulator* metrics;
  RunLogStreamSink* log;
  void operator()(const StepSample& s) const {
    (*metrics)(s);
    (*log)(s);
  }
};

}  // namespace

Subcommand AddSimulateCommand(CLI::App& parent) {
  auto flags = std::make_shared<SimulateFlags>();
  CLI::App* cmd = parent.add_subcommand(
      "simulate",
      "Run one simulation of a config: the closed loop of equations.md §9 (or an open-loop input), "
      "once, with the metrics of the run summary.");
  cmd->add_option("-c,--config", flags->config,
                  "JSON scenario config (docs/config_reference.md), e.g. configs/paper.json")
      ->required()
      ->type_name("FILE");
  cmd->add_option("--set", flags->sets,
                  "Override one config value before validation; repeatable, applied in order. "
                  "PATH is dotted, numeric segments index arrays (disturbance.0.amplitude); "
                  "VALUE is JSON, or a plain string when it is not valid JSON "
                  "(--set controller.observer=GESO --set sim.T=200 "
                  "--set controller.omega0=[5,5,5])")
      ->type_name("PATH=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("-o,--out", flags->out,
                  "Write the run log CSV here: one row per controller period, columns "
                  "t,x,y,psi,u,v,r,xd,yd,psid,tau_x,tau_y,tau_n,tauw_x,tauw_y,tauw_n,"
                  "fhat_x,fhat_y,fhat_n,x_meas,y_meas,psi_meas")
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("-s,--summary", flags->summary,
                  "Write the run summary JSON here: per-channel rms_error, max_steady_error, "
                  "iae, effort, tau_rms (open loop: effort, tau_rms and state_range); "
                  "stability status; the resolved config")
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_flag("-q,--quiet", flags->quiet, "Do not print the summary table on stdout");
  cmd->footer(
      "Outputs are written atomically (a temporary file, then a rename). A config error, or an "
      "output that names one of the inputs, exits with status 2 and writes nothing; an unstable "
      "run still writes its outputs and exits 0, its status being in the summary. SIGINT, "
      "SIGTERM, SIGHUP or SIGQUIT stop the run at once, remove the temporaries and exit with "
      "128 + the signal number.");
  return {cmd, [flags] { return RunSimulate(*flags); }};
}

int RunSimulate(const SimulateFlags& flags) {
  const char* kPrefix = "usvtune simulate: error: ";
  // Before the first temporary exists, so that none outlives a signal.
  const StopSignals signals(StopSignals::Mode::kExitNow);
  std::optional<LoadedConfig> config;
  try {
    config = LoadConfigFile(flags.config, flags.sets);
  } catch (const ConfigError& e) {
    std::cerr << kPrefix << e.what() << "\n";
    return kExitUsage;
  }
  const NamedPath outputs[] = {{"--out", flags.out}, {"--summary", flags.summary}};
  if (const auto clash = FindOutputClash(outputs, config->input_files)) {
    std::cerr << kPrefix << *clash << "\n";
    return kExitUsage;
  }
  // The summary JSON holds the resolved config, whose paths must be UTF-8.
  if (!flags.summary.empty())
    if (const auto bad = FindNonUtf8(config->resolved, "the resolved config")) {
      std::cerr << kPrefix << *bad << " is not valid UTF-8, which the --summary JSON cannot hold "
                << "(rename the file, or leave out --summary)\n";
      return kExitUsage;
    }

  // Temporaries are created before the run, so that an unwritable
  // directory fails in a second rather than after the simulation.
  std::optional<AtomicFile> csv_file, summary_file;
  try {
    if (!flags.out.empty()) csv_file.emplace(flags.out);
    if (!flags.summary.empty()) summary_file.emplace(flags.summary);
  } catch (const OutputError& e) {
    std::cerr << kPrefix << e.what() << "\n";
    return kExitFailure;
  }

  const Simulator simulator(config->scenario);
  const SimOptions& sim = config->scenario.sim;
  MetricsAccumulator metrics(sim.Ts, sim.steps(), config->steady_start);
  std::optional<RunLogStreamSink> log;
  RunStatus status;
  if (csv_file) {
    WriteRunLogHeader(csv_file->stream());
    log.emplace(csv_file->stream());
    status = simulator.Run(LoggingSink{&metrics, &*log});
  } else {
    status = simulator.Run(metrics);
  }
  const RunSummary summary = metrics.Finish(status);

  try {
    if (csv_file) csv_file->Commit();
    if (summary_file) {
      summary_file->stream() << SummaryToJson(summary, *config).dump(2) << "\n";
      summary_file->Commit();
    }
  } catch (const OutputError& e) {
    std::cerr << kPrefix << e.what() << "\n";
    return kExitFailure;
  }

  if (!flags.quiet) {
    std::cout << "config: " << flags.config << "\n" << FormatSummaryTable(summary, *config);
    if (csv_file) std::cout << "wrote " << flags.out << " (" << log->rows() << " rows)\n";
    if (summary_file) std::cout << "wrote " << flags.summary << "\n";
  }
  return kExitOk;
}

}  // namespace usvtune::cli
