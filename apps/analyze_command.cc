#include "apps/analyze_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "apps/cli_checks.h"
#include "apps/exit_codes.h"
#include "apps/stop_signals.h"
#include "io/atomic_file.h"
#include "io/config_reader.h"
#include "io/output_paths.h"
#include "io/tuning/loop_analysis_writer.h"
#include "io/tuning/tune_config_reader.h"
#include "io/tuning/tuned_gains_reader.h"
#include "optimizers/tuning/gain_space.h"

#ifndef USVTUNE_PLOT_SCRIPT_RELATIVE
#define USVTUNE_PLOT_SCRIPT_RELATIVE "../share/usvtune/plot_bench.py"
#endif

namespace usvtune::cli {
namespace {

namespace fs = std::filesystem;
constexpr const char* kName = "usvtune analyze";

// The controllers to analyse: the config's, or each (or the one chosen)
// of the gains file applied to it. Throws ConfigError.
std::vector<AnalyzedController> Controllers(const LoadedConfig& config, const AnalyzeFlags& flags) {
  const Scenario& base = config.scenario;
  if (base.controller.type == ControllerOptions::Type::kOpenLoop)
    throw ConfigError(flags.config +
                      ": controller.type: the loop analysis needs an ADRC or PID controller");
  std::vector<std::pair<ControllerVariant, std::optional<Gains>>> list;
  if (flags.gains.empty()) {
    if (!flags.variant.empty())
      throw ConfigError("--variant " + flags.variant +
                        ": selects a variant of a --gains file; without --gains the config's "
                        "controller is analysed");
    list.emplace_back(base.controller.type == ControllerOptions::Type::kPid
                          ? ControllerVariant::Pid()
                          : ControllerVariant::Adrc(base.controller.adrc.observer),
                      std::nullopt);
  } else {
    const TunedGains tuned = LoadTunedGainsFile(flags.gains);
    if (!flags.variant.empty()) {
      const std::vector<ControllerVariant> v = ParseVariantList(flags.variant);
      if (v.size() != 1) throw ConfigError("--variant " + flags.variant + ": name one variant");
      if (!tuned.by_variant.count(v[0]))
        throw ConfigError(flags.gains + ": variants: holds no " + v[0].name() + " (--variant " +
                          flags.variant + ")");
      list.emplace_back(v[0], tuned.by_variant.at(v[0]));
    } else {
      for (const auto& [kind, gains] : tuned.by_variant) list.emplace_back(kind, gains);
    }
  }
  std::vector<AnalyzedController> out;
  for (const auto& [kind, gains] : list) {
    Scenario s = base;
    if (gains) GainSpace(kind, GainSpaceOptions{}).Apply(*gains, &s);
    AnalyzedController c;
    c.variant = kind;
    c.has_omegad = kind.has_omegad();
    if (kind.is_pid()) {
      // The gains as analysed; explicit Kp, Ki, Kd have no ωc (NaN).
      const PidOptions& p = s.controller.pid;
      c.gains.omegac = p.omegac;
      if (p.gains) c.gains.omegac.fill(std::numeric_limits<double>::quiet_NaN());
      c.gains.omegaf = p.omegaf;
    } else {
      const AdrcOptions& o = s.controller.adrc;
      c.gains.omega0 = o.omega0;
      c.gains.omegac = o.omegac;
      for (int i = 0; i < 3; ++i) c.gains.omegad[i] = o.omegad[i].empty() ? 0.0 : o.omegad[i][0];
    }
    c.channels = AnalyzeScenarioLoops(s);
    out.push_back(std::move(c));
  }
  return out;
}

// Runs argv (no shell); its exit status, or -1 when it could not start.
// `silent` sends its output to /dev/null.
int RunProcess(const std::vector<std::string>& argv, bool silent) {
  // What is buffered would otherwise be written twice, by the child too.
  std::cout.flush();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (silent && !std::freopen("/dev/null", "w", stdout)) ::_exit(127);
    if (silent && !std::freopen("/dev/null", "w", stderr)) ::_exit(127);
    std::vector<char*> c;
    for (const std::string& a : argv) c.push_back(const_cast<char*>(a.c_str()));
    c.push_back(nullptr);
    ::execvp(c[0], c.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// $USVTUNE_ANALYZE_PLOT_SCRIPT, else plot_analyze.py installed beside
// plot_bench.py (share/usvtune/).
std::string PlotScript() {
  if (const char* env = std::getenv("USVTUNE_ANALYZE_PLOT_SCRIPT"); env && *env) return env;
  const fs::path bench_script(USVTUNE_PLOT_SCRIPT_RELATIVE);
  const fs::path relative = bench_script.parent_path() / "plot_analyze.py";
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return relative.string();
  return (exe.parent_path() / relative).lexically_normal().string();
}

// The figures into dir/figures: 0 when drawn or unavailable (said on
// stderr), 1 when the script failed.
int Plot(const fs::path& dir) {
  const std::string script = PlotScript();
  std::error_code ec;
  if (!fs::is_regular_file(script, ec)) {
    std::cerr << kName << ": plotting unavailable: no plot script at " << script
              << "; figures skipped, everything else is written\n";
    return kExitOk;
  }
  std::optional<std::string> python;
  for (const std::string p : {"/usr/bin/python3", "python3"})
    if (!python && RunProcess({p, "-c", "import matplotlib"}, true) == 0) python = p;
  if (!python) {
    std::cerr << kName << ": plotting unavailable: no python3 that can import matplotlib "
              << "(Debian: python3-matplotlib); figures skipped, everything else is written\n";
    return kExitOk;
  }
  if (RunProcess({*python, script, "--quiet", dir.string()}, false) != 0) {
    std::cerr << kName << ": error: the plot script " << script << " failed\n";
    return kExitFailure;
  }
  return kExitOk;
}

// Why --out DIR cannot be replaced as a whole (only a directory analyze
// wrote, with analysis.json, or an empty one is), or nullopt.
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
  if (fs::exists(dir / "analysis.json", ec) || fs::is_empty(dir, ec)) return std::nullopt;
  return where +
         " exists and is not an analyze output directory (no analysis.json); give a new or "
         "empty directory or remove this one";
}

// Removes the staging directory unless it was moved into place.
struct StagingGuard {
  fs::path path;
  ~StagingGuard() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

// Writes DIR: built beside it, then swapped in (the old DIR moved aside
// and removed), so that DIR is never half written. Returns the exit status.
int WriteOutputs(const AnalyzeFlags& flags, const fs::path& dir,
                 const std::vector<AnalyzedController>& analysed) {
  StagingGuard staging;
  try {
    std::error_code ec;
    if (dir.has_parent_path()) fs::create_directories(dir.parent_path(), ec);
    staging.path =
        dir.parent_path() / (dir.filename().string() + ".tmp-" + std::to_string(::getpid()));
    fs::remove_all(staging.path, ec);
    if (!fs::create_directory(staging.path, ec))
      throw OutputError(staging.path.string() + ": cannot create: " + ec.message());
    AtomicFile json((staging.path / "analysis.json").string());
    json.stream() << LoopAnalysisToJson(analysed, flags.config, flags.gains).dump(2) << "\n";
    json.Commit();
    AtomicFile csv((staging.path / "frequency_response.csv").string());
    WriteFrequencyResponseCsv(csv.stream(), analysed);
    csv.Commit();
  } catch (const OutputError& e) {
    std::cerr << kName << ": error: " << e.what() << "\n";
    return kExitFailure;
  }
  if (StopSignals::stop_requested()) return StopSignals::exit_code();
  const int plotted = Plot(staging.path);
  if (StopSignals::stop_requested()) return StopSignals::exit_code();
  const fs::path aside =
      dir.parent_path() / (dir.filename().string() + ".old-" + std::to_string(::getpid()));
  std::error_code ec;
  const bool existed = fs::exists(fs::symlink_status(dir, ec));
  if ((existed && ::rename(dir.c_str(), aside.c_str()) != 0) ||
      ::rename(staging.path.c_str(), dir.c_str()) != 0) {
    std::cerr << kName << ": error: " << dir.string()
              << ": cannot move the new output into place: " << std::strerror(errno) << "\n";
    if (existed) ::rename(aside.c_str(), dir.c_str());
    return kExitFailure;
  }
  staging.path = existed ? aside : fs::path();
  return plotted;
}

}  // namespace

Subcommand AddAnalyzeCommand(CLI::App& parent) {
  auto flags = std::make_shared<AnalyzeFlags>();
  CLI::App* cmd = parent.add_subcommand(
      "analyze",
      "Loop margins of the linearized discrete ADRC or PID loop, per channel (equations.md §16): "
      "gain "
      "margins (upper, lower), phase margin, delay margin, Ms, Mt, the noise-to-control gains "
      "and the closed-loop spectral radius, of the config's controller or of a tuned gains "
      "file's variants.");
  cmd->add_option("-c,--config", flags->config,
                  "JSON scenario (or tune) config: its plant/nominal ratio, sample time and "
                  "controller, e.g. configs/tune_paper.json")
      ->required()
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("--gains", flags->gains,
                  "Analyse each variant of this `usvtune tune --out` file, its gains applied "
                  "to the config's controller")
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("--variant", flags->variant,
                  "Only this variant of the --gains file (LESO, GESO, HESO, NLESO, NGESO, NHESO)")
      ->type_name("NAME")
      ->check(NonEmptyList());
  cmd->add_option("-o,--out", flags->out,
                  "Write DIR as a whole: analysis.json, frequency_response.csv and figures/ "
                  "(Bode and Nyquist per variant, by tools/plot_analyze.py, when python3 has "
                  "matplotlib)")
      ->type_name("DIR")
      ->check(NonEmptyPath());
  cmd->add_flag("-q,--quiet", flags->quiet, "Do not print the table on stdout");
  cmd->footer(
      "A config or gains error, an unknown --variant or one the gains file lacks, or an --out "
      "that holds an input exits with status 2 and writes nothing. The noise gains are "
      "multiplied by the nominal m̂_ii (force or torque per m or rad of noise).");
  return {cmd, [flags] { return RunAnalyze(*flags); }};
}

int RunAnalyze(const AnalyzeFlags& flags) {
  std::optional<LoadedConfig> config;
  std::vector<AnalyzedController> analysed;
  try {
    config = LoadConfigFile(flags.config);
    analysed = Controllers(*config, flags);
  } catch (const ConfigError& e) {
    std::cerr << kName << ": error: " << e.what() << "\n";
    return kExitUsage;
  }
  fs::path dir = fs::path(flags.out).lexically_normal();
  if (dir.filename().empty() && dir.has_parent_path()) dir = dir.parent_path();
  if (!flags.out.empty()) {
    std::vector<NamedPath> inputs = config->input_files;
    inputs.push_back({"the config file", flags.config});
    if (!flags.gains.empty()) inputs.push_back({"the --gains file", flags.gains});
    std::optional<std::string> why = FindInputInsideOutputDirectory({"--out", flags.out}, inputs);
    if (!why) why = CheckReplaceable(flags.out, dir);
    if (!why) {
      const NamedPath texts[] = {{"the config file path", flags.config},
                                 {"the --gains file path", flags.gains}};
      if (const auto bad = FindNonUtf8(texts))
        why = *bad + " is not valid UTF-8, which analysis.json cannot hold";
    }
    if (why) {
      std::cerr << kName << ": error: " << *why << "\n";
      return kExitUsage;
    }
  }
  if (!flags.quiet) std::cout << "config: " << flags.config << "\n" << LoopAnalysisTable(analysed);
  if (flags.out.empty()) return kExitOk;
  const StopSignals signals(StopSignals::Mode::kGraceful);
  const int status = WriteOutputs(flags, dir, analysed);
  if (status == kExitOk && !flags.quiet)
    std::cout << "wrote " << (dir / "analysis.json").string() << ", frequency_response.csv, "
              << "figures/\n";
  return status;
}

}  // namespace usvtune::cli
