#include "apps/tune_command.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "analysis/robust_cost.h"
#include "apps/cli_checks.h"
#include "apps/exit_codes.h"
#include "apps/process_group.h"
#include "apps/stop_signals.h"
#include "core/text/number_text.h"
#include "io/atomic_file.h"
#include "io/output_paths.h"
#include "io/tuning/tune_config_reader.h"
#include "io/tuning/tune_results_writer.h"
#include "optimizers/tuning/tune_variants.h"

namespace usvtune::cli {
namespace {

using Clock = std::chrono::steady_clock;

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

// Whether gain `name` ("omega0", …) of channel c ended on a search bound.
bool OnBound(const TunedVariant& r, const std::string& name, int c) {
  static const char* const kChannels[] = {".x", ".y", ".psi"};
  for (const BoundHit& h : r.on_bound)
    if (h.gain == name || h.gain == name + kChannels[c]) return true;
  return false;
}

// The gain per channel, shared ones once; "*" marks one on its bound (one
// word still, so that the table keeps its columns).
std::string GainText(const TunedVariant& r, const std::string& name,
                     const std::array<double, 3>& a) {
  auto cell = [&](int c) { return Num(a[c]) + (OnBound(r, name, c) ? "*" : ""); };
  if (a[0] == a[1] && a[1] == a[2] && cell(0) == cell(1) && cell(1) == cell(2)) return cell(0);
  return cell(0) + "/" + cell(1) + "/" + cell(2);
}

// The fourth column: ωd of HESO/NHESO, "f=" and ωf of the PID (its
// derivative filter, equations.md §15), "-" otherwise.
std::string FourthGain(const TunedVariant& r) {
  if (r.variant.is_pid()) return "f=" + GainText(r, "omegaf", r.gains.omegaf);
  return r.has_omegad ? GainText(r, "omegad", r.gains.omegad) : "-";
}

std::string Table(const std::vector<TunedVariant>& results) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof(line), "%-7s %-20s %-20s %-14s %12s %12s %9s %9s %9s %6s %s\n",
                "variant", "omega0", "omegac", "omegad", "cost", "default", "maxe_x", "maxe_y",
                "maxe_psi", "evals", "status");
  out << line;
  for (const TunedVariant& r : results) {
    const auto& ch = r.metrics.channel;
    std::snprintf(
        line, sizeof(line), "%-7s %-20s %-20s %-14s %12.6g %12.6g %9.3g %9.3g %9.3g %6ld %s\n",
        r.variant.name(), r.variant.is_pid() ? "-" : GainText(r, "omega0", r.gains.omega0).c_str(),
        GainText(r, "omegac", r.gains.omegac).c_str(), FourthGain(r).c_str(), r.cost.value,
        r.baseline_cost, ch[0].max_steady_error, ch[1].max_steady_error, ch[2].max_steady_error,
        r.search.evaluations, r.cost.all_stable() ? TuneStatusName(r.search.status) : "UNSTABLE");
    out << line;
  }
  for (const TunedVariant& r : results)
    if (!r.on_bound.empty()) {
      out << "* on its search bound (see the warnings)\n";
      break;
    }
  return out.str();
}

// The smallest of `f` over the channels; NaN only when every one is.
template <class F>
double Smallest(const TunedVariant& r, F f) {
  double out = std::numeric_limits<double>::quiet_NaN();
  for (const LoopMargins& m : r.margins)
    if (!std::isnan(f(m)) && !(f(m) >= out)) out = f(m);
  return out;
}

// The loop margins at the tuned gains (equations.md §16), the smallest
// over the channels; rows indented, so that each variant's first row
// stays the one line that starts with its name.
std::string MarginTable(const std::vector<TunedVariant>& results, const MarginConstraints& c) {
  std::ostringstream out;
  char line[256];
  out << "loop margins at the tuned gains (smallest over x, y, psi):\n";
  std::snprintf(line, sizeof(line), "  %-7s %8s %8s %8s %9s %8s%s\n", "variant", "PM_deg", "GM_dB",
                "GMlo_dB", "DM_s", "Ms", c.active() ? " constraints" : "");
  out << line;
  for (const TunedVariant& r : results) {
    std::snprintf(line, sizeof(line), "  %-7s %8.3g %8.3g %8.3g %9.3g %8.3g%s\n", r.variant.name(),
                  Smallest(r, [](const LoopMargins& m) { return m.phase_margin_deg; }),
                  Smallest(r, [](const LoopMargins& m) { return m.gain_margin_db; }),
                  -Smallest(r, [](const LoopMargins& m) { return -m.gain_reduction_margin_db; }),
                  Smallest(r, [](const LoopMargins& m) { return m.delay_margin_s; }),
                  -Smallest(r, [](const LoopMargins& m) { return -m.ms; }),
                  c.active() ? (r.constraints_met ? " met" : " NOT MET") : "");
    out << line;
  }
  return out.str();
}

// One stderr line per gain that ended on a search bound.
void WarnOnBound(const std::vector<TunedVariant>& results) {
  for (const TunedVariant& r : results)
    for (const BoundHit& h : r.on_bound)
      std::cerr << "usvtune tune: warning: " << r.variant.name() << " " << h.Warning() << "\n";
}

// --config-out, else <out stem>_config.json beside --out, else none.
std::string ConfigOutPath(const TuneFlags& flags) {
  if (!flags.config_out.empty() || flags.out.empty()) return flags.config_out;
  const std::filesystem::path out(flags.out);
  return (out.parent_path() / (out.stem().string() + "_config.json")).string();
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
                  "Comma-separated variants to tune (default: the config's tune.variants, "
                  "else the six observers): LESO,GESO,HESO,NLESO,NGESO,NHESO and PID (the "
                  "baseline: omegac and the derivative filter omegaf)")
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
  cmd->add_option("--config-out", flags->config_out,
                  "Write the best variant's ready-to-run config (the results' best_config) "
                  "here, for `usvtune simulate -c` (default with --out: <out stem>_config.json "
                  "beside it)")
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
      "writing nothing. A config error, or an --out or --config-out that names one of the "
      "inputs, exits with "
      "status 2 and writes nothing. With --out, the best variant's config also goes to "
      "<out stem>_config.json beside it (tuned.json: tuned_config.json), or to --config-out; "
      "the default one is not written after an interruption.");
  return {cmd, [flags] { return RunTune(*flags); }};
}

int RunTune(const TuneFlags& flags) {
  std::optional<TuneConfig> config;
  TuneVariantsOptions options;
  std::string error;
  try {
    config = LoadTuneConfigFile(flags.config, flags.sets);
    if (!flags.variants.empty()) {
      config->variants = ParseVariantList(flags.variants);
    }
    options = TuneSearchOptions(*config, flags.max_time_s);
    std::string why;
    if (!options.IsValid(&why)) throw ConfigError(flags.config + ": tune: " + why);
  } catch (const ConfigError& e) {
    error = std::string("usvtune tune: error: ") + e.what();
  }
  // Under MPI, a config that one rank reads differently (another file
  // system, another file) must not leave the others searching alone.
  if (!processes::AllOk(error.empty(), error, kExitUsage)) {
    std::cerr << error << "\n";
    return kExitUsage;
  }
  const std::string config_out = ConfigOutPath(flags);
  const NamedPath outputs[] = {{"--out", flags.out}, {"--config-out", config_out}};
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
  std::optional<AtomicFile> out_file, config_file;
  // Only rank 0 writes (the others compute the same results).
  try {
    if (!flags.out.empty() && processes::IsRoot()) out_file.emplace(flags.out);
    if (!config_out.empty() && processes::IsRoot()) config_file.emplace(config_out);
    error.clear();
  } catch (const OutputError& e) {
    error = std::string("usvtune tune: error: ") + e.what();
  }
  if (!processes::AllOk(error.empty(), error, kExitFailure)) {
    std::cerr << error << "\n";
    return kExitFailure;
  }

  ProgressPrinter progress(flags.quiet);
  // Alone: StopSignals' flag. Under MPI: the stop every rank agreed on,
  // rank 0's clock for the time limit (mpi/stop_agreement.h), and each
  // evaluation's scenarios shared among the ranks.
  options.stop = processes::StopFlag();
  options.tuner.agree_stop = processes::StopAgreement();
  options.robust.partition = processes::Partition();
  options.begin = [&progress](ControllerVariant v) { progress.Begin(v.name()); };
  options.progress = [&progress](const TuneProgress& p) { progress(p); };
  options.end = [&progress](ControllerVariant, const TuneSummary& s) { progress.End(s); };
  std::vector<Scenario> scenarios;
  for (const LoadedConfig& c : config->scenarios) scenarios.push_back(c.scenario);
  const TuneVariantsSummary results =
      TuneVariants(scenarios, config->base.scenario.controller, options);
  const TunedVariant* best = results.best();

  // The default config file is of a finished tune only: the best-so-far
  // of an interrupted one is in the results (and in an explicit
  // --config-out).
  if (results.interrupted && flags.config_out.empty()) config_file.reset();
  // The config file only once the results are complete.
  if (out_file || config_file) {
    try {
      if (out_file) WriteTuneResults(out_file->stream(), results, *config, flags.config);
      if (config_file && best) config_file->stream() << BestConfig(*best, *config).dump(2) << "\n";
      if (out_file) out_file->Commit();
      if (config_file && best) config_file->Commit();
    } catch (const OutputError& e) {
      std::cerr << "usvtune tune: error: " << e.what() << "\n";
      return kExitFailure;
    }
  }
  std::cout << "config: " << flags.config << " (" << config->scenarios.size() << " scenario"
            << (config->scenarios.size() == 1 ? "" : "s") << ", "
            << AggregateName(config->robust.aggregate) << ", "
            << ErrorCriterionName(config->cost.criterion) << ")\n"
            << Table(results.variants) << MarginTable(results.variants, config->constraints);
  WarnOnBound(results.variants);
  if (best) std::cout << "best: " << best->variant.name() << "\n";
  if (out_file) std::cout << "wrote " << flags.out << "\n";
  if (config_file && best) std::cout << "wrote " << config_out << "\n";
  if (const std::string traffic = processes::TrafficReport(); !traffic.empty() && !flags.quiet)
    std::cerr << "usvtune tune: " << traffic << "\n";
  if (results.interrupted) {
    std::cerr << "usvtune tune: interrupted by " << processes::StopSignalName() << "; "
              << (out_file ? "wrote the best gains so far to " + flags.out
                           : std::string("the best gains so far are in the table above (no "
                                         "--out: nothing written)"))
              << "\n";
    return processes::StopExitCode();
  }
  return kExitOk;
}

}  // namespace usvtune::cli
