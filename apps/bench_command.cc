#include "apps/bench_command.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "analysis/observer_bench.h"
#include "apps/cli_checks.h"
#include "apps/exit_codes.h"
#include "apps/plot_script.h"
#include "apps/process_group.h"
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

// The other ranks' logs to rank 0, which writes them into `staging` (null:
// it only takes part). In rounds, so that rank 0 holds one log per rank at
// a time: in round k every rank r > 0 sends the k-th run of its block as
// an 8-byte length and the bytes (length 0: the run keeps no log). A first
// write error goes to *error and the rounds go on (every rank joins every
// round). Returns the bytes rank 0 received (0 elsewhere).
std::uint64_t RelayLogs(const BenchConfig& c, std::vector<std::string>& held,
                        const fs::path* staging, std::string* error) {
  const int n = static_cast<int>(c.runs.size()), ranks = processes::Size();
  std::uint64_t received = 0;
  if (ranks == 1) return received;
  int rounds = 0;
  for (int r = 0; r < ranks; ++r) {
    const auto [first, end] = ContiguousBlock(n, ranks, r);
    rounds = std::max(rounds, end - first);
  }
  for (int k = 0; k < rounds; ++k) {
    std::vector<char> mine;
    if (!processes::IsRoot() && k < static_cast<int>(held.size())) {
      const std::uint64_t length = held[k].size();
      mine.resize(sizeof length);
      std::memcpy(mine.data(), &length, sizeof length);
      mine.insert(mine.end(), held[k].begin(), held[k].end());
      std::string().swap(held[k]);  // sent: free it
    }
    const std::vector<char> all = processes::GatherBytes(mine);
    received += all.size();
    if (!processes::IsRoot()) continue;
    std::size_t at = 0;
    for (int r = 1; r < ranks; ++r) {
      const auto [first, end] = ContiguousBlock(n, ranks, r);
      if (k >= end - first) continue;
      std::uint64_t length = 0;
      std::memcpy(&length, all.data() + at, sizeof length);
      at += sizeof length;
      if (length > 0 && staging != nullptr && error->empty()) {
        try {
          AtomicFile f(BenchRunLogPath(*staging, c, first + k).string(),
                       AtomicFile::Durability::kNoSync);
          f.stream().write(all.data() + at, static_cast<std::streamsize>(length));
          f.Commit();
        } catch (const OutputError& e) {
          *error = e.what();
        }
      }
      at += length;
    }
  }
  return received;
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
  std::string error;
  const fs::path dir = OutputDirectoryPath(flags.out);
  try {
    if (!flags.gains.empty()) tuned = LoadTunedGainsFile(flags.gains);
    config = LoadBenchConfigFile(flags.config, flags.sets, tuned ? &*tuned : nullptr);
    std::vector<NamedPath> inputs = {{"the config file", flags.config}};
    if (!flags.gains.empty()) inputs.push_back({"the --gains file", flags.gains});
    inputs.insert(inputs.end(), config->inputs.begin(), config->inputs.end());
    std::optional<std::string> why = FindInputInsideOutputDirectory({"--out", flags.out}, inputs);
    if (!why) why = CheckReplaceableDirectory(flags.out, dir, "bench.json", "bench");
    if (why) error = "usvtune bench: error: " + *why;
  } catch (const ConfigError& e) {
    error = std::string("usvtune bench: error: ") + e.what();
  }
  // Under MPI, one rank's config error must not leave the others waiting.
  if (!processes::AllOk(error.empty(), error, kExitUsage)) {
    std::cerr << error << "\n";
    return kExitUsage;
  }
  const BenchConfig& c = *config;

  // The run is built in a staging directory (rank 0's) and swapped in at
  // the end, so a stop (a signal, a write error) leaves DIR as it was.
  const StopSignals signals(StopSignals::Mode::kGraceful);
  BenchOptions options;
  options.threads = flags.threads >= 0 ? flags.threads : c.threads;
  options.stop = &StopSignals::stop_flag();
  BenchTiming timing;
  timing.threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());

  // The figures draw the main runs' logs: without logs there is nothing to draw.
  const bool plots = !flags.no_plots && c.logs != BenchLogs::kNone;
  const bool root = processes::IsRoot();
  std::optional<StagedDirectory> staging;
  if (root) {
    try {
      staging.emplace(dir);
      PrepareBenchDirectory(staging->path(), c, plots);
    } catch (const OutputError& e) {
      staging.reset();  // before AllOk, which may end the job
      error = std::string("usvtune bench: error: ") + e.what();
    }
  }
  if (!processes::AllOk(error.empty(), error, kExitFailure)) {
    std::cerr << error << "\n";
    return kExitFailure;
  }
  // The plot script starts now and imports matplotlib while the runs are
  // simulated; it draws once the directory is complete (Finish below) and
  // is stopped, drawing nothing, on any early return.
  std::optional<EarlyPlotScript> plot_script;
  if (plots && root)
    plot_script.emplace("usvtune bench", PlotScriptPath("USVTUNE_PLOT_SCRIPT", "plot_bench.py"),
                        staging->path());

  // Under MPI each rank runs its contiguous block of c.runs (docs/scale_out.md).
  // Rank 0 writes its logs as they come, from the worker that ran them;
  // the other ranks keep theirs as bytes for RelayLogs.
  const auto [first, end] = processes::RunBlock(static_cast<int>(c.runs.size()));
  std::vector<std::string> held(root ? 0 : end - first);
  const std::size_t main_runs = c.scenarios.back().first_run + c.scenarios.back().variants.size();
  const BenchLogFactory write_log_from = [&](std::size_t batch) -> BenchLogCallback {
    // The callback gets the index in its batch; `batch` is where it starts in c.runs.
    return [&, batch](std::size_t k, std::span<const StepSample> samples) {
      if (StopSignals::stop_requested()) return;
      if (!root) {
        std::ostringstream bytes;
        WriteBenchLogCsv(samples, bytes);
        held[batch + k - first] = std::move(bytes).str();
        return;
      }
      const std::size_t run = batch + k;
      AtomicFile f(BenchRunLogPath(staging->path(), c, run).string(),
                   AtomicFile::Durability::kNoSync);
      WriteBenchLogCsv(samples, f.stream());
      f.Commit();
      // The same numbers as arrays for the plot script (the main runs are
      // what it draws), so that it need not parse the CSV. A log relayed
      // from another rank has none: the script parses that one.
      if (plots && run < main_runs) {
        AtomicFile a(BenchFigureDataPath(staging->path(), c.runs[run].scenario, c.runs[run].variant)
                         .string(),
                     AtomicFile::Durability::kNoSync);
        WriteBenchFigureData(samples, a.stream());
        a.Commit();
      }
    };
  };
  const auto start = std::chrono::steady_clock::now();
  std::vector<BenchResult> mine;
  // A write error on rank 0 is reported after the exchanges below, which
  // every rank joins (a rank leaving early would leave the others waiting).
  std::string write_error;
  try {
    mine = RunBenchConfig(c, options, write_log_from, &timing,
                          {static_cast<std::size_t>(first), static_cast<std::size_t>(end)});
  } catch (const OutputError& e) {
    write_error = e.what();
  }
  if (const int signal = processes::AgreeSignal(); signal != 0) {
    if (root)
      std::cerr << "usvtune bench: interrupted by " << StopSignals::name_of(signal) << "; --out "
                << flags.out << " is left as it was\n";
    return 128 + signal;
  }
  const std::vector<BenchResult> results = processes::GatherRuns<BenchResult>(mine);
  const auto relay_start = std::chrono::steady_clock::now();
  const std::uint64_t relayed =
      RelayLogs(c, held, root && write_error.empty() ? &staging->path() : nullptr, &write_error);
  const double relay_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - relay_start).count();
  // The slowest rank's matrix; everything until rank 0 has every log.
  const std::vector<BenchTiming> timings = processes::GatherRuns<BenchTiming>({&timing, 1});
  if (!root) return kExitOk;
  for (const BenchTiming& t : timings) timing.matrix_s = std::max(timing.matrix_s, t.matrix_s);
  timing.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // What the job cost in traffic, as tune's "mpi:" line (rank 0). The
  // results' gather before the relay waited for the slowest rank, so the
  // time is the transport and rank 0's writing of the logs.
  if (processes::Size() > 1 && !flags.quiet)
    std::cerr << "usvtune bench: mpi: " << processes::Size() << " ranks, " << relayed
              << " bytes of logs to rank 0 in " << relay_s << " s\n";
  if (StopSignals::stop_requested()) return Stopped(flags.out);
  try {
    if (!write_error.empty()) throw OutputError(write_error);
    WriteBenchOutputs(staging->path(), c, results, timing);
  } catch (const OutputError& e) {
    if (StopSignals::stop_requested()) return Stopped(flags.out);
    std::cerr << "usvtune bench: error: " << e.what() << "\n";
    return kExitFailure;
  }
  if (StopSignals::stop_requested()) return Stopped(flags.out);
  const int plotted = plots ? plot_script->Finish() : kExitOk;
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
