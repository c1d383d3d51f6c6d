// The outputs of `usvtune verify --out DIR` (a directory written as a
// whole by the caller):
//   verify.json       everything: the config, the uncertainty, P(stable) with
//                     its Wilson interval, the percentiles, the worst draw and
//                     every run; nothing that depends on the thread count
//   runs.csv          one row per run: status, every metric, the drawn b0 and
//                     plant θ
//   report.md         the summary table
//   worst_draw.json   a config that `usvtune simulate -c` runs: the worst draw
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "analysis/monte_carlo.h"
#include "io/verification/verify_config_reader.h"

namespace usvtune {

struct VerifyResults {
  std::string config_path;  // as given
  std::string gains;        // the --gains file, or "config"
  std::span<const Scenario> draws;
  std::span<const MonteCarloRun> runs;
  MonteCarloSummary summary;
  long rejected = 0;  // redrawn non-physical draws
};

nlohmann::ordered_json VerifyJson(const VerifyConfig& config, const VerifyResults& results);

// The short table the command prints and report.md holds.
std::string FormatVerifySummary(const VerifyConfig& config, const VerifyResults& results);

// Writes the four files into `dir` (which must exist), each through
// AtomicFile. Throws OutputError.
void WriteVerifyOutputs(const std::filesystem::path& dir, const VerifyConfig& config,
                        const VerifyResults& results);

}  // namespace usvtune
