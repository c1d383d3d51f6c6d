// The `usvtune bench --out DIR` directory, the interface that
// tools/plot_bench.py reads (docs/cli_reference.md "usvtune bench"):
//
//   DIR/report.md                  one Table-3-style table per scenario, the metric
//                                  details, the studies
//   DIR/results.csv                scenario,variant,channel,metric,value (the main runs)
//   DIR/logs/<scenario>/<variant>.csv   the simulate log columns, then f_*, phat_*, vhat_*
//                                  (unless "logs": "none")
//   DIR/study_logs/<study>/…       the same for each study run ("logs": "all")
//   DIR/bench.json                 manifest: scenarios, variants, windows, studies
//   DIR/omega0_sweep.csv           variant,omega0,channel,max_steady_error
//   DIR/discretization.csv         form,Ts,variant,channel,max_steady_error
//
// Numbers in the CSV files are the shortest decimal that reads back to the
// same double (io/shortest_number.h); an undefined metric is `nan`. Every file is written
// atomically (io/atomic_file.h). Figures (DIR/figures/) are the plot
// script's.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <span>
#include <string>

#include "analysis/observer_bench.h"
#include "io/bench/bench_config_reader.h"

namespace usvtune {

// The run-log header (io/run_log_writer.h) followed by f_x, f_y, f_n (the
// true total disturbance) and phat_*, vhat_* (the observer's position and
// velocity estimates, earth-frame channel units: m, m, rad; m/s, m/s, rad/s).
std::string BenchLogHeader();
void WriteBenchLogCsv(std::span<const StepSample> samples, std::ostream& out);

// The same numbers as WriteBenchLogCsv, for the plot script only: a NumPy
// .npy file (format 1.0, little-endian float64) of shape (columns, samples),
// row c holding the log's column c in BenchLogHeader's order. `bench` writes
// it under BenchFigureDataDirectory while the figures are drawn and removes
// it before the output is swapped in, so that tools/plot_bench.py loads the
// arrays instead of parsing 200 MB of CSV (issue 12 point 5); the CSV logs
// stay the output. The values are the doubles the CSV's shortest decimals
// read back to, so the figures are the same.
void WriteBenchFigureData(std::span<const StepSample> samples, std::ostream& out);

// DIR/.figure_data: the directory of the plot script's arrays, one
// <scenario>/<variant>.npy per main run, beside DIR/logs/.
std::filesystem::path BenchFigureDataDirectory(const std::filesystem::path& dir);
std::filesystem::path BenchFigureDataPath(const std::filesystem::path& dir,
                                          const std::string& scenario, const std::string& variant);

// DIR/logs/<scenario>/<variant>.csv
std::filesystem::path BenchLogPath(const std::filesystem::path& dir, const std::string& scenario,
                                   const std::string& variant);

// The log of config.runs[run]: BenchLogPath for a main run; for a study
// run (logs "all"), DIR/study_logs/omega0_sweep/<variant>_omega0=<ω0>.csv or
// DIR/study_logs/discretization/<form>_Ts=<Ts>_<variant>.csv, the numbers
// in their shortest form (distinct values, distinct names).
std::filesystem::path BenchRunLogPath(const std::filesystem::path& dir, const BenchConfig& config,
                                      std::size_t run);

// Creates DIR and the log directories config.logs asks for (DIR/logs/<scenario>/
// for every scenario, DIR/study_logs/<study>/), and with `figure_data` the
// scenarios' directories under BenchFigureDataDirectory; throws OutputError.
void PrepareBenchDirectory(const std::filesystem::path& dir, const BenchConfig& config,
                           bool figure_data = false);

struct BenchTiming {
  double matrix_s = 0.0;  // wall time of the main matrix [s]
  double total_s = 0.0;   // wall time of all runs, logs included [s]
  int threads = 1;
};

// bench.json's content (the manifest; NaN is written as null).
nlohmann::ordered_json BenchManifestJson(const BenchConfig& config,
                                         std::span<const BenchResult> results,
                                         const BenchTiming& timing);

// The main runs' metrics, results.csv as JSON:
// {scenario: {variant: {channel: {metric: value, …, "stable": bool}}}}, an
// undefined metric as null.
nlohmann::ordered_json BenchResultsJson(const BenchConfig& config,
                                        std::span<const BenchResult> results);

// results.csv, bench.json, the study CSVs and report.md; throws OutputError.
void WriteBenchOutputs(const std::filesystem::path& dir, const BenchConfig& config,
                       std::span<const BenchResult> results, const BenchTiming& timing);

// report.md as text (also what the tests read back).
std::string FormatBenchReport(const BenchConfig& config, std::span<const BenchResult> results,
                              const BenchTiming& timing);

// The short stdout table: max |e| per scenario and variant.
std::string FormatBenchSummary(const BenchConfig& config, std::span<const BenchResult> results);

}  // namespace usvtune
