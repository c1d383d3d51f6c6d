// `usvtune verify`: a Monte Carlo campaign over the uncertainty of a verify
// config (io/verification/verify_config_reader.h): the scenario drawn N
// times (analysis/uncertainty.h), every draw run on all cores
// (analysis/monte_carlo.h), reported in an output directory
// (io/verification/verify_report_writer.h) and drawn by tools/plot_verify.py
// when Python with matplotlib is available.
#pragma once

#include <optional>
#include <string>

#include "apps/subcommand.h"

namespace usvtune::cli {

struct VerifyFlags {
  std::string config;                // --config
  std::string gains;                 // --gains tuned.json; empty: the config's own controller
  std::string variant;               // --variant; empty: the config's observer
  std::optional<long long> samples;  // --samples; absent: the config's
  int threads = 0;                   // --threads; 0: all cores
  std::string out;                   // --out DIR; empty: print only
  bool no_plots = false;             // --no-plots
  bool quiet = false;                // --quiet: nothing on stdout
};

Subcommand AddVerifyCommand(CLI::App& parent);

int RunVerify(const VerifyFlags& flags);

}  // namespace usvtune::cli
