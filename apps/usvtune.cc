// The `usvtune` command line: subcommands over the core and io libraries
// (STYLE.md: "The CLI (apps/) only wires these together").
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "apps/analyze_command.h"
#include "apps/bench_command.h"
#include "apps/exit_codes.h"
#include "apps/export_command.h"
#include "apps/identify_command.h"
#include "apps/merge_command.h"
#include "apps/process_group.h"
#include "apps/replay_command.h"
#include "apps/simulate_command.h"
#include "apps/subcommand.h"
#include "apps/tune_command.h"
#include "apps/verify_command.h"

#ifndef USVTUNE_VERSION
#define USVTUNE_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace usvtune::cli;
  // First: under mpirun, MPI may remove its own arguments.
  const ProcessGroupScope processes(&argc, &argv);
  CLI::App app(
      "usvtune: active disturbance rejection control (ADRC) of unmanned surface vessels: "
      "simulation of the closed loop with LESO/GESO/HESO observers and their N-variants.",
      "usvtune");
  app.set_version_flag("--version", USVTUNE_VERSION);
  app.require_subcommand(0, 1);
  app.footer(
      "Run `usvtune <command> --help` for a command's flags.\n"
      "Exit status: 0 success (an unstable run included), 1 output or internal error, "
      "2 usage or config error (nothing written), 3 identify: the fit failed or left parameters "
      "undetermined (nothing written), 128 + N stopped by signal N (130 SIGINT, "
      "143 SIGTERM; no temporary left).");

  std::vector<Subcommand> commands = {
      AddSimulateCommand(app), AddTuneCommand(app),   AddIdentifyCommand(app),
      AddBenchCommand(app),    AddVerifyCommand(app), AddAnalyzeCommand(app),
      AddExportCommand(app),   AddReplayCommand(app), AddMergeCommand(app)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints help (--help) or the error; its own codes are not ours.
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  for (const Subcommand& c : commands) {
    if (!c.app->parsed()) continue;
    // Under MPI, tune, verify and bench share their work among the ranks;
    // every other command runs on rank 0 alone, as without mpirun, so that
    // no two ranks write the same outputs.
    const std::string& name = c.app->get_name();
    if (!processes::IsRoot() && name != "tune" && name != "verify" && name != "bench")
      return kExitOk;
    try {
      return c.run();
    } catch (const std::exception& e) {
      const std::string message = "usvtune " + c.app->get_name() + ": internal error: " + e.what();
      // One rank failing alone would leave the others waiting in a
      // collective: end the whole job (nothing is committed on the way).
      processes::AbortAll(kExitFailure, message);
      std::cerr << message << "\n";
      return kExitFailure;
    }
  }
  std::cout << app.help();
  return kExitOk;
}
