#include "io/bench/bench_report_writer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/estimation/eso_design.h"
#include "io/atomic_file.h"
#include "io/run_log_writer.h"
#include "io/shortest_number.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;

constexpr const char* kChannels[3] = {"x", "y", "psi"};
constexpr const char* kErrorColumns[3] = {"e_x [m]", "e_y [m]", "e_ψ [rad]"};
constexpr const char* kFormNames[2] = {"current", "predictive"};

// One bench log row: the run-log columns, then f and the observer's first
// two states p̂, v̂ (equations.md §8) per channel, BenchLogHeader's order.
constexpr int kBenchLogColumns = kRunLogColumns + 9;
using BenchLogRow = std::array<double, kBenchLogColumns>;

BenchLogRow ToBenchLogRow(const StepSample& s) {
  BenchLogRow out;
  const RunLogRow row = ToRunLogRow(s);
  std::copy(row.begin(), row.end(), out.begin());
  int c = kRunLogColumns;
  for (const Eigen::Vector3d* v : {&s.f, &s.p_hat, &s.v_hat})
    for (int i = 0; i < 3; ++i) out[c++] = (*v)[i];
  return out;
}

// The column of kRunLogHeader named `name` (at compile time).
constexpr int RunLogColumn(std::string_view name) {
  for (int c = 0; c < kRunLogColumns; ++c)
    if (kRunLogHeader[c] == name) return c;
  return -1;
}

// A bench log row's numbers as text, each copied instead of formatted when
// it has the bits of one already formatted: the same column of the previous
// row (ψd and the step of a constant reference, a saturated τ, an exact 0)
// or, for the measured pose, the true pose of the same row (x_meas = x
// without noise). Together ≈ 14 % of paper_bench's 11.5 M logged numbers
// (4.7 % and 8.9 %); a copy is a fixed 24-byte move, a conversion ≈ 20 ns.
// Comparing bits, not values, keeps -0 apart from 0: the text is exactly
// what WriteShortestNumber writes. A cell points at its text where it was
// written, in this row or the previous one: both stay in the caller's block
// until the next row is written (WriteBenchLogCsv starts a new block at
// its beginning, far from the previous row at its end). Copying the text
// into the cell instead read back bytes just stored as words, which stalls
// store forwarding.
class BenchLogRowWriter {
 public:
  // Writes the row's numbers separated by ',' at `p` (kBenchLogColumns ×
  // (kShortestNumberChars + 1) + kShortestNumberRoom of room) and returns
  // one past the last. The previous row, if any, must be unchanged.
  char* Write(const BenchLogRow& row, char* p) {
    for (int c = 0; c < kBenchLogColumns; ++c) {
      if (c) *p++ = ',';
      const auto bits = std::bit_cast<std::uint64_t>(row[c]);
      const int same_as = kSameRowAlias[c];
      const Cell* copy = same_as >= 0 && cells_[same_as].bits == bits    ? &cells_[same_as]
                         : cells_[c].size != 0 && cells_[c].bits == bits ? &cells_[c]
                                                                         : nullptr;
      if (copy != nullptr) {
        // The whole 24 bytes (a fixed-size move), then the pointer moves
        // by the text's length: the rest is overwritten by what follows.
        // The cell then points at this copy, so that it is never older than
        // the previous row.
        std::memcpy(p, copy->text, kShortestNumberChars);
        cells_[c] = {bits, copy->size, p};
        p += copy->size;
        continue;
      }
      char* const end = WriteShortestNumber(p, row[c]);
      cells_[c] = {bits, static_cast<int>(end - p), p};
      p = end;
    }
    return p;
  }

 private:
  struct Cell {
    std::uint64_t bits = 0;
    int size = 0;  // 0: nothing formatted yet
    const char* text = nullptr;
  };
  // Per column, an earlier column of the same row that often holds the
  // same double, or -1.
  static constexpr std::array<int, kBenchLogColumns> kSameRowAlias = [] {
    std::array<int, kBenchLogColumns> a{};
    a.fill(-1);
    a[RunLogColumn("x_meas")] = RunLogColumn("x");
    a[RunLogColumn("y_meas")] = RunLogColumn("y");
    a[RunLogColumn("psi_meas")] = RunLogColumn("psi");
    return a;
  }();
  std::array<Cell, kBenchLogColumns> cells_{};
};

// The shortest form that reads back to the same double (io/shortest_number.h).
void AppendNumber(double x, std::string* line) {
  char buf[kShortestNumberRoom];
  line->append(buf, WriteShortestNumber(buf, x));
}

std::string NumberText(double x) {
  std::string s;
  AppendNumber(x, &s);
  return s;
}

// Three significant digits for the report's tables.
std::string Short(double x) {
  if (std::isnan(x)) return "–";
  char buf[32];
  const double a = std::abs(x);
  std::snprintf(buf, sizeof(buf), a != 0.0 && (a < 1e-2 || a >= 1e5) ? "%.2e" : "%.3g", x);
  return buf;
}

// A parameter as written in a config (0.001, 10, 0.05).
std::string Param(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", x);
  return buf;
}

// A path or name as valid UTF-8: each invalid byte sequence becomes U+FFFD,
// the replacement bench.json's serializer makes, so that the report and
// the manifest show the same text (a file name need not be UTF-8).
std::string Utf8(const std::string& s) {
  using nlohmann::json;
  return json::parse(json(s).dump(-1, ' ', false, json::error_handler_t::replace))
      .get<std::string>();
}

// "10" when the three channels agree, else "10 / 10 / 5".
std::string PerChannel(const std::array<double, 3>& v) {
  if (v[0] == v[1] && v[1] == v[2]) return Param(v[0]);
  return Param(v[0]) + " / " + Param(v[1]) + " / " + Param(v[2]);
}

std::string Frequencies(const std::vector<double>& w) {
  std::string out;
  for (double x : w) out += (out.empty() ? "" : ", ") + Param(x);
  return out;
}

// ωd of a harmonic observer, per channel when they differ; "–" otherwise.
std::string OmegadText(const AdrcOptions& a) {
  if (!IsHarmonicVariant(a.observer)) return "–";
  if (a.omegad[0] == a.omegad[1] && a.omegad[1] == a.omegad[2]) return Frequencies(a.omegad[0]);
  return Frequencies(a.omegad[0]) + " / " + Frequencies(a.omegad[1]) + " / " +
         Frequencies(a.omegad[2]);
}

std::string StatusText(const RunStatus& s) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "**unstable** at t = %.2f s (%s)", s.t_fail,
                RunFailureName(s.failure));
  return buf;
}

// "ADRC1 (LESO)" for the paper's three, the label otherwise.
std::string RowName(const std::string& variant) {
  if (variant == "LESO") return "ADRC1 (LESO)";
  if (variant == "GESO") return "ADRC2 (GESO)";
  if (variant == "HESO") return "ADRC3 (HESO)";
  return variant;
}

std::string Triple(const BenchResult& r) {
  if (!r.status.stable) return "unstable";
  return Short(r.channel[0].max_steady_error) + " / " + Short(r.channel[1].max_steady_error) +
         " / " + Short(r.channel[2].max_steady_error);
}

const BenchResult* FindMain(const BenchConfig& c, std::span<const BenchResult> results,
                            const std::string& scenario, const std::string& variant) {
  for (const BenchScenarioInfo& s : c.scenarios) {
    if (s.name != scenario) continue;
    for (std::size_t v = 0; v < s.variants.size(); ++v)
      if (s.variants[v] == variant) return &results[s.first_run + v];
  }
  return nullptr;
}

std::string NoiseText(const Eigen::Vector3d& sd) {
  if (!(sd.array() > 0.0).any()) return "none";
  return "σ = " + Short(sd[0]) + " m, " + Short(sd[1]) + " m, " + Short(sd[2]) + " rad";
}

void WriteResultsCsv(const fs::path& path, const BenchConfig& c,
                     std::span<const BenchResult> results) {
  AtomicFile f(path.string());
  std::ostream& out = f.stream();
  out << "scenario,variant,channel,metric,value\n";
  std::string line;
  for (const BenchScenarioInfo& s : c.scenarios)
    for (std::size_t v = 0; v < s.variants.size(); ++v) {
      const BenchResult& r = results[s.first_run + v];
      for (int ch = 0; ch < 3; ++ch) {
        const std::string prefix = s.name + "," + s.variants[v] + "," + kChannels[ch] + ",";
        for (std::size_t m = 0; m < kBenchMetricNames.size(); ++m) {
          line = prefix + kBenchMetricNames[m] + ",";
          AppendNumber(r.channel[ch].*kBenchMetricFields[m], &line);
          out << line << '\n';
        }
        out << prefix << "stable," << (r.status.stable ? 1 : 0) << '\n';
      }
    }
  f.Commit();
}

void WriteSweepCsv(const fs::path& path, const BenchConfig& c,
                   std::span<const BenchResult> results) {
  AtomicFile f(path.string());
  f.stream() << "variant,omega0,channel,max_steady_error\n";
  for (const Omega0SweepPoint& p : c.omega0_sweep)
    for (int ch = 0; ch < 3; ++ch) {
      const BenchResult& r = results[p.run];
      // An unstable run has no steady error: nan, as in results.csv.
      f.stream() << p.variant << ',' << NumberText(p.omega0) << ',' << kChannels[ch] << ','
                 << NumberText(r.channel[ch].max_steady_error) << '\n';
    }
  f.Commit();
}

void WriteDiscretizationCsv(const fs::path& path, const BenchConfig& c,
                            std::span<const BenchResult> results) {
  AtomicFile f(path.string());
  f.stream() << "form,Ts,variant,channel,max_steady_error\n";
  for (const DiscretizationPoint& p : c.discretization)
    for (int ch = 0; ch < 3; ++ch)
      f.stream() << kFormNames[static_cast<int>(p.form)] << ',' << NumberText(p.Ts) << ','
                 << p.variant << ',' << kChannels[ch] << ','
                 << NumberText(results[p.run].channel[ch].max_steady_error) << '\n';
  f.Commit();
}

}  // namespace

nlohmann::ordered_json BenchManifestJson(const BenchConfig& c, std::span<const BenchResult> results,
                                         const BenchTiming& timing) {
  using nlohmann::ordered_json;
  ordered_json scenarios = ordered_json::array();
  for (const BenchScenarioInfo& s : c.scenarios) {
    ordered_json stable = ordered_json::object();
    for (std::size_t v = 0; v < s.variants.size(); ++v)
      stable[s.variants[v]] = results[s.first_run + v].status.stable;
    const BenchRun& first = c.runs[s.first_run];
    scenarios.push_back({{"name", s.name},
                         {"variants", s.variants},
                         {"steady_start", s.steady_start},
                         {"Ts", s.Ts},
                         {"T", first.config.sim.T},
                         {"noise_std", {s.noise_std[0], s.noise_std[1], s.noise_std[2]}},
                         {"observer_form", kFormNames[static_cast<int>(s.form)]},
                         {"stable", stable}});
  }
  ordered_json studies = ordered_json::object();
  if (!c.omega0_sweep.empty()) {
    std::vector<double> w;
    std::vector<std::string> v;
    for (const Omega0SweepPoint& p : c.omega0_sweep) {
      if (std::find(w.begin(), w.end(), p.omega0) == w.end()) w.push_back(p.omega0);
      if (std::find(v.begin(), v.end(), p.variant) == v.end()) v.push_back(p.variant);
    }
    studies["omega0_sweep"] = {{"scenario", c.omega0_sweep_scenario},
                               {"omega0", w},
                               {"variants", v},
                               {"file", "omega0_sweep.csv"}};
  }
  if (!c.discretization.empty()) {
    std::vector<double> ts;
    std::vector<std::string> v, forms;
    for (const DiscretizationPoint& p : c.discretization) {
      if (std::find(ts.begin(), ts.end(), p.Ts) == ts.end()) ts.push_back(p.Ts);
      if (std::find(v.begin(), v.end(), p.variant) == v.end()) v.push_back(p.variant);
      const std::string f = kFormNames[static_cast<int>(p.form)];
      if (std::find(forms.begin(), forms.end(), f) == forms.end()) forms.push_back(f);
    }
    studies["discretization"] = {{"scenario", c.discretization_scenario},
                                 {"forms", forms},
                                 {"Ts", ts},
                                 {"variants", v},
                                 {"file", "discretization.csv"}};
  }
  if (!c.harmonic_variants.empty())
    studies["harmonic"] = {{"scenarios", c.harmonic_scenarios}, {"variants", c.harmonic_variants}};
  return {
      {"config", c.source},
      {"gains", c.gains},
      {"logs", kBenchLogsNames[static_cast<int>(c.logs)]},
      {"channels", {"x", "y", "psi"}},
      {"metrics", kBenchMetricNames},
      {"scenarios", scenarios},
      {"studies", studies},
      {"timing",
       {{"matrix_s", timing.matrix_s}, {"total_s", timing.total_s}, {"threads", timing.threads}}}};
}

nlohmann::ordered_json BenchResultsJson(const BenchConfig& c,
                                        std::span<const BenchResult> results) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const BenchScenarioInfo& s : c.scenarios)
    for (std::size_t v = 0; v < s.variants.size(); ++v) {
      const BenchResult& r = results[s.first_run + v];
      for (int ch = 0; ch < 3; ++ch) {
        nlohmann::ordered_json& metrics = out[s.name][s.variants[v]][kChannels[ch]];
        for (std::size_t m = 0; m < kBenchMetricNames.size(); ++m) {
          const double x = r.channel[ch].*kBenchMetricFields[m];
          metrics[kBenchMetricNames[m]] = std::isfinite(x) ? nlohmann::ordered_json(x) : nullptr;
        }
        metrics["stable"] = r.status.stable;
      }
    }
  return out;
}

namespace {

// ---- report.md, one function per section --------------------------------

template <typename T>
void AddOnce(std::vector<T>* list, const T& x) {
  if (std::find(list->begin(), list->end(), x) == list->end()) list->push_back(x);
}

void WriteReportIntro(const BenchConfig& c, const BenchTiming& timing, std::ostream& md) {
  md << "# Observer benchmark\n\n"
     << "Config: `" << Utf8(c.source) << "`; gains: "
     << (c.gains == "shared" ? "shared (each scenario's controller gains)"
                             : "tuned, from `" + Utf8(c.gains) + "`")
     << ". " << c.runs.size() << " runs on " << timing.threads << " thread"
     << (timing.threads == 1 ? "" : "s") << ": the main matrix in " << Short(timing.matrix_s)
     << " s, everything in " << Short(timing.total_s) << " s.\n\n"
     << "e = r − η per channel. **max |e|** is the paper's Table 3 metric, the largest |e| "
        "over the steady window t ≥ steady_start. An unstable run (it left the error or "
        "velocity bound) is marked; its steady-window metrics are undefined (`nan` in "
        "results.csv).\n\n";
}

// Each variant runs with its own gains (tuned per observer, or set by the
// variant), so they are listed per variant, not once.
void WriteGainsTable(const BenchConfig& c, const BenchScenarioInfo& s, std::ostream& md) {
  md << "Gains per variant [rad/s] (x / y / ψ where the channels differ):\n\n"
     << "| variant | ω0 | ωc | ωd |\n|---|---|---|---|\n";
  bool pid = false;
  for (std::size_t v = 0; v < s.variants.size(); ++v) {
    const ControllerOptions& ctl = c.runs[s.first_run + v].config.controller;
    if (ctl.type == ControllerOptions::Type::kPid) {
      // No observer: ωc of (15.4) (or the explicit gains), ωf in the ωd column.
      const PidOptions& p = ctl.pid;
      const std::string& name = s.variants[v];
      md << "| " << (name == "PID" ? name : name + " (PID)") << " | – | "
         << (p.gains ? std::string("Kp ") + PerChannel(p.gains->kp) : PerChannel(p.omegac))
         << " | ωf " << PerChannel(p.omegaf) << " |\n";
      pid = true;
      continue;
    }
    const AdrcOptions& g = ctl.adrc;
    md << "| " << RowName(s.variants[v]) << " | " << PerChannel(g.omega0) << " | "
       << PerChannel(g.omegac) << " | " << OmegadText(g) << " |\n";
  }
  if (pid)
    md << "\nThe PID (equations.md §15) has no observer: its ωc sets Kp, Ki, Kd by (15.4), ωf "
          "is its derivative filter, and its RMS(f̂ − f) is undefined (`nan`).\n";
  md << "\n";
}

void WriteTable3(const BenchScenarioInfo& s, std::span<const BenchResult> results,
                 std::ostream& md) {
  md << "Max |e| over the steady window (Table 3 layout):\n\n| |";
  for (const char* col : kErrorColumns) md << " " << col << " |";
  md << "\n|---|---|---|---|\n";
  for (std::size_t v = 0; v < s.variants.size(); ++v) {
    const BenchResult& r = results[s.first_run + v];
    md << "| " << RowName(s.variants[v]) << " |";
    if (!r.status.stable) {
      md << " " << StatusText(r.status) << " | – | – |\n";
      continue;
    }
    for (int ch = 0; ch < 3; ++ch) md << " " << Short(r.channel[ch].max_steady_error) << " |";
    md << "\n";
  }
}

void WriteMetricsTable(const BenchScenarioInfo& s, std::span<const BenchResult> results,
                       std::ostream& md) {
  md << "\nAll metrics per channel (units: m or rad; f in m/s² or rad/s²; τ in N or N m):\n\n"
     << "| variant | ch | max \\|e\\| | RMS e | IAE | RMS(f̂ − f) | effort ∫τ² | RMS(Δτ/Ts) | "
        "noise gain | peak \\|τ\\| (t ≤ 1 s) |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t v = 0; v < s.variants.size(); ++v) {
    const BenchResult& r = results[s.first_run + v];
    for (int ch = 0; ch < 3; ++ch) {
      const ChannelBenchMetrics& m = r.channel[ch];
      md << "| " << s.variants[v] << (r.status.stable ? "" : " (unstable)") << " | "
         << kChannels[ch] << " | " << Short(m.max_steady_error) << " | " << Short(m.rms_error)
         << " | " << Short(m.iae) << " | " << Short(m.fhat_error_rms) << " | " << Short(m.effort)
         << " | " << Short(m.rate_rms) << " | " << Short(m.noise_gain) << " | "
         << Short(m.peak_tau_1s) << " |\n";
    }
  }
  md << "\n";
}

void WriteScenarioSection(const BenchConfig& c, const BenchScenarioInfo& s,
                          std::span<const BenchResult> results, std::ostream& md) {
  const BenchRun& first = c.runs[s.first_run];
  md << "## Scenario `" << s.name << "`\n\n"
     << "T = " << Param(first.config.sim.T) << " s, Ts = " << Param(s.Ts)
     << " s, steady window t ≥ " << Param(s.steady_start) << " s, noise " << NoiseText(s.noise_std)
     << ", observer form " << kFormNames[static_cast<int>(s.form)]
     << (first.config.controller.tau_max ? ", actuator limits on" : "") << ".\n\n";
  WriteGainsTable(c, s, md);
  WriteTable3(s, results, md);
  WriteMetricsTable(s, results, md);
}

void WriteHarmonicSection(const BenchConfig& c, std::span<const BenchResult> results,
                          std::ostream& md) {
  md << "## Multi-harmonic HESO\n\n"
     << "Max |e| over the steady window, e_x / e_y / e_ψ, of the harmonic study's variants "
        "side by side. A HESO with `omegad` a list embeds one oscillator per frequency "
        "(e.g. ωd and the 2ωd that |u|u damping and u·v coupling create); the plain HESO "
        "embeds one.\n\n| variant |";
  for (const std::string& s : c.harmonic_scenarios) md << " " << s << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < c.harmonic_scenarios.size(); ++i) md << "---|";
  md << "\n";
  for (const std::string& v : c.harmonic_variants) {
    md << "| " << v << " |";
    for (const std::string& s : c.harmonic_scenarios) {
      const BenchResult* r = FindMain(c, results, s, v);
      md << " " << (r ? Triple(*r) : "–") << " |";
    }
    md << "\n";
  }
  md << "\n";
}

void WriteSweepSection(const BenchConfig& c, std::span<const BenchResult> results,
                       std::ostream& md) {
  std::vector<double> w;
  std::vector<std::string> variants;
  for (const Omega0SweepPoint& p : c.omega0_sweep) {
    AddOnce(&w, p.omega0);
    AddOnce(&variants, p.variant);
  }
  md << "## ω0 sweep (scenario `" << c.omega0_sweep_scenario << "`)\n\n"
     << "Max |e| over the steady window, e_x / e_y / e_ψ, at ω0 [rad/s] (all three channels; "
        "ωc and ωd as in the scenario). `omega0_sweep.csv` holds the full numbers.\n\n"
     << "| variant |";
  for (double x : w) md << " ω0 = " << Param(x) << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < w.size(); ++i) md << "---|";
  md << "\n";
  for (const std::string& v : variants) {
    md << "| " << RowName(v) << " |";
    for (double x : w)
      for (const Omega0SweepPoint& p : c.omega0_sweep)
        if (p.variant == v && p.omega0 == x) md << " " << Triple(results[p.run]) << " |";
    md << "\n";
  }
  md << "\n";
}

void WriteDiscretizationSection(const BenchConfig& c, std::span<const BenchResult> results,
                                std::ostream& md) {
  std::vector<std::pair<ObserverForm, double>> cols;
  std::vector<std::string> variants;
  for (const DiscretizationPoint& p : c.discretization) {
    AddOnce(&cols, {p.form, p.Ts});
    AddOnce(&variants, p.variant);
  }
  md << "## Discretization: current vs predictive observer (scenario `" << c.discretization_scenario
     << "`)\n\n"
     << "Max |e| over the steady window, e_x / e_y / e_ψ, per observer form (equations.md §8) "
        "and "
        "period Ts [s]. `discretization.csv` holds the full numbers.\n\n| variant |";
  for (const auto& [form, ts] : cols)
    md << " " << kFormNames[static_cast<int>(form)] << ", Ts = " << Param(ts) << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < cols.size(); ++i) md << "---|";
  md << "\n";
  for (const std::string& v : variants) {
    md << "| " << RowName(v) << " |";
    for (const auto& [form, ts] : cols)
      for (const DiscretizationPoint& p : c.discretization)
        if (p.variant == v && p.form == form && p.Ts == ts)
          md << " " << Triple(results[p.run]) << " |";
    md << "\n";
  }
  md << "\n";
}

void WriteMetricDefinitions(std::ostream& md) {
  md << "## Metric definitions\n\n"
     << "- **max |e|**: max over t_k ≥ steady_start of |r − η| (the paper's periodic tracking "
        "error, Table 3).\n"
     << "- **RMS e**, **IAE** (Ts Σ_{k<K} |e_k|), **effort** (Ts Σ_{k<K} τ_k²): over the whole "
        "run, as in `usvtune simulate --summary`.\n"
     << "- **RMS(f̂ − f)**: over the steady window; f = η̈ − b0·U is the true total "
        "disturbance, from the plant's own derivatives at t_k with τ_k applied, in the "
        "earth-frame channel units of f̂.\n"
     << "- **RMS(Δτ/Ts)**: sqrt of the mean over k = 1 … K of ((τ_k − τ_k−1)/Ts)², body frame.\n"
     << "- **noise gain**: the std of p̂ − p over the steady window divided by the "
        "channel's measurement noise σ (1 = the raw measurement's noise); it counts the whole "
        "estimation error, so a periodic error the disturbance leaves in p̂ adds to it; "
        "undefined without noise.\n"
     << "- **peak |τ|**: max |τ_k| over t_k ≤ 1 s, which shows observer peaking.\n";
}

}  // namespace

std::string BenchLogHeader() {
  std::string h;
  for (std::string_view name : kRunLogHeader) h.append(name).append(",");
  return h + "f_x,f_y,f_n,phat_x,phat_y,phat_n,vhat_x,vhat_y,vhat_n";
}

void WriteBenchLogCsv(std::span<const StepSample> samples, std::ostream& out) {
  // The rows are formatted straight into one block of kLogBlockRows rows
  // (no std::string per row, no operator<<) and the block goes to the
  // stream in one write, which a file stream hands to the kernel as one
  // write(2) instead of copying it through its 8 KiB buffer: the log's
  // cost is then the shortest-decimal conversion itself (issue 12 point 5).
  constexpr std::size_t kRowChars =
      kBenchLogColumns * (kShortestNumberChars + 1) + kShortestNumberRoom;
  constexpr std::size_t kLogBlockRows = 512;
  const std::string header = BenchLogHeader();
  std::vector<char> block(std::max(kLogBlockRows * kRowChars, header.size() + 1));
  char* p = std::copy(header.begin(), header.end(), block.data());
  *p++ = '\n';
  const char* const last_start = block.data() + block.size() - kRowChars;
  BenchLogRowWriter row_writer;
  for (const StepSample& s : samples) {
    if (p > last_start) {
      out.write(block.data(), p - block.data());
      p = block.data();
    }
    p = row_writer.Write(ToBenchLogRow(s), p);
    *p++ = '\n';
  }
  out.write(block.data(), p - block.data());
}

void WriteBenchFigureData(std::span<const StepSample> samples, std::ostream& out) {
  static_assert(std::endian::native == std::endian::little, "the .npy header says '<f8'");
  const std::size_t n = samples.size();
  // Format 1.0 (numpy.lib.format): magic, version, a 2-byte little-endian
  // header length, then a Python dict literal padded with spaces to a
  // multiple of 64 bytes and ended by '\n'.
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" +
                       std::to_string(kBenchLogColumns) + ", " + std::to_string(n) + "), }";
  constexpr std::size_t kPrefix = 10;  // magic (6), version (2), length (2)
  const std::size_t total = (kPrefix + header.size() + 1 + 63) / 64 * 64;
  header.append(total - kPrefix - header.size() - 1, ' ').push_back('\n');
  const std::size_t len = header.size();
  const char prefix[kPrefix] = {'\x93',
                                'N',
                                'U',
                                'M',
                                'P',
                                'Y',
                                1,
                                0,
                                static_cast<char>(len & 0xff),
                                static_cast<char>(len >> 8)};
  out.write(prefix, kPrefix);
  out << header;
  // Row c of the array is column c of the log: each column contiguous, as
  // the figures read them.
  std::vector<double> columns(kBenchLogColumns * n);
  for (std::size_t k = 0; k < n; ++k) {
    const BenchLogRow row = ToBenchLogRow(samples[k]);
    for (int c = 0; c < kBenchLogColumns; ++c) columns[c * n + k] = row[c];
  }
  out.write(reinterpret_cast<const char*>(columns.data()),
            static_cast<std::streamsize>(columns.size() * sizeof(double)));
}

fs::path BenchFigureDataDirectory(const fs::path& dir) { return dir / ".figure_data"; }

fs::path BenchFigureDataPath(const fs::path& dir, const std::string& scenario,
                             const std::string& variant) {
  return BenchFigureDataDirectory(dir) / scenario / (variant + ".npy");
}

fs::path BenchLogPath(const fs::path& dir, const std::string& scenario,
                      const std::string& variant) {
  return dir / "logs" / scenario / (variant + ".csv");
}

fs::path BenchRunLogPath(const fs::path& dir, const BenchConfig& c, std::size_t run) {
  for (const Omega0SweepPoint& p : c.omega0_sweep)
    if (p.run == run)
      return dir / "study_logs" / "omega0_sweep" /
             (p.variant + "_omega0=" + NumberText(p.omega0) + ".csv");
  for (const DiscretizationPoint& p : c.discretization)
    if (p.run == run)
      return dir / "study_logs" / "discretization" /
             (std::string(kFormNames[static_cast<int>(p.form)]) + "_Ts=" + NumberText(p.Ts) + "_" +
              p.variant + ".csv");
  return BenchLogPath(dir, c.runs[run].scenario, c.runs[run].variant);
}

void PrepareBenchDirectory(const fs::path& dir, const BenchConfig& config, bool figure_data) {
  std::vector<fs::path> dirs = {dir};
  if (config.logs != BenchLogs::kNone)
    for (const BenchScenarioInfo& s : config.scenarios) dirs.push_back(dir / "logs" / s.name);
  if (figure_data)
    for (const BenchScenarioInfo& s : config.scenarios)
      dirs.push_back(BenchFigureDataDirectory(dir) / s.name);
  if (config.logs == BenchLogs::kAll) {
    if (!config.omega0_sweep.empty()) dirs.push_back(dir / "study_logs" / "omega0_sweep");
    if (!config.discretization.empty()) dirs.push_back(dir / "study_logs" / "discretization");
  }
  for (const fs::path& d : dirs) {
    std::error_code ec;
    fs::create_directories(d, ec);
    if (ec || !fs::is_directory(d))
      throw OutputError(d.string() + ": cannot create the directory" +
                        (ec ? ": " + ec.message() : std::string()));
  }
}

std::string FormatBenchReport(const BenchConfig& c, std::span<const BenchResult> results,
                              const BenchTiming& timing) {
  std::ostringstream md;
  WriteReportIntro(c, timing, md);
  for (const BenchScenarioInfo& s : c.scenarios) WriteScenarioSection(c, s, results, md);
  if (!c.harmonic_variants.empty()) WriteHarmonicSection(c, results, md);
  if (!c.omega0_sweep.empty()) WriteSweepSection(c, results, md);
  if (!c.discretization.empty()) WriteDiscretizationSection(c, results, md);
  WriteMetricDefinitions(md);
  return md.str();
}

void WriteBenchOutputs(const fs::path& dir, const BenchConfig& c,
                       std::span<const BenchResult> results, const BenchTiming& timing) {
  WriteResultsCsv(dir / "results.csv", c, results);
  if (!c.omega0_sweep.empty()) WriteSweepCsv(dir / "omega0_sweep.csv", c, results);
  if (!c.discretization.empty()) WriteDiscretizationCsv(dir / "discretization.csv", c, results);
  WriteFileAtomically((dir / "bench.json").string(),
                      BenchManifestJson(c, results, timing)
                              .dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
                          "\n");
  WriteFileAtomically((dir / "report.md").string(), FormatBenchReport(c, results, timing));
}

std::string FormatBenchSummary(const BenchConfig& c, std::span<const BenchResult> results) {
  std::ostringstream out;
  char line[256];
  for (const BenchScenarioInfo& s : c.scenarios) {
    out << "scenario " << s.name << ": max |e| over t >= " << Short(s.steady_start) << " s\n";
    std::snprintf(line, sizeof(line), "  %-12s %11s %11s %11s\n", "variant", "e_x [m]", "e_y [m]",
                  "e_psi [rad]");
    out << line;
    for (std::size_t v = 0; v < s.variants.size(); ++v) {
      const BenchResult& r = results[s.first_run + v];
      if (!r.status.stable) {
        std::snprintf(line, sizeof(line), "  %-12s UNSTABLE at t = %.2f s (%s)\n",
                      s.variants[v].c_str(), r.status.t_fail, RunFailureName(r.status.failure));
      } else {
        std::snprintf(line, sizeof(line), "  %-12s %11.3e %11.3e %11.3e\n", s.variants[v].c_str(),
                      r.channel[0].max_steady_error, r.channel[1].max_steady_error,
                      r.channel[2].max_steady_error);
      }
      out << line;
    }
  }
  return out.str();
}

}  // namespace usvtune
