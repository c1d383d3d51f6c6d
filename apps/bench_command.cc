#include "apps/bench_command.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "analysis/observer_bench.h"
#include "apps/cli_checks.h"
#include "apps/exit_codes.h"
#include "apps/stop_signals.h"
#include "io/atomic_file.h"
#include "io/bench/bench_config_reader.h"
#include "io/bench/bench_report_writer.h"
#include "io/json_path.h"
#include "io/output_paths.h"
#include "io/tuning/tuned_gains_reader.h"

#ifndef USVTUNE_PLOT_SCRIPT_RELATIVE
#define USVTUNE_PLOT_SCRIPT_RELATIVE "../share/usvtune/plot_bench.py"
#endif

namespace usvtune::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Runs argv (no shell) and returns its exit status, or -1 when it could not
// be started; `silent` sends its stdout and stderr to /dev/null. A stop
// request (StopSignals) terminates the child and returns -1 at once, so
// that an interrupted bench does not wait for the figures.
int RunProcess(const std::vector<std::string>& argv, bool silent) {
  if (StopSignals::stop_requested()) return -1;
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
  // Polled rather than blocking: a signal that lands just before a
  // blocking waitpid would not interrupt it.
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) return -1;
    if (StopSignals::stop_requested()) {
      ::kill(pid, SIGTERM);
      for (int i = 0; i < 200 && ::waitpid(pid, &status, WNOHANG) == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (::waitpid(pid, &status, WNOHANG) == 0) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
      }
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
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

// $USVTUNE_PLOT_SCRIPT, else the script installed with this executable
// (share/usvtune/ beside its bin/; the build tree has the same layout).
std::string PlotScript() {
  if (const char* env = std::getenv("USVTUNE_PLOT_SCRIPT"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return USVTUNE_PLOT_SCRIPT_RELATIVE;
  return (exe.parent_path() / USVTUNE_PLOT_SCRIPT_RELATIVE).lexically_normal().string();
}

// Exit status for the plotting step: 0 when drawn or unavailable (said once
// on stderr), 1 when the script ran and failed.
int Plot(const fs::path& dir) {
  const std::string script = PlotScript();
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
  // --quiet: the script would list the figures under the staging
  // directory's name, which is gone once the run is swapped in.
  const int status = RunProcess({*python, script, "--quiet", dir.string()}, false);
  if (StopSignals::stop_requested()) return kExitFailure;
  if (status != 0) {
    std::cerr << "usvtune bench: error: the plot script " << script << " failed (exit status "
              << status << "); figures may be missing\n";
    return kExitFailure;
  }
  return kExitOk;
}

// DIR without a trailing separator, so that its name and its parent are
// those of the directory itself ("out/" → "out").
fs::path OutputDirectory(const std::string& out) {
  fs::path dir = fs::path(out).lexically_normal();
  if (dir.filename().empty() && dir.has_parent_path()) dir = dir.parent_path();
  return dir;
}

// Why DIR cannot be replaced as a whole, or nullopt. Replacing deletes
// what DIR held, so only a directory that a bench wrote (it has bench.json)
// or an empty one is replaced; anything else, the working directory or one
// of its parents included, is refused rather than deleted.
std::optional<std::string> CheckReplaceable(const std::string& given, const fs::path& dir) {
  std::error_code ec;
  const std::string where = "--out " + given;
  if (dir.empty() || dir == "." || dir == ".." || dir.filename() == "..")
    return where + ": give a directory by its name (it is replaced as a whole)";
  const fs::path cwd = fs::current_path(ec);
  if (!ec && InsideDirectory(cwd.string(), dir.string()))
    return where + " contains the working directory; it is replaced as a whole";
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) return std::nullopt;
  if (!fs::is_directory(st))
    return where + " exists and is not a directory (expected a bench output directory)";
  if (fs::exists(dir / "bench.json", ec) || fs::is_empty(dir, ec)) return std::nullopt;
  return where +
         " exists and is not a bench output directory (no bench.json); bench replaces DIR as a "
         "whole, so give a new or empty directory or remove this one";
}

// The directory a run is built in, next to DIR (so on the same file
// system, for the rename) and named after it.
fs::path StagingDirectory(const fs::path& dir) {
  return dir.parent_path() / (dir.filename().string() + ".tmp-" + std::to_string(::getpid()));
}

// Removes the DIR.tmp-PID siblings of `dir` whose process is gone: what a
// bench killed outright (a second signal, SIGKILL) left behind. A live
// PID's directory is another bench's work in progress and stays.
void RemoveAbandonedStaging(const fs::path& dir) {
  const std::string prefix = dir.filename().string() + ".tmp-";
  const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid == ::getpid() || (::kill(pid, 0) != 0 && errno == ESRCH)) {
      std::error_code rm;
      fs::remove_all(it->path(), rm);
    }
  }
}

// Removes the staging directory unless the run was swapped in.
struct StagingGuard {
  fs::path path;
  ~StagingGuard() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

// Puts `staging` in place of `dir`: one atomic exchange when DIR exists
// (renameat2 RENAME_EXCHANGE), so DIR is at every instant the old complete
// run or the new one; the old run then lies at `staging` for the guard to
// remove. File systems without the exchange fall back to moving the old
// DIR aside first. Throws OutputError.
void SwapIntoPlace(const fs::path& staging, const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(dir, ec))) {
    if (::rename(staging.c_str(), dir.c_str()) != 0)
      throw OutputError(dir.string() +
                        ": cannot move the new run into place: " + std::strerror(errno));
    return;
  }
  if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) == 0) return;
  const fs::path aside =
      dir.parent_path() / (dir.filename().string() + ".old-" + std::to_string(::getpid()));
  if (::rename(dir.c_str(), aside.c_str()) != 0)
    throw OutputError(dir.string() +
                      ": cannot move the previous run aside: " + std::strerror(errno));
  if (::rename(staging.c_str(), dir.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::rename(aside.c_str(), dir.c_str());
    throw OutputError(dir.string() + ": cannot move the new run into place: " + why);
  }
  ::rename(aside.c_str(), staging.c_str());
}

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
  const fs::path dir = OutputDirectory(flags.out);
  {
    std::vector<NamedPath> inputs = {{"the config file", flags.config}};
    if (!flags.gains.empty()) inputs.push_back({"the --gains file", flags.gains});
    inputs.insert(inputs.end(), c.inputs.begin(), c.inputs.end());
    std::optional<std::string> why = FindInputInsideOutputDirectory({"--out", flags.out}, inputs);
    if (!why) why = CheckReplaceable(flags.out, dir);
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
  const BenchScenarioInfo& last = c.scenarios.back();
  const std::size_t main_runs = last.first_run + last.variants.size();
  const std::span<const BenchRun> runs(c.runs);

  StagingGuard staging;
  std::vector<BenchResult> results;
  try {
    std::error_code ec;
    if (dir.has_parent_path()) fs::create_directories(dir.parent_path(), ec);
    staging.path = StagingDirectory(dir);
    RemoveAbandonedStaging(dir);  // our own pid's too: a killed run's, reused
    PrepareBenchDirectory(staging.path, c);
    // Each log is written by the worker that ran it, while the other
    // worker simulates.
    // The callback gets the index in its batch; `first` is where the batch starts in c.runs.
    const auto write_log_from = [&](std::size_t first) -> BenchLogCallback {
      return [&, first](std::size_t k, std::span<const StepSample> samples) {
        if (StopSignals::stop_requested()) return;
        AtomicFile f(BenchRunLogPath(staging.path, c, first + k).string(),
                     AtomicFile::Durability::kNoSync);
        WriteBenchLogCsv(samples, f.stream());
        f.Commit();
      };
    };
    const auto start = Clock::now();
    results = RunObserverBench(runs.first(main_runs), options, write_log_from(0));
    timing.matrix_s = std::chrono::duration<double>(Clock::now() - start).count();
    if (StopSignals::stop_requested()) return Stopped(flags.out);
    const std::vector<BenchResult> studies =
        RunObserverBench(runs.subspan(main_runs), options, write_log_from(main_runs));
    timing.total_s = std::chrono::duration<double>(Clock::now() - start).count();
    if (StopSignals::stop_requested()) return Stopped(flags.out);
    results.insert(results.end(), studies.begin(), studies.end());
    WriteBenchOutputs(staging.path, c, results, timing);
  } catch (const OutputError& e) {
    if (StopSignals::stop_requested()) return Stopped(flags.out);
    std::cerr << "usvtune bench: error: " << e.what() << "\n";
    return kExitFailure;
  }
  if (StopSignals::stop_requested()) return Stopped(flags.out);
  // The figures draw the main runs' logs: without logs there is nothing to draw.
  const bool plots = !flags.no_plots && c.logs != BenchLogs::kNone;
  const int plotted = plots ? Plot(staging.path) : kExitOk;
  if (StopSignals::stop_requested()) return Stopped(flags.out);
  try {
    SwapIntoPlace(staging.path, dir);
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
