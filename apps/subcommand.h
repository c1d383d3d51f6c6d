// How a subcommand plugs into the `usvtune` executable: each lives in its
// own <name>_command.cc, registers its flags on the parent CLI11 app and
// returns the action to run once parsing succeeded. tune, identify and
// bench are added the same way, with one line in usvtune.cc.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace usvtune::cli {

struct Subcommand {
  CLI::App* app = nullptr;   // app->parsed() tells whether it was chosen
  std::function<int()> run;  // returns the exit status (exit_codes.h)
};

}  // namespace usvtune::cli
