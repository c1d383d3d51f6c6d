#include "apps/verify_command.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "analysis/monte_carlo.h"
#include "analysis/scenario_partition.h"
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
#include "io/verification/verify_shard.h"

namespace usvtune::cli {
namespace {

namespace fs = std::filesystem;

int WriteDirectory(const VerifyFlags& flags, const VerifyConfig& c, const VerifyResults& res) {
  // verify and merge write the same directory: the command is verify's.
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

// The inputs may not lie inside DIR, and DIR must be replaceable (a shard's
// DIR holds verify_shard.json where a whole run's holds verify.json).
std::optional<std::string> CheckOutput(const VerifyFlags& flags, const VerifyConfig& c,
                                       const std::vector<NamedPath>& more_inputs) {
  if (flags.out.empty()) return std::nullopt;
  std::vector<NamedPath> inputs = c.input_files;
  if (!flags.gains.empty()) inputs.push_back({"the --gains file", flags.gains});
  inputs.insert(inputs.end(), more_inputs.begin(), more_inputs.end());
  if (auto why = FindInputInsideOutputDirectory({"--out", flags.out}, inputs)) return why;
  return CheckReplaceableDirectory(flags.out, OutputDirectoryPath(flags.out),
                                   flags.shard ? kVerifyShardFile : "verify.json", "verify");
}

// --shard i/N: 0 ≤ i < N (Slurm's SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT
// for --array=0-<N−1>).
std::optional<std::pair<int, int>> ParseShard(const std::string& v) {
  int i = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(v.c_str(), "%d%c%d%c", &i, &slash, &n, &extra) != 3 || slash != '/' || n < 1 ||
      i < 0 || i >= n)
    return std::nullopt;
  return std::pair(i, n);
}

// A shard: its runs in DIR/verify_shard.json, the directory replaced whole.
int WriteShard(const VerifyFlags& flags, const VerifyInputs& in, std::vector<MonteCarloRun> runs) {
  VerifyShard shard;
  shard.config = flags.config;
  shard.gains = flags.gains;
  shard.variant = flags.variant;
  shard.samples = static_cast<long long>(in.draws.size());
  shard.seed = in.config->uncertainty.seed;
  shard.shard = flags.shard->first;
  shard.shards = flags.shard->second;
  shard.runs = std::move(runs);
  const fs::path dir = OutputDirectoryPath(flags.out);
  try {
    shard.config_hash = VerifyConfigHash(*in.config, flags.gains);
    StagedDirectory staging(dir);
    WriteVerifyShard(staging.path() / kVerifyShardFile, shard);
    if (StopSignals::stop_requested()) return StopSignals::exit_code();
    staging.SwapIntoPlace();
  } catch (const OutputError& e) {
    std::cerr << "usvtune verify: error: " << e.what() << "\n";
    return kExitFailure;
  } catch (const ConfigError& e) {  // an input changed under us
    std::cerr << "usvtune verify: error: " << e.what() << "\n";
    return kExitUsage;
  }
  const auto [first, end] =
      ContiguousBlock(static_cast<int>(shard.samples), shard.shards, shard.shard);
  if (!flags.quiet)
    std::cout << "shard " << shard.shard << "/" << shard.shards << ": draws " << first << " to "
              << end - 1 << " of " << shard.samples << "; wrote "
              << (dir / kVerifyShardFile).string() << " (`usvtune merge` the " << shard.shards
              << " shard directories)\n";
  return kExitOk;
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
  cmd->add_option_function<std::string>(
         "--shard",
         [flags](const std::string& v) {
           flags->shard = ParseShard(v);
           if (!flags->shard)
             throw CLI::ValidationError("--shard", "expected i/N with 0 <= i < N, got " + v);
         },
         "Run only draw block i of N (0 <= i < N, the blocks of N MPI ranks) and write "
         "DIR/verify_shard.json; `usvtune merge` the N directories into verify's outputs")
      ->type_name("i/N");
  cmd->add_flag("--no-plots", flags->no_plots, "Do not run the plot script");
  cmd->add_flag("-q,--quiet", flags->quiet, "Nothing on stdout");
  cmd->footer(
      "A config error (the config, its uncertainty, the hull file, the gains file) exits with "
      "status 2 and writes nothing. The results are the same for any --threads, any number of "
      "MPI ranks and any --shard split (merged).");
  return {cmd, [flags] { return RunVerify(*flags); }};
}

std::string LoadVerifyInputs(const VerifyFlags& flags, const char* command,
                             const std::vector<NamedPath>& more_inputs, VerifyInputs* in) {
  const std::string prefix = std::string("usvtune ") + command + ": error: ";
  try {
    VerifyConfigOptions o;
    if (!flags.gains.empty()) in->tuned = LoadTunedGainsFile(flags.gains);
    o.tuned = in->tuned ? &*in->tuned : nullptr;
    if (!flags.variant.empty()) o.variant = flags.variant;
    o.samples = flags.samples;
    in->config = LoadVerifyConfigFile(flags.config, o);
    in->draws =
        DrawScenarios(in->config->scenario.scenario, in->config->uncertainty, &in->rejected);
    if (const auto why = CheckOutput(flags, *in->config, more_inputs)) return prefix + *why;
  } catch (const ConfigError& e) {
    return prefix + e.what();
  } catch (const std::invalid_argument& e) {
    return prefix + flags.config + ": " + e.what();
  }
  return "";
}

int ReportVerify(const VerifyFlags& flags, const VerifyInputs& in,
                 std::span<const MonteCarloRun> runs) {
  VerifyResults res{flags.config,
                    flags.gains.empty() ? "config" : flags.gains,
                    in.draws,
                    runs,
                    SummarizeMonteCarlo(runs),
                    in.rejected};
  if (!flags.quiet)
    std::cout << "config: " << flags.config << " (" << runs.size() << " draws)\n"
              << FormatVerifySummary(*in.config, res);
  return flags.out.empty() ? kExitOk : WriteDirectory(flags, *in.config, res);
}

int RunVerify(const VerifyFlags& flags) {
  if (flags.shard && flags.out.empty()) {
    std::cerr << "usvtune verify: error: --shard needs --out DIR (the shard's directory)\n";
    return kExitUsage;
  }
  VerifyInputs in;
  const std::string error = LoadVerifyInputs(flags, "verify", {}, &in);
  // Under MPI, one rank's config error must not leave the others waiting.
  if (!processes::AllOk(error.empty(), error, kExitUsage)) {
    std::cerr << error << "\n";
    return kExitUsage;
  }
  const StopSignals signals(StopSignals::Mode::kGraceful);
  MonteCarloOptions options;
  options.threads = flags.threads;
  options.steady_start = in.config->scenario.steady_start;
  options.stop = &StopSignals::stop_flag();
  // The draws this invocation covers: all, or its shard's block; every
  // process drew all of them (the same), so a shard's runs are the same
  // numbers as those draws' in a whole run.
  const int n = static_cast<int>(in.draws.size());
  const auto [shard_first, shard_end] =
      flags.shard ? ContiguousBlock(n, flags.shard->second, flags.shard->first) : std::pair(0, n);
  // Under MPI each rank runs its block of those, rank 0 gathers them in
  // draw order and writes alone.
  const auto [first, end] = processes::RunBlock(shard_end - shard_first);
  const std::vector<MonteCarloRun> mine =
      RunMonteCarlo(std::span(in.draws).subspan(shard_first + first, end - first), options);
  std::vector<MonteCarloRun> runs = processes::GatherRuns<MonteCarloRun>(mine);
  if (const int signal = processes::AgreeSignal(); signal != 0) {
    std::cerr << "usvtune verify: interrupted by " << StopSignals::name_of(signal)
              << "; nothing written\n";
    return 128 + signal;
  }
  if (!processes::IsRoot()) return kExitOk;
  if (flags.shard) return WriteShard(flags, in, std::move(runs));
  return ReportVerify(flags, in, runs);
}

}  // namespace usvtune::cli
