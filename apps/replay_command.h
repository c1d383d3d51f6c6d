// `usvtune replay`: the runtime controller (double, runtime/adrc_controller.h)
// stepped on a logged measurement and reference sequence, writing τ and f̂
// per step: what the firmware will command on that log (docs/cli_reference.md).
#pragma once

#include <string>

#include "apps/controller_source.h"
#include "apps/subcommand.h"

namespace usvtune::cli {

struct ReplayFlags {
  ControllerSourceFlags source;
  std::string controller;  // --controller ctl.json (an export) instead of --gains/--config
  std::string log, out;
  bool quiet = false;
};

Subcommand AddReplayCommand(CLI::App& parent);
int RunReplay(const ReplayFlags& flags);

}  // namespace usvtune::cli
