#include "apps/bench_command.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "analysis/observer_bench.h"
#include "apps/cli_checks.h"
#include "apps/exit_codes.h"
#include "apps/plot_script.h"
#include "apps/stop_signals.h"
#include "io/atomic_file.h"
#include "io/bench/bench_config_reader.h"
#include "io/bench/bench_report_writer.h"
#include "io/bench/bench_run.h"
#include "io/json_path.h"
#include "io/output_directory.h"
#include "io/output_paths.h"
#include "io/tuning/tuned_gains_reader.h"

namespace usvtune::cli {
namespace {

namespace fs = std::filesystem;

// The exit of a bench stopped by a signal, before anything was swapped in.
int Stopped(const std::string& out) {
  std::cerr << "usvtune bench: interrupted by " << StopSignals::signal_name() << "; --out " << out
            << " is left as it was\n";
  return StopSignals::exit_code();
}

}  // namespace

Subcommand AddBenchCommand(CLI::App& parent) {
  auto flags = std::make_shared<BenchFlags>();
  CLI::App* cmd = parent.add_subcommand(
      "bench",
      "Benchmark the observers: every variant of a bench config on every scenario, with the "
      "paper's Table 3 metric and more, a report, tidy CSV results, per-run logs and figures.");
  cmd->add_option("-c,--config", flags->config,
                  "JSON bench config (docs/config_reference.md \"bench\"), e.g. "
                  "configs/bench_paper.json")
      ->required()
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("--gains", flags->gains,
                  "Use the tuned gains of this `usvtune tune --out` file for every variant "
                  "instead of the config's shared gains")
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("-o,--out", flags->out,
                  "Output directory: report.md, results.csv, logs/<scenario>/<variant>.csv, "
                  "bench.json, the study CSVs, figures/ (default: bench_out)")
      ->type_name("DIR")
      ->check(NonEmptyPath());
  cmd->add_option("--set", flags->sets,
                  "Override one value of the bench document before validation; repeatable "
                  "(--set base.sim.T=20 --set scenarios.0.set=[\"sim.Ts=0.005\"])")
      ->type_name("PATH=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--threads", flags->threads,
                  "Worker threads (default: the config's \"threads\"; 0: all cores)")
      ->type_name("N")
      ->check(ThreadCount());
  cmd->add_flag("--no-plots", flags->no_plots, "Do not run the plot script");
  cmd->add_flag("-q,--quiet", flags->quiet, "Nothing on stdout");
  cmd->footer(
      "A config error (the bench config, a scenario, a variant, the gains file) exits with "
      "status 2 and writes nothing. Unstable runs are results: marked in report.md, stable = 0 "
      "in results.csv. Without Python and matplotlib the figures are skipped with one message "
      "on stderr (exit 0); a failing plot script exits 1. The run is built in DIR.tmp-PID and "
      "swapped in whole, so DIR holds the old complete run or the new one; SIGINT, SIGTERM, "
      "SIGHUP or SIGQUIT remove the staging directory and exit with 128 + the signal number.");
  return {cmd, [flags] { return RunBench(*flags); }};
}

int RunBench(const BenchFlags& flags) {
  std::optional<TunedGains> tuned;
  std::optional<BenchConfig> config;
  try {
    if (!flags.gains.empty()) tuned = LoadTunedGainsFile(flags.gains);
    config = LoadBenchConfigFile(flags.config, flags.sets, tuned ? &*tuned : nullptr);
  } catch (const ConfigError& e) {
    std::cerr << "usvtune bench: error: " << e.what() << "\n";
    return kExitUsage;
  }
  const BenchConfig& c = *config;
  const fs::path dir = OutputDirectoryPath(flags.out);
  {
    std::vector<NamedPath> inputs = {{"the config file", flags.config}};
    if (!flags.gains.empty()) inputs.push_back({"the --gains file", flags.gains});
    inputs.insert(inputs.end(), c.inputs.begin(), c.inputs.end());
    std::optional<std::string> why = FindInputInsideOutputDirectory({"--out", flags.out}, inputs);
    if (!why) why = CheckReplaceableDirectory(flags.out, dir, "bench.json", "bench");
    if (why) {
      std::cerr << "usvtune bench: error: " << *why << "\n";
      return kExitUsage;
    }
  }

  // The run is built in a staging directory and swapped in at the end, so
  // a stop (a signal, a write error) leaves DIR as it was.
  const StopSignals signals(StopSignals::Mode::kGraceful);
  BenchOptions options;
  options.threads = flags.threads >= 0 ? flags.threads : c.threads;
  options.stop = &StopSignals::stop_flag();
  BenchTiming timing;
  timing.threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());

  // The figures draw the main runs' logs: without logs there is nothing to draw.
  const bool plots = !flags.no_plots && c.logs != BenchLogs::kNone;
  std::optional<StagedDirectory> staging;
  std::vector<BenchResult> results;
  try {
    staging.emplace(dir);
    PrepareBenchDirectory(staging->path(), c, plots);
    // Each log is written by the worker that ran it, while the other
    // worker simulates.
    // The callback gets the index in its batch; `first` is where the batch starts in c.runs.
    const std::size_t main_runs = c.scenarios.back().first_run + c.scenarios.back().variants.size();
    const BenchLogFactory write_log_from = [&](std::size_t first) -> BenchLogCallback {
      return [&, first](std::size_t k, std::span<const StepSample> samples) {
        if (StopSignals::stop_requested()) return;
        const std::size_t run = first + k;
        AtomicFile f(BenchRunLogPath(staging->path(), c, run).string(),
                     AtomicFile::Durability::kNoSync);
        WriteBenchLogCsv(samples, f.stream());
        f.Commit();
        // The same numbers as arrays for the plot script (the main runs are
        // what it draws), so that it need not parse the CSV.
        if (plots && run < main_runs) {
          AtomicFile a(
              BenchFigureDataPath(staging->path(), c.runs[run].scenario, c.runs[run].variant)
                  .string(),
              AtomicFile::Durability::kNoSync);
          WriteBenchFigureData(samples, a.stream());
          a.Commit();
        }
      };
    };
    results = RunBenchConfig(c, options, write_log_from, &timing);
    if (StopSignals::stop_requested()) return Stopped(flags.out);
    WriteBenchOutputs(staging->path(), c, results, timing);
  } catch (const OutputError& e) {
    if (StopSignals::stop_requested()) return Stopped(flags.out);
    std::cerr << "usvtune bench: error: " << e.what() << "\n";
    return kExitFailure;
  }
  if (StopSignals::stop_requested()) return Stopped(flags.out);
  const int plotted =
      plots ? RunPlotScript("usvtune bench", PlotScriptPath("USVTUNE_PLOT_SCRIPT", "plot_bench.py"),
                            staging->path())
            : kExitOk;
  if (StopSignals::stop_requested()) return Stopped(flags.out);
  if (plots) {
    // The plot script's arrays are not part of the output.
    std::error_code ec;
    fs::remove_all(BenchFigureDataDirectory(staging->path()), ec);
  }
  try {
    staging->SwapIntoPlace();
  } catch (const OutputError& e) {
    std::cerr << "usvtune bench: error: " << e.what() << "\n";
    return kExitFailure;
  }
  if (!flags.quiet) {
    char times[96];
    std::snprintf(times, sizeof(times), "main matrix %.2f s, total %.2f s", timing.matrix_s,
                  timing.total_s);
    std::cout << "config: " << flags.config << " (" << c.runs.size() << " runs, " << times << ")\n"
              << FormatBenchSummary(c, results) << "wrote " << (dir / "report.md").string()
              << ", results.csv, bench.json" << (c.logs == BenchLogs::kNone ? "" : ", logs/")
              << (c.logs == BenchLogs::kAll ? ", study_logs/" : "") << (plots ? ", figures/" : "")
              << "\n";
  }
  return plotted;
}

}  // namespace usvtune::cli
