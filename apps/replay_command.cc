#include "apps/replay_command.h"

#include <iostream>
#include <memory>
#include <optional>

#include "apps/cli_checks.h"
#include "apps/exit_codes.h"
#include "apps/stop_signals.h"
#include "core/model/reference.h"
#include "io/atomic_file.h"
#include "io/csv_table.h"
#include "io/export/controller_file_reader.h"
#include "io/export/replay_log.h"
#include "io/json_path.h"
#include "runtime/adrc_controller.h"

namespace usvtune::cli {

Subcommand AddReplayCommand(CLI::App& parent) {
  auto flags = std::make_shared<ReplayFlags>();
  CLI::App* cmd = parent.add_subcommand(
      "replay",
      "Step the runtime controller (double) on a logged measurement and reference sequence "
      "and write its tau and f_hat per step: what the deployed controller commands on that log.");
  AddControllerSourceOptions(cmd, &flags->source);
  cmd->add_option("--controller", flags->controller,
                  "A controller file of `usvtune export --format json` instead of "
                  "--gains/--config (the log must then hold the reference derivatives)")
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("-l,--log", flags->log,
                  "CSV log: t, x_meas, y_meas, psi_meas, xd, yd, psid [, xd_dot, yd_dot, "
                  "psid_dot, xd_ddot, yd_ddot, psid_ddot]; a `simulate --out` log works")
      ->required()
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("-o,--out", flags->out, "CSV written: t,tau_x,tau_y,tau_n,fhat_x,fhat_y,fhat_n")
      ->required()
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_flag("-q,--quiet", flags->quiet, "Do not print what was written");
  cmd->footer(
      "Without the derivative columns, r_dot and r_ddot are the scenario's reference at the "
      "log's t. Exit status 2 and nothing written on a bad input.");
  return {cmd, [flags] { return RunReplay(*flags); }};
}

int RunReplay(const ReplayFlags& flags) {
  const char* kPrefix = "usvtune replay: error: ";
  const StopSignals signals(StopSignals::Mode::kExitNow);
  runtime::AdrcParams<double> params;
  std::optional<Reference> reference;
  ReplayLog log;
  try {
    std::vector<NamedPath> inputs;
    if (!flags.controller.empty()) {
      if (!flags.source.gains.empty() || !flags.source.config.empty() ||
          !flags.source.variant.empty() || !flags.source.sets.empty())
        throw ConfigError("--controller: give either it or --gains/--config, not both");
      params = LoadControllerFile(flags.controller).params;
      inputs.push_back({"the --controller file", flags.controller});
    } else {
      ControllerSource src = LoadControllerSource(flags.source);
      params = src.params;
      reference.emplace(src.scenario.reference);
      inputs = src.input_files;
    }
    inputs.push_back({"the --log file", flags.log});
    const NamedPath outputs[] = {{"--out", flags.out}};
    if (const auto clash = FindOutputClash(outputs, inputs)) throw ConfigError(*clash);
    log = LoadReplayLog(flags.log);
    if (!log.has_derivatives && !reference)
      throw ConfigError(flags.log +
                        ": has no reference derivative columns (xd_dot, …, psid_ddot), which "
                        "--controller needs (it has no scenario reference)");
  } catch (const ConfigError& e) {
    std::cerr << kPrefix << e.what() << "\n";
    return kExitUsage;
  } catch (const CsvError& e) {
    std::cerr << kPrefix << e.what() << "\n";
    return kExitUsage;
  }

  try {
    AtomicFile file(flags.out);
    WriteReplayHeader(file.stream());
    runtime::AdrcController<double> controller(params);
    for (std::size_t k = 0; k < log.t.size(); ++k) {
      ReplayRow row{log.t[k], {}, {}};
      if (log.has_derivatives) {
        controller.Step(log.y[k].data(), log.r[k].data(), log.rd[k].data(), log.rdd[k].data(),
                        row.tau.data());
      } else {
        // The simulator's rd, rdd at this t: its own reference, evaluated
        // at the same (logged, round-trip) time.
        const ReferenceSample ref = reference->Evaluate(log.t[k]);
        controller.Step(log.y[k].data(), log.r[k].data(), ref.rd.data(), ref.rdd.data(),
                        row.tau.data());
      }
      for (int i = 0; i < 3; ++i) row.f_hat[i] = controller.disturbance(i);
      WriteReplayRow(file.stream(), row);
    }
    file.Commit();
  } catch (const OutputError& e) {
    std::cerr << kPrefix << e.what() << "\n";
    return kExitFailure;
  }
  if (!flags.quiet) std::cout << "wrote " << flags.out << " (" << log.t.size() << " rows)\n";
  return kExitOk;
}

}  // namespace usvtune::cli
