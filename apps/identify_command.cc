#include "apps/identify_command.h"

#include <glog/logging.h>

#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "apps/cli_checks.h"
#include "apps/exit_codes.h"
#include "apps/stop_signals.h"
#include "io/atomic_file.h"
#include "io/identification/hull_file.h"
#include "io/identification/ident_config_reader.h"
#include "io/identification/identification_log_reader.h"
#include "io/identification/identification_run.h"
#include "io/json_path.h"
#include "io/output_paths.h"
#include "optimizers/identification/solver/hull_identifier.h"

namespace usvtune::cli {

Subcommand AddIdentifyCommand(CLI::App& parent) {
  auto flags = std::make_shared<IdentifyFlags>();
  CLI::App* cmd = parent.add_subcommand(
      "identify",
      "Identify the hull parameters m11 … Nrr (equations.md §13) from logged data: "
      "multiple-shooting "
      "output error in Ceres, std, 95% intervals and correlations, hold-out validation.");
  cmd->add_option("-l,--log", flags->logs,
                  "Log CSV with t,tau_x,tau_y,tau_n and x,y,psi and/or u,v,r (a `simulate --out` "
                  "log works); repeatable: several logs are fitted jointly with one θ")
      ->required()
      ->type_name("FILE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("-c,--config", flags->config,
                  "Identification config JSON (docs/config_reference.md, \"identify config\"); "
                  "default: every key at its default")
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("--set", flags->sets,
                  "Override one ident config value (PATH=VALUE, as for simulate); repeatable")
      ->type_name("PATH=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("-o,--out", flags->out,
                  "Write hull.json here: θ, std, 95% intervals, correlations, NRMSE, the Ceres "
                  "run, warnings; usable as vessel.params_file")
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_flag("-q,--quiet", flags->quiet, "Do not print the table on stdout");
  cmd->footer(
      "A bad config or log, or an --out that names one of the inputs, exits with status 2 and "
      "writes nothing; a fit that fails or leaves parameters undetermined exits with status 3, "
      "naming them, and writes nothing; hull.json is written atomically. SIGINT, SIGTERM, SIGHUP "
      "or SIGQUIT stop the fit at once, remove the temporary and exit with 128 + the signal "
      "number.");
  return {cmd, [flags] { return RunIdentify(*flags); }};
}

int RunIdentify(const IdentifyFlags& flags) {
  const char* kPrefix = "usvtune identify: error: ";
  // Before the temporary exists, so that a signal always finds it.
  const StopSignals signals(StopSignals::Mode::kExitNow);
  std::optional<IdentConfig> config;
  std::vector<IdentificationLog> logs;
  try {
    config = LoadIdentConfigFile(flags.config, flags.sets);
    logs = ReadIdentificationLogs(flags.logs, *config);
  } catch (const ConfigError& e) {
    std::cerr << kPrefix << e.what() << "\n";
    return kExitUsage;
  } catch (const CsvError& e) {
    std::cerr << kPrefix << e.what() << "\n";
    return kExitUsage;
  }
  std::vector<NamedPath> inputs = config->input_files, log_paths;
  for (const std::string& path : flags.logs) log_paths.push_back({"the log file", path});
  inputs.insert(inputs.end(), log_paths.begin(), log_paths.end());
  const NamedPath outputs[] = {{"--out", flags.out}};
  if (const auto clash = FindOutputClash(outputs, inputs)) {
    std::cerr << kPrefix << *clash << "\n";
    return kExitUsage;
  }
  // hull.json records the log paths and the resolved config.
  if (!flags.out.empty()) {
    std::optional<std::string> bad = FindNonUtf8(log_paths);
    if (!bad) bad = FindNonUtf8(config->resolved, "the resolved config");
    if (bad) {
      std::cerr << kPrefix << *bad
                << " is not valid UTF-8, which the --out JSON cannot hold (rename the file, or "
                   "leave out --out)\n";
      return kExitUsage;
    }
  }
  std::optional<AtomicFile> out;
  try {
    if (!flags.out.empty()) out.emplace(flags.out);
  } catch (const OutputError& e) {
    std::cerr << kPrefix << e.what() << "\n";
    return kExitFailure;
  }
  // Ceres reports through glog: a rank-deficient covariance, a rejected
  // trial step or a failed evaluation would print to stderr (ERROR lines
  // and glog's "Logging before InitGoogleLogging()" included), also under
  // --quiet. Our warnings and the failure message say all of it, so only
  // a FATAL line, before the abort it announces, may still appear.
  FLAGS_minloglevel = google::GLOG_FATAL;
  HullIdentificationResult result;
  try {
    result = IdentifyHull(logs, config->identifier);
  } catch (const std::invalid_argument& e) {
    // What the readers cannot see: no channel to fit left, and the like.
    std::cerr << kPrefix << e.what() << "\n";
    return kExitUsage;
  }
  // A failed or undetermined fit has no usable θ: a hull.json would be
  // taken as one by vessel.params_file, so none is written. The table still
  // shows what the fit reached, for the diagnosis.
  if (result.failure != HullFitFailure::kNone) {
    if (!flags.quiet) std::cout << IdentificationTable(result, logs);
    std::cerr << kPrefix << "the fit failed: " << result.failure_message << "; nothing written\n";
    return kExitFitFailed;
  }
  try {
    if (out) {
      out->stream() << HullResultJson(result, flags.logs, config->resolved).dump(2) << "\n";
      out->Commit();
    }
  } catch (const OutputError& e) {
    std::cerr << kPrefix << e.what() << "\n";
    return kExitFailure;
  }
  if (!flags.quiet) {
    std::cout << IdentificationTable(result, logs);
    if (out) std::cout << "wrote " << flags.out << "\n";
  }
  return kExitOk;
}

}  // namespace usvtune::cli
