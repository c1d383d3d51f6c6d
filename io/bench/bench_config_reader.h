// Reads a bench config (`usvtune bench`, schema in docs/config_reference.md
// "bench") into the run list of the benchmark engine
// (analysis/observer_bench.h), as strictly as every other config:
//
//   {
//     "base": "paper.json" | { a scenario config },   relative to this file
//     "gains": "shared",                               the scenarios' own gains
//                                                      (or `--gains tuned.json`)
//     "variants": ["LESO", …, {"name": "HESO[1+2]",
//                              "controller": {"observer": "HESO", "omegad": [1, 2]}},
//                  "PID" | {"name": "PID", "controller": {"type": "pid", "omegac": 2, …}}],
//     "threads": n,                                    0: all cores
//     "logs": "drawn" | "all" | "none",                which runs keep a log
//     "scenarios": [{"name": "paper", "config": {…}, "set": ["path=value", …],
//                    "variants": [… only for this scenario]}, …],
//     "studies": {
//       "omega0_sweep":   {"scenario": "paper", "omega0": [2, 5, 10, …], "variants": […]},
//       "discretization": {"scenario": "paper", "Ts": [0.001, 0.01, 0.05],
//                          "forms": ["current", "predictive"], "variants": […]},
//       "harmonic":       {"scenarios": ["paper", "waves"], "variants": […]}
//     }
//   }
//
// A scenario is the base document with its "config" merged over it (RFC 7386
// merge patch: objects merge key by key, anything else replaces; null
// removes), then its "set" assignments (the --set syntax), then the
// variant's gains and its "controller" merged over the controller. Each
// document so built is read by io/config_reader.h, so every scenario key is
// checked as in `usvtune simulate`, and its messages name the scenario and
// the variant. The harmonic study adds its variants to the main runs of its
// scenarios (results.csv, logs); the other two studies are extra runs.
//
// With tuned gains (io/tuning/tuned_gains_reader.h), every run of observer K takes
// ω0, ωc (and ωd for HESO/NHESO) from the tuned entry for K, unless the
// variant's own "controller" sets them; a variant whose observer has no
// entry is a ConfigError. A PID variant (equations.md §15) runs a "pid"
// controller with the scenario's actuation; it takes ωc and ωf from the
// file's PID entry if there is one, else keeps its configured gains. The
// ω0 sweep and the discretization study vary the observer and leave the
// PID out.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/observer_bench.h"
#include "core/sim/gains.h"
#include "io/output_paths.h"

namespace usvtune {

// One scenario of the main matrix: runs [first_run, first_run + variants.size())
// of BenchConfig::runs, in the order of `variants`.
struct BenchScenarioInfo {
  std::string name;
  std::vector<std::string> variants;
  std::size_t first_run = 0;
  double steady_start = 0.0;  // [s]
  double Ts = 0.0;            // [s]
  Eigen::Vector3d noise_std = Eigen::Vector3d::Zero();
  ObserverForm form = ObserverForm::kCurrent;
};

struct Omega0SweepPoint {
  std::string variant;
  double omega0 = 0.0;  // [rad/s], all three channels
  std::size_t run = 0;  // index into BenchConfig::runs
};

struct DiscretizationPoint {
  ObserverForm form = ObserverForm::kCurrent;
  double Ts = 0.0;  // [s]
  std::string variant;
  std::size_t run = 0;
};

// Which runs keep their full per-step log (the "logs" key). The figures
// (tools/plot_bench.py) draw every run of the main matrix (the harmonic
// variants included) and no study run: kDrawn, the default, keeps exactly
// those; kAll adds one per study run (DIR/study_logs/); kNone writes no log
// and so no figure.
enum class BenchLogs { kAll, kDrawn, kNone };
inline constexpr std::string_view kBenchLogsNames[3] = {"all", "drawn", "none"};

struct BenchConfig {
  std::string source;  // the file, for messages and the report
  std::string gains;   // "shared", or the --gains file
  int threads = 0;
  BenchLogs logs = BenchLogs::kDrawn;
  std::vector<BenchRun> runs;  // the main matrix first, then the studies
  std::vector<BenchScenarioInfo> scenarios;
  // Empty when the study is not configured.
  std::string omega0_sweep_scenario;
  std::vector<Omega0SweepPoint> omega0_sweep;
  std::string discretization_scenario;
  std::vector<DiscretizationPoint> discretization;
  std::vector<std::string> harmonic_scenarios, harmonic_variants;
  // Every file the runs read besides the bench config itself (the base
  // config, vessel.params_file, controller.input_csv, reference.file), each
  // once, as absolute paths: what an output must not replace.
  std::vector<NamedPath> inputs;
};

// The six observer labels, in Table 3 order.
std::span<const std::string_view> DefaultBenchVariants();

// Reads `path`, applies `--set` assignments to the bench document and builds
// every run; nothing is simulated. `tuned` (optional) replaces the shared
// gains. Throws ConfigError.
BenchConfig LoadBenchConfigFile(const std::string& path,
                                std::span<const std::string> overrides = {},
                                const TunedGains* tuned = nullptr);
BenchConfig LoadBenchConfigText(std::string_view text, const std::string& source,
                                const std::filesystem::path& base_dir,
                                std::span<const std::string> overrides = {},
                                const TunedGains* tuned = nullptr);

}  // namespace usvtune
