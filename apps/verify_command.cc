#include "apps/verify_command.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "analysis/monte_carlo.h"
#include "analysis/uncertainty.h"
#include "apps/cli_checks.h"
#include "apps/exit_codes.h"
#include "apps/plot_script.h"
#include "apps/process_group.h"
#include "apps/stop_signals.h"
#include "io/atomic_file.h"
#include "io/json_path.h"
#include "io/output_directory.h"
#include "io/output_paths.h"
#include "io/tuning/tuned_gains_reader.h"
#include "io/verification/verify_config_reader.h"
#include "io/verification/verify_report_writer.h"

namespace usvtune::cli {
namespace {

namespace fs = std::filesystem;

int WriteDirectory(const VerifyFlags& flags, const VerifyConfig& c, const VerifyResults& res) {
  const fs::path dir = OutputDirectoryPath(flags.out);
  int plotted = kExitOk;
  try {
    StagedDirectory staging(dir);
    WriteVerifyOutputs(staging.path(), c, res);
    if (!flags.no_plots)
      plotted = RunPlotScript("usvtune verify",
                              PlotScriptPath("USVTUNE_PLOT_VERIFY_SCRIPT", "plot_verify.py"),
                              staging.path());
    if (StopSignals::stop_requested()) return StopSignals::exit_code();
    staging.SwapIntoPlace();
  } catch (const OutputError& e) {
    std::cerr << "usvtune verify: error: " << e.what() << "\n";
    return kExitFailure;
  }
  if (!flags.quiet)
    std::cout << "wrote " << dir.string() << "/: verify.json, runs.csv, report.md, worst_draw.json"
              << (flags.no_plots ? "" : ", figures/") << "\n";
  return plotted;
}

// The inputs may not lie inside DIR, and DIR must be replaceable.
std::optional<std::string> CheckOutput(const VerifyFlags& flags, const VerifyConfig& c) {
  if (flags.out.empty()) return std::nullopt;
  std::vector<NamedPath> inputs = c.input_files;
  if (!flags.gains.empty()) inputs.push_back({"the --gains file", flags.gains});
  if (auto why = FindInputInsideOutputDirectory({"--out", flags.out}, inputs)) return why;
  return CheckReplaceableDirectory(flags.out, OutputDirectoryPath(flags.out), "verify.json",
                                   "verify");
}

}  // namespace

Subcommand AddVerifyCommand(CLI::App& parent) {
  auto flags = std::make_shared<VerifyFlags>();
  CLI::App* cmd = parent.add_subcommand(
      "verify",
      "Monte Carlo verification: the config's scenario drawn N times from its \"uncertainty\" "
      "(identified hull covariance, plant, disturbance, noise and b0 factors), every draw run; "
      "P(stable) with its Wilson interval and percentiles of the errors and forces.");
  cmd->add_option("-c,--config", flags->config,
                  "JSON verify config: a scenario config with an \"uncertainty\" section, e.g. "
                  "configs/verify_paper.json")
      ->required()
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("--gains", flags->gains,
                  "Verify the tuned gains of this `usvtune tune --out` file (default: the "
                  "config's own controller)")
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("--variant", flags->variant,
                  "The variant to verify (LESO, GESO, HESO, NLESO, NGESO, NHESO, or PID for the "
                  "baseline; default: the config's controller)")
      ->type_name("NAME");
  cmd->add_option("--samples", flags->samples, "Number of draws, in place of uncertainty.samples")
      ->type_name("N");
  cmd->add_option("--threads", flags->threads, "Worker threads (0: all cores; default 0)")
      ->type_name("N")
      ->check(ThreadCount());
  cmd->add_option("-o,--out", flags->out,
                  "Output directory, replaced as a whole: verify.json, runs.csv, report.md, "
                  "worst_draw.json, figures/")
      ->type_name("DIR")
      ->check(NonEmptyPath());
  cmd->add_flag("--no-plots", flags->no_plots, "Do not run the plot script");
  cmd->add_flag("-q,--quiet", flags->quiet, "Nothing on stdout");
  cmd->footer(
      "A config error (the config, its uncertainty, the hull file, the gains file) exits with "
      "status 2 and writes nothing. The results are the same for any --threads.");
  return {cmd, [flags] { return RunVerify(*flags); }};
}

int RunVerify(const VerifyFlags& flags) {
  std::optional<TunedGains> tuned;
  std::optional<VerifyConfig> config;
  std::vector<Scenario> draws;
  long rejected = 0;
  std::string error;
  try {
    VerifyConfigOptions o;
    if (!flags.gains.empty()) tuned = LoadTunedGainsFile(flags.gains);
    o.tuned = tuned ? &*tuned : nullptr;
    if (!flags.variant.empty()) o.variant = flags.variant;
    o.samples = flags.samples;
    config = LoadVerifyConfigFile(flags.config, o);
    draws = DrawScenarios(config->scenario.scenario, config->uncertainty, &rejected);
    if (const auto why = CheckOutput(flags, *config)) error = "usvtune verify: error: " + *why;
  } catch (const ConfigError& e) {
    error = std::string("usvtune verify: error: ") + e.what();
  } catch (const std::invalid_argument& e) {
    error = "usvtune verify: error: " + flags.config + ": " + e.what();
  }
  // Under MPI, one rank's config error must not leave the others waiting.
  if (!processes::AllOk(error.empty(), error, kExitUsage)) {
    std::cerr << error << "\n";
    return kExitUsage;
  }
  const StopSignals signals(StopSignals::Mode::kGraceful);
  MonteCarloOptions options;
  options.threads = flags.threads;
  options.steady_start = config->scenario.steady_start;
  options.stop = &StopSignals::stop_flag();
  // Under MPI each rank runs its block of the draws (every rank drew all of
  // them, the same), rank 0 gathers them in draw order and writes alone.
  const auto [first, end] = processes::RunBlock(static_cast<int>(draws.size()));
  const std::vector<MonteCarloRun> mine =
      RunMonteCarlo(std::span(draws).subspan(first, end - first), options);
  const std::vector<MonteCarloRun> runs = processes::GatherRuns<MonteCarloRun>(mine);
  if (const int signal = processes::AgreeSignal(); signal != 0) {
    std::cerr << "usvtune verify: interrupted by " << StopSignals::name_of(signal)
              << "; nothing written\n";
    return 128 + signal;
  }
  if (!processes::IsRoot()) return kExitOk;
  VerifyResults res{flags.config,
                    flags.gains.empty() ? "config" : flags.gains,
                    draws,
                    runs,
                    SummarizeMonteCarlo(runs),
                    rejected};
  if (!flags.quiet)
    std::cout << "config: " << flags.config << " (" << runs.size() << " draws)\n"
              << FormatVerifySummary(*config, res);
  return flags.out.empty() ? kExitOk : WriteDirectory(flags, *config, res);
}

}  // namespace usvtune::cli
