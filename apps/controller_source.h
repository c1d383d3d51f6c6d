// The options of `export` and `replay` naming their controller; it is loaded
// by io/tuning/controller_source.h.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "io/tuning/controller_source.h"

namespace usvtune::cli {

// The flags are the spec of io/tuning/controller_source.h.
using ControllerSourceFlags = ControllerSourceSpec;

// --gains, --config, --variant, --set.
void AddControllerSourceOptions(CLI::App* cmd, ControllerSourceFlags* flags);

}  // namespace usvtune::cli
