#include "apps/bench_command.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "apps/exit_codes.h"
#include "benchmarks/observer_bench.h"
#include "io/atomic_file.h"
#include "io/bench_config_reader.h"
#include "io/bench_report_writer.h"
#include "io/json_path.h"
#include "io/tuned_gains_reader.h"

#ifndef USVTUNE_PLOT_SCRIPT
#define USVTUNE_PLOT_SCRIPT "tools/plot_bench.py"
#endif

namespace usvtune::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Runs argv (no shell) and returns its exit status, or -1 when it could not
// be started; `silent` sends its stdout and stderr to /dev/null.
int RunProcess(const std::vector<std::string>& argv, bool silent) {
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (silent) {
      const int null = ::open("/dev/null", O_WRONLY);
      if (null >= 0) {
        ::dup2(null, STDOUT_FILENO);
        ::dup2(null, STDERR_FILENO);
      }
    }
    std::vector<char*> c;
    for (const std::string& a : argv) c.push_back(const_cast<char*>(a.c_str()));
    c.push_back(nullptr);
    ::execvp(c[0], c.data());
    ::_exit(127);
  }
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// /usr/bin/python3 if it imports matplotlib, else python3 on PATH if it does.
std::optional<std::string> FindPlottingPython() {
  for (const std::string python : {"/usr/bin/python3", "python3"}) {
    if (python.front() == '/' && ::access(python.c_str(), X_OK) != 0) continue;
    if (RunProcess({python, "-c", "import matplotlib"}, true) == 0) return python;
  }
  return std::nullopt;
}

// Exit status for the plotting step: 0 when drawn or unavailable (said once
// on stderr), 1 when the script ran and failed.
int Plot(const fs::path& dir) {
  const char* env = std::getenv("USVTUNE_PLOT_SCRIPT");
  const std::string script = env && *env ? env : USVTUNE_PLOT_SCRIPT;
  std::error_code ec;
  if (!fs::is_regular_file(script, ec)) {
    std::cerr << "usvtune bench: plotting unavailable: no plot script at " << script
              << "; figures skipped, everything else is written\n";
    return kExitOk;
  }
  const std::optional<std::string> python = FindPlottingPython();
  if (!python) {
    std::cerr << "usvtune bench: plotting unavailable: no python3 that can import matplotlib "
                 "(Debian: python3-matplotlib); figures skipped, everything else is written\n";
    return kExitOk;
  }
  const int status = RunProcess({*python, script, dir.string()}, false);
  if (status != 0) {
    std::cerr << "usvtune bench: error: the plot script " << script << " failed (exit status "
              << status << "); figures may be missing\n";
    return kExitFailure;
  }
  return kExitOk;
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
      ->type_name("FILE");
  cmd->add_option("--gains", flags->gains,
                  "Use the tuned gains of this `usvtune tune --out` file for every variant "
                  "instead of the config's shared gains")
      ->type_name("FILE");
  cmd->add_option("-o,--out", flags->out,
                  "Output directory: report.md, results.csv, logs/<scenario>/<variant>.csv, "
                  "bench.json, the study CSVs, figures/ (default: bench_out)")
      ->type_name("DIR");
  cmd->add_option("--set", flags->sets,
                  "Override one value of the bench document before validation; repeatable "
                  "(--set base.sim.T=20 --set scenarios.0.set=[\"sim.Ts=0.005\"])")
      ->type_name("PATH=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--threads", flags->threads,
                  "Worker threads (default: the config's \"threads\"; 0: all cores)")
      ->type_name("N")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-plots", flags->no_plots, "Do not run the plot script");
  cmd->add_flag("-q,--quiet", flags->quiet, "Nothing on stdout");
  cmd->footer(
      "A config error (the bench config, a scenario, a variant, the gains file) exits with "
      "status 2 and writes nothing. Unstable runs are results: marked in report.md, stable = 0 "
      "in results.csv. Without Python and matplotlib the figures are skipped with one message "
      "on stderr (exit 0); a failing plot script exits 1.");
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
  const fs::path dir(flags.out);
  const BenchConfig& c = *config;
  BenchOptions options;
  options.threads = flags.threads >= 0 ? flags.threads : c.threads;
  BenchTiming timing;
  timing.threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  const BenchScenarioInfo& last = c.scenarios.back();
  const std::size_t main_runs = last.first_run + last.variants.size();
  const std::span<const BenchRun> runs(c.runs);

  std::vector<BenchResult> results;
  try {
    PrepareBenchDirectory(dir, c);
    // Each log is written by the worker that ran it, while the other
    // worker simulates.
    const BenchLogCallback write_log = [&](std::size_t i, std::span<const StepSample> samples) {
      AtomicFile f(BenchLogPath(dir, runs[i].scenario, runs[i].variant).string(),
                   AtomicFile::Durability::kNoSync);
      WriteBenchLogCsv(samples, f.stream());
      f.Commit();
    };
    const auto start = Clock::now();
    results = RunObserverBench(runs.first(main_runs), options, write_log);
    timing.matrix_s = std::chrono::duration<double>(Clock::now() - start).count();
    const std::vector<BenchResult> studies =
        RunObserverBench(runs.subspan(main_runs), options, write_log);
    timing.total_s = std::chrono::duration<double>(Clock::now() - start).count();
    results.insert(results.end(), studies.begin(), studies.end());
    WriteBenchOutputs(dir, c, results, timing);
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
              << ", results.csv, bench.json, logs/\n";
  }
  return flags.no_plots ? kExitOk : Plot(dir);
}

}  // namespace usvtune::cli
