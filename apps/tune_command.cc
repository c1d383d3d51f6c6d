#include "apps/tune_command.h"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "analysis/robust_cost.h"
#include "apps/cli_checks.h"
#include "apps/exit_codes.h"
#include "apps/stop_signals.h"
#include "core/sim/run_metrics.h"
#include "core/sim/simulator.h"
#include "io/atomic_file.h"
#include "io/output_paths.h"
#include "io/summary_writer.h"
#include "io/tuning/tune_config_reader.h"
#include "optimizers/tuning/gain_space.h"
#include "optimizers/tuning/tuner.h"

namespace usvtune::cli {
namespace {

using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", x);
  return buf;
}

// Progress on stderr: a live bar on a TTY (10 Hz), plain lines every 5 s
// otherwise.
class ProgressPrinter {
 public:
  ProgressPrinter(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) == 1) {}

  void Begin(const std::string& variant) {
    variant_ = variant;
    last_ = Clock::now();
  }
  void operator()(const TuneProgress& p) {
    if (quiet_) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (since < (tty_ ? 0.1 : 5.0)) return;
    last_ = now;
    const double rate = p.elapsed_s > 0 ? p.evaluations / p.elapsed_s : 0.0;
    const double eta = rate > 0 ? std::max(0.0, (p.budget - p.evaluations) / rate) : 0.0;
    std::ostringstream line;
    line << "tune " << variant_ << ": " << p.phase << " ";
    if (tty_) {
      // A 24-cell bar of evaluations against the budget.
      constexpr int kCells = 24;
      const double frac = p.budget > 0 ? std::min(1.0, double(p.evaluations) / p.budget) : 0.0;
      const int full = static_cast<int>(frac * kCells);
      line << "[" << std::string(full, '#') << std::string(kCells - full, '.') << "] ";
    }
    line << p.evaluations << "/" << p.budget << " evals, best " << Num(p.best_cost) << ", "
         << Num(rate) << " evals/s, ETA " << Num(eta) << " s";
    if (tty_)
      std::cerr << "\r" << line.str() << "\033[K" << std::flush;
    else
      std::cerr << line.str() << "\n";
  }
  void End(const TuneSummary& s) {
    if (quiet_) return;
    if (tty_) std::cerr << "\r\033[K";
    std::cerr << "tune " << variant_ << ": " << s.BriefReport() << "\n";
  }

 private:
  bool quiet_, tty_;
  std::string variant_;
  Clock::time_point last_;
};

struct VariantResult {
  ObserverKind variant;
  Gains gains;
  bool has_omegad = false;
  double default_cost = 0.0;
  RobustCost cost;
  RunSummary metrics;  // of the first scenario at the tuned gains
  TuneSummary summary;
};

// A run that could not be summarized: no metric is defined.
RunSummary UndefinedMetrics() {
  RunSummary m;
  m.status.stable = false;
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  for (ChannelMetrics& c : m.channel) c = {kNan, kNan, kNan, kNan, kNan};
  m.state_min.fill(kNan);
  m.state_max.fill(kNan);
  return m;
}

std::vector<Scenario> WithGains(const TuneConfig& config, const GainSpace& space, const Gains& g) {
  std::vector<Scenario> out;
  out.reserve(config.scenarios.size());
  for (const LoadedConfig& c : config.scenarios) {
    out.push_back(c.scenario);
    space.Apply(g, &out.back());
  }
  return out;
}

ordered_json Triple(const std::array<double, 3>& a) {
  return ordered_json::array({a[0], a[1], a[2]});
}

ordered_json BreakdownJson(const CostBreakdown& b) {
  ordered_json j = {{"status", CostStatusName(b.status)},
                    {"total", b.total},
                    {"error", b.error},
                    {"effort", b.effort},
                    {"rate", b.rate},
                    {"penalty", b.penalty},
                    {"spectral_radius", b.spectral_radius}};
  if (b.status == CostStatus::kUnstableRun) j["t_fail"] = b.t_fail;
  if (!b.message.empty()) j["message"] = b.message;
  return j;
}

ordered_json VariantJson(const VariantResult& r, const TuneConfig& config) {
  ordered_json gains = {{"omega0", Triple(r.gains.omega0)}, {"omegac", Triple(r.gains.omegac)}};
  if (r.has_omegad) gains["omegad"] = Triple(r.gains.omegad);
  ordered_json scen = ordered_json::array();
  for (std::size_t i = 0; i < r.cost.scenarios.size(); ++i)
    scen.push_back(
        {{"name", config.scenario_names[i]}, {"breakdown", BreakdownJson(r.cost.scenarios[i])}});
  // The simulate summary's per-channel metrics, at the tuned gains.
  LoadedConfig first = config.scenarios.front();
  GainSpace(r.variant, config.gains).Apply(r.gains, &first.scenario);
  const ordered_json summary = SummaryToJson(r.metrics, first);
  return {
      {"observer", ObserverName(r.variant)},
      {"gains", gains},
      {"cost", r.cost.value},
      {"default_cost", r.default_cost},
      {"stable", r.cost.all_stable()},
      {"breakdown",
       r.cost.scenarios.size() == 1 ? BreakdownJson(r.cost.scenarios[0]) : ordered_json(scen)},
      {"channels", summary["channels"]},
      {"evaluations", r.summary.evaluations},
      {"global_evaluations", r.summary.global_evaluations},
      {"local_evaluations", r.summary.local_evaluations},
      {"wall_time_s", r.summary.wall_time_s},
      {"algorithms",
       {{"global", config.tuner.global_algorithm}, {"local", config.tuner.local_algorithm}}},
      {"seed", config.tuner.seed},
      {"nlopt_result", {{"global", r.summary.global_result}, {"local", r.summary.local_result}}},
      {"status", TuneStatusName(r.summary.status)}};
}

// The base config with the best variant's gains: `usvtune simulate` runs it.
nlohmann::json BestConfig(const VariantResult& r, const TuneConfig& config) {
  nlohmann::json c = config.base.resolved;
  c.erase("tune");
  nlohmann::json& ctl = c["controller"];
  ctl["observer"] = ObserverName(r.variant);
  ctl["omega0"] = std::vector<double>(r.gains.omega0.begin(), r.gains.omega0.end());
  ctl["omegac"] = std::vector<double>(r.gains.omegac.begin(), r.gains.omegac.end());
  if (r.has_omegad)
    ctl["omegad"] = std::vector<double>(r.gains.omegad.begin(), r.gains.omegad.end());
  return c;
}

std::string GainText(const std::array<double, 3>& a) {
  if (a[0] == a[1] && a[1] == a[2]) return Num(a[0]);
  return Num(a[0]) + "/" + Num(a[1]) + "/" + Num(a[2]);
}

std::string Table(const std::vector<VariantResult>& results) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof(line), "%-7s %-20s %-20s %-14s %12s %12s %9s %9s %9s %6s %s\n",
                "variant", "omega0", "omegac", "omegad", "cost", "default", "maxe_x", "maxe_y",
                "maxe_psi", "evals", "status");
  out << line;
  for (const VariantResult& r : results) {
    const auto& ch = r.metrics.channel;
    std::snprintf(
        line, sizeof(line), "%-7s %-20s %-20s %-14s %12.6g %12.6g %9.3g %9.3g %9.3g %6ld %s\n",
        ObserverName(r.variant), GainText(r.gains.omega0).c_str(), GainText(r.gains.omegac).c_str(),
        r.has_omegad ? GainText(r.gains.omegad).c_str() : "-", r.cost.value, r.default_cost,
        ch[0].max_steady_error, ch[1].max_steady_error, ch[2].max_steady_error,
        r.summary.evaluations, r.cost.all_stable() ? TuneStatusName(r.summary.status) : "UNSTABLE");
    out << line;
  }
  return out.str();
}

}  // namespace

Subcommand AddTuneCommand(CLI::App& parent) {
  auto flags = std::make_shared<TuneFlags>();
  CLI::App* cmd = parent.add_subcommand(
      "tune",
      "Tune omega0, omegac (and omegad) of each observer variant: the equations.md §11 cost over "
      "the "
      "config's scenario set, a global NLopt search, then a local polish (equations.md §12).");
  cmd->add_option("-c,--config", flags->config,
                  "JSON tune config: a scenario config plus a \"tune\" section "
                  "(docs/config_reference.md), e.g. configs/tune_paper.json")
      ->required()
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("--variants", flags->variants,
                  "Comma-separated observers to tune (default: the config's tune.variants, "
                  "else all six): LESO,GESO,HESO,NLESO,NGESO,NHESO")
      ->type_name("LIST")
      ->check(NonEmptyList());
  cmd->add_option("--set", flags->sets,
                  "Override one config value before validation (as for simulate; tune.* keys "
                  "too); repeatable")
      ->type_name("PATH=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("-o,--out", flags->out,
                  "Write the results JSON here (per variant: gains, cost and breakdown, "
                  "channel metrics, evaluations, timings, NLopt codes; and best_config, a "
                  "ready-to-run config for the best variant)")
      ->type_name("FILE")
      ->check(NonEmptyPath());
  cmd->add_option("--max-time", flags->max_time_s,
                  "Wall-clock limit in seconds over all variants, shared equally among those "
                  "not yet tuned (default: tune.max_time; 0: none)")
      ->type_name("S")
      ->check(NonNegativeSeconds());
  cmd->add_flag("-q,--quiet", flags->quiet, "No progress on stderr");
  cmd->footer(
      "SIGINT, SIGTERM, SIGHUP or SIGQUIT stop the search at the next evaluation: the best "
      "gains so far are printed (and written to --out, if given) and the exit status is 128 + "
      "the signal number (130 for SIGINT, 143 for SIGTERM); a second signal exits at once, "
      "writing nothing. A config error, or an --out that names one of the inputs, exits with "
      "status 2 and writes nothing.");
  return {cmd, [flags] { return RunTune(*flags); }};
}

int RunTune(const TuneFlags& flags) {
  std::optional<TuneConfig> config;
  try {
    config = LoadTuneConfigFile(flags.config, flags.sets);
    if (!flags.variants.empty()) {
      config->variants = ParseVariantList(flags.variants);
    }
    std::string why;
    if (!config->cost.IsValid(&why) || !config->robust.IsValid(&why) ||
        !config->gains.IsValid(&why) || !config->tuner.IsValid(&why))
      throw ConfigError(flags.config + ": tune: " + why);
  } catch (const ConfigError& e) {
    std::cerr << "usvtune tune: error: " << e.what() << "\n";
    return kExitUsage;
  }
  const NamedPath outputs[] = {{"--out", flags.out}};
  if (const auto clash = FindOutputClash(outputs, config->input_files)) {
    std::cerr << "usvtune tune: error: " << *clash << "\n";
    return kExitUsage;
  }
  // The results JSON records the config path and holds the resolved
  // configs; a path JSON cannot hold must not cost the whole tune.
  if (!flags.out.empty()) {
    const NamedPath config_path[] = {{"the config file path", flags.config}};
    std::optional<std::string> bad = FindNonUtf8(config_path);
    if (!bad) bad = FindNonUtf8(config->base.resolved, "the resolved config");
    if (!bad) bad = FindNonUtf8(config->resolved_tune, "the resolved tune section");
    if (bad) {
      std::cerr << "usvtune tune: error: " << *bad
                << " is not valid UTF-8, which the --out JSON cannot hold (rename the file, or "
                   "leave out --out)\n";
      return kExitUsage;
    }
  }
  // Before the temporary exists, so that a signal always finds it.
  const StopSignals signals(StopSignals::Mode::kGraceful);
  std::optional<AtomicFile> out_file;
  try {
    if (!flags.out.empty()) out_file.emplace(flags.out);
  } catch (const OutputError& e) {
    std::cerr << "usvtune tune: error: " << e.what() << "\n";
    return kExitFailure;
  }

  const double max_time = flags.max_time_s >= 0.0 ? flags.max_time_s : config->tuner.max_time_s;
  ProgressPrinter progress(flags.quiet);
  const auto start = Clock::now();
  std::vector<VariantResult> results;
  bool interrupted = false;
  for (std::size_t v = 0; v < config->variants.size() && !interrupted; ++v) {
    VariantResult r;
    r.variant = config->variants[v];
    const GainSpace space(r.variant, config->gains);
    r.has_omegad = space.has_omegad();
    const CostFunction cost = [&](const std::vector<double>& x) {
      return EvaluateRobustCost(WithGains(*config, space, space.Decode(x)), config->cost,
                                config->robust)
          .value;
    };
    // The config's own gains: the baseline and the starting point.
    AdrcOptions given = config->base.scenario.controller.adrc;
    Gains g0{given.omega0, given.omegac, {}};
    for (int c = 0; c < 3; ++c) g0.omegad[c] = given.omegad[c].empty() ? 1.0 : given.omegad[c][0];
    r.default_cost =
        EvaluateRobustCost(WithGains(*config, space, g0), config->cost, config->robust).value;

    TunerOptions topt = config->tuner;
    topt.stop = &StopSignals::stop_flag();
    if (max_time > 0.0) {
      const double used = std::chrono::duration<double>(Clock::now() - start).count();
      topt.max_time_s = std::max(1e-3, (max_time - used) / (config->variants.size() - v));
    } else {
      topt.max_time_s = 0.0;
    }
    topt.progress = [&progress](const TuneProgress& p) { progress(p); };
    progress.Begin(ObserverName(r.variant));
    r.summary = Tune(cost, space.lower(), space.upper(), space.Encode(given), topt);
    progress.End(r.summary);
    r.gains = space.Decode(r.summary.x);
    const std::vector<Scenario> best = WithGains(*config, space, r.gains);
    r.cost = EvaluateRobustCost(best, config->cost, config->robust);
    try {
      r.metrics = Summarize(Simulator(best.front()), config->scenarios.front().steady_start);
    } catch (const std::exception&) {
      r.metrics = UndefinedMetrics();  // the cost says why (status invalid)
    }
    interrupted = r.summary.interrupted() || StopSignals::stop_requested();
    results.push_back(std::move(r));
  }

  const VariantResult* best = nullptr;
  for (const VariantResult& r : results)
    if (!best || r.cost.value < best->cost.value) best = &r;

  if (out_file) {
    ordered_json doc = {{"config", flags.config},
                        {"interrupted", interrupted},
                        {"seed", config->tuner.seed},
                        {"tune", config->resolved_tune},
                        {"variants", ordered_json::array()}};
    for (const VariantResult& r : results) doc["variants"].push_back(VariantJson(r, *config));
    if (best) {
      doc["best"] = {{"observer", ObserverName(best->variant)}, {"cost", best->cost.value}};
      doc["best_config"] = BestConfig(*best, *config);
    }
    try {
      out_file->stream() << doc.dump(2) << "\n";
      out_file->Commit();
    } catch (const OutputError& e) {
      std::cerr << "usvtune tune: error: " << e.what() << "\n";
      return kExitFailure;
    }
  }
  std::cout << "config: " << flags.config << " (" << config->scenarios.size() << " scenario"
            << (config->scenarios.size() == 1 ? "" : "s") << ", "
            << AggregateName(config->robust.aggregate) << ", "
            << ErrorCriterionName(config->cost.criterion) << ")\n"
            << Table(results);
  if (best) std::cout << "best: " << ObserverName(best->variant) << "\n";
  if (out_file) std::cout << "wrote " << flags.out << "\n";
  if (interrupted) {
    std::cerr << "usvtune tune: interrupted by " << StopSignals::signal_name() << "; "
              << (out_file ? "wrote the best gains so far to " + flags.out
                           : std::string("the best gains so far are in the table above (no "
                                         "--out: nothing written)"))
              << "\n";
    return StopSignals::exit_code();
  }
  return kExitOk;
}

}  // namespace usvtune::cli
