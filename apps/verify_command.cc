#include "apps/verify_command.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "analysis/monte_carlo.h"
#include "analysis/uncertainty.h"
#include "apps/cli_checks.h"
#include "apps/exit_codes.h"
#include "apps/process_group.h"
#include "apps/stop_signals.h"
#include "io/atomic_file.h"
#include "io/json_path.h"
#include "io/output_paths.h"
#include "io/tuning/tuned_gains_reader.h"
#include "io/verification/verify_config_reader.h"
#include "io/verification/verify_report_writer.h"

#ifndef USVTUNE_PLOT_SCRIPT_RELATIVE
#define USVTUNE_PLOT_SCRIPT_RELATIVE "../share/usvtune/plot_bench.py"
#endif

extern char** environ;

namespace usvtune::cli {
namespace {

namespace fs = std::filesystem;

// argv run without a shell; its exit status, or −1.
int Spawn(const std::vector<std::string>& argv, bool silent) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (silent) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  }
  std::vector<char*> c;
  for (const std::string& a : argv) c.push_back(const_cast<char*>(a.c_str()));
  c.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, c[0], &actions, nullptr, c.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// $USVTUNE_PLOT_VERIFY_SCRIPT, else plot_verify.py beside the installed
// plot_bench.py (share/usvtune/; the build tree has the same layout).
std::string PlotScript() {
  if (const char* env = std::getenv("USVTUNE_PLOT_VERIFY_SCRIPT"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path bench = ec ? fs::path(USVTUNE_PLOT_SCRIPT_RELATIVE)
                            : exe.parent_path() / USVTUNE_PLOT_SCRIPT_RELATIVE;
  return (bench.parent_path() / "plot_verify.py").lexically_normal().string();
}

// 0 when drawn or unavailable (said once on stderr), 1 when the script failed.
int Plot(const fs::path& dir) {
  const std::string script = PlotScript();
  std::error_code ec;
  if (!fs::is_regular_file(script, ec)) {
    std::cerr << "usvtune verify: plotting unavailable: no plot script at " << script
              << "; figures skipped, everything else is written\n";
    return kExitOk;
  }
  std::optional<std::string> python;
  for (const std::string p : {"/usr/bin/python3", "python3"})
    if (!python && Spawn({p, "-c", "import matplotlib"}, true) == 0) python = p;
  if (!python) {
    std::cerr << "usvtune verify: plotting unavailable: no python3 that can import matplotlib "
                 "(Debian: python3-matplotlib); figures skipped, everything else is written\n";
    return kExitOk;
  }
  if (Spawn({*python, script, "--quiet", dir.string()}, false) != 0) {
    std::cerr << "usvtune verify: error: the plot script " << script << " failed\n";
    return kExitFailure;
  }
  return kExitOk;
}

// Why DIR cannot be replaced as a whole, or nullopt: only a directory that
// verify wrote (it has verify.json) or an empty one is replaced.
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
  if (!fs::is_directory(st)) return where + " exists and is not a directory";
  if (fs::exists(dir / "verify.json", ec) || fs::is_empty(dir, ec)) return std::nullopt;
  return where +
         " exists and is not a verify output directory (no verify.json); give a new or "
         "empty directory";
}

// Removes the staging directory unless it was moved into place.
struct StagingGuard {
  fs::path path;
  ~StagingGuard() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

// `staging` in place of `dir`, by one atomic exchange when DIR exists.
void SwapIntoPlace(const fs::path& staging, const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(dir, ec))) {
    if (::rename(staging.c_str(), dir.c_str()) != 0)
      throw OutputError(dir.string() + ": cannot move the run into place: " + std::strerror(errno));
    return;
  }
  if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) != 0)
    throw OutputError(dir.string() + ": cannot replace the previous run: " + std::strerror(errno));
}

int WriteDirectory(const VerifyFlags& flags, const VerifyConfig& c, const VerifyResults& res) {
  fs::path dir = fs::path(flags.out).lexically_normal();
  if (dir.filename().empty() && dir.has_parent_path()) dir = dir.parent_path();
  StagingGuard staging;
  int plotted = kExitOk;
  try {
    std::error_code ec;
    if (dir.has_parent_path()) fs::create_directories(dir.parent_path(), ec);
    staging.path =
        dir.parent_path() / (dir.filename().string() + ".tmp-" + std::to_string(::getpid()));
    fs::remove_all(staging.path, ec);
    if (!fs::create_directory(staging.path, ec))
      throw OutputError(staging.path.string() + ": cannot create: " + ec.message());
    WriteVerifyOutputs(staging.path, c, res);
    if (!flags.no_plots) plotted = Plot(staging.path);
    if (StopSignals::stop_requested()) return StopSignals::exit_code();
    SwapIntoPlace(staging.path, dir);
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
  fs::path dir = fs::path(flags.out).lexically_normal();
  if (dir.filename().empty() && dir.has_parent_path()) dir = dir.parent_path();
  return CheckReplaceable(flags.out, dir);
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
