#include "apps/analyze_command.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "apps/cli_checks.h"
#include "apps/exit_codes.h"
#include "apps/plot_script.h"
#include "apps/stop_signals.h"
#include "io/atomic_file.h"
#include "io/config_reader.h"
#include "io/output_directory.h"
#include "io/output_paths.h"
#include "io/tuning/analyzed_controllers.h"
#include "io/tuning/loop_analysis_writer.h"

namespace usvtune::cli {
namespace {

namespace fs = std::filesystem;
constexpr const char* kName = "usvtune analyze";

// Writes DIR: built beside it, then swapped in (io/output_directory.h), so
// that DIR is never half written. Returns the exit status.
int WriteOutputs(const AnalyzeFlags& flags, const fs::path& dir,
                 const std::vector<AnalyzedController>& analysed) {
  try {
    StagedDirectory staging(dir);
    AtomicFile json((staging.path() / "analysis.json").string());
    json.stream() << LoopAnalysisToJson(analysed, flags.config, flags.gains).dump(2) << "\n";
    json.Commit();
    AtomicFile csv((staging.path() / "frequency_response.csv").string());
    WriteFrequencyResponseCsv(csv.stream(), analysed);
    csv.Commit();
    if (StopSignals::stop_requested()) return StopSignals::exit_code();
    const int plotted = RunPlotScript(
        kName, PlotScriptPath("USVTUNE_ANALYZE_PLOT_SCRIPT", "plot_analyze.py"), staging.path());
    if (StopSignals::stop_requested()) return StopSignals::exit_code();
    staging.SwapIntoPlace();
    return plotted;
  } catch (const OutputError& e) {
    std::cerr << kName << ": error: " << e.what() << "\n";
    return kExitFailure;
  }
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
    analysed = AnalyzeControllers(*config, flags.config, flags.gains, flags.variant);
  } catch (const ConfigError& e) {
    std::cerr << kName << ": error: " << e.what() << "\n";
    return kExitUsage;
  }
  const fs::path dir = OutputDirectoryPath(flags.out);
  if (!flags.out.empty()) {
    std::vector<NamedPath> inputs = config->input_files;
    inputs.push_back({"the config file", flags.config});
    if (!flags.gains.empty()) inputs.push_back({"the --gains file", flags.gains});
    std::optional<std::string> why = FindInputInsideOutputDirectory({"--out", flags.out}, inputs);
    if (!why) why = CheckReplaceableDirectory(flags.out, dir, "analysis.json", "analyze");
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
