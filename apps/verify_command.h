// `usvtune verify`: a Monte Carlo campaign over the uncertainty of a verify
// config (io/verification/verify_config_reader.h): the scenario drawn N
// times (analysis/uncertainty.h), every draw run on all cores
// (analysis/monte_carlo.h), reported in an output directory
// (io/verification/verify_report_writer.h) and drawn by tools/plot_verify.py
// when Python with matplotlib is available.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "analysis/monte_carlo.h"
#include "apps/subcommand.h"
#include "io/output_paths.h"
#include "io/tuning/tuned_gains_reader.h"
#include "io/verification/verify_config_reader.h"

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
  std::optional<std::pair<int, int>> shard;  // --shard i/N: (i, N); absent: every draw
};

// What a verify reads before it runs: the gains, the config, its draws.
struct VerifyInputs {
  std::optional<TunedGains> tuned;
  std::optional<VerifyConfig> config;
  std::vector<Scenario> draws;
  long rejected = 0;  // redrawn non-physical draws
};

// Loads flags.config (with --gains, --variant, --samples) and draws it;
// checks that --out may be replaced and that no input (nor `more_inputs`)
// lies inside it. Returns the message for stderr ("usvtune <command>:
// error: …"), empty when all is well.
std::string LoadVerifyInputs(const VerifyFlags& flags, const char* command,
                             const std::vector<NamedPath>& more_inputs, VerifyInputs* in);

// Prints the summary and writes --out as one `verify` does (rank 0 / the
// process alone); `runs` are every draw's, in draw order. Returns the exit
// status.
int ReportVerify(const VerifyFlags& flags, const VerifyInputs& in,
                 std::span<const MonteCarloRun> runs);

Subcommand AddVerifyCommand(CLI::App& parent);

int RunVerify(const VerifyFlags& flags);

}  // namespace usvtune::cli
