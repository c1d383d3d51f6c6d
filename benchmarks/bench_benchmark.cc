// Wall time of `usvtune bench` on configs/bench_paper.json: the main
// matrix (7 variants × 5 scenarios plus the harmonic study's HESO[1+2] on
// two of them, samples recorded and reduced to the bench metrics) on 1 and
// 2 threads, without logs (logs:0), with every log formatted as CSV into a
// stream that discards it (logs:1: the formatting alone), and with every
// log written to a file as `bench` writes it (logs:2: AtomicFile without
// sync in a temporary directory, the kernel's copy included: what
// bench.json's matrix_s measures). Then the studies (ω0 sweep,
// discretization). Target (issue 12): the matrix with its logs ≤ 0.25 s.
// batched: 1 runs compatible runs in BatchSimulator lanes (the default),
// 0 every run on the scalar Simulator (BenchOptions::batched): the ratio
// of the two is what the lanes buy the bench (issue 12 point 2).
// BM_MonteCarlo: a verify-like campaign on one thread, the draws one by one
// through the scalar Simulator (0) against RunMonteCarlo, which runs
// kDefaultLanes draws per BatchSimulator (1): the ratio of the two is what
// the batched lanes buy a campaign (issue 12 point 2).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <atomic>
#include <charconv>
#include <filesystem>
#include <ostream>
#include <streambuf>
#include <string>

#include "analysis/monte_carlo.h"
#include "analysis/observer_bench.h"
#include "analysis/uncertainty.h"
#include "core/sim/paper_scenario.h"
#include "io/atomic_file.h"
#include "io/bench/bench_config_reader.h"
#include "io/bench/bench_report_writer.h"
#include "io/run_log_writer.h"
#include "io/shortest_number.h"

namespace usvtune {
namespace {

const BenchConfig& Config() {
  static const BenchConfig c =
      LoadBenchConfigFile(std::string(USVTUNE_SOURCE_DIR) + "/configs/bench_paper.json");
  return c;
}

std::size_t MainRuns(const BenchConfig& c) {
  return c.scenarios.back().first_run + c.scenarios.back().variants.size();
}

// A stream buffer that counts what it is given and keeps nothing.
class CountingBuffer : public std::streambuf {
 public:
  std::streamsize count() const { return count_; }

 protected:
  std::streamsize xsputn(const char*, std::streamsize n) override {
    count_ += n;
    return n;
  }
  int_type overflow(int_type c) override {
    if (!traits_type::eq_int_type(c, traits_type::eof())) ++count_;
    return traits_type::not_eof(c);
  }

 private:
  std::streamsize count_ = 0;
};

void BM_MainMatrix(benchmark::State& state) {
  const BenchConfig& c = Config();
  const std::span<const BenchRun> runs = std::span<const BenchRun>(c.runs).first(MainRuns(c));
  BenchOptions o;
  o.threads = static_cast<int>(state.range(0));
  const int logs = static_cast<int>(state.range(1));
  o.batched = state.range(2) != 0;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("usvtune_bench_benchmark_" + std::to_string(::getpid()));
  if (logs == 2) std::filesystem::create_directories(dir);
  std::atomic<long long> bytes{0};
  const BenchLogCallback format = [&](std::size_t, std::span<const StepSample> samples) {
    CountingBuffer counted;
    std::ostream out(&counted);
    WriteBenchLogCsv(samples, out);
    bytes += counted.count();
  };
  const BenchLogCallback write = [&](std::size_t k, std::span<const StepSample> samples) {
    AtomicFile f((dir / (std::to_string(k) + ".csv")).string(), AtomicFile::Durability::kNoSync);
    WriteBenchLogCsv(samples, f.stream());
    f.Commit();
  };
  for (auto _ : state) {
    const std::vector<BenchResult> r = RunObserverBench(runs, o,
                                                        logs == 0   ? nullptr
                                                        : logs == 1 ? format
                                                                    : write);
    benchmark::DoNotOptimize(r.data());
  }
  if (logs == 2) std::filesystem::remove_all(dir);
  state.counters["runs"] = static_cast<double>(runs.size());
  if (logs == 1)
    state.counters["log_MB"] =
        static_cast<double>(bytes.load()) / 1e6 / static_cast<double>(state.iterations());
}
BENCHMARK(BM_MainMatrix)
    ->ArgsProduct({{1, 2}, {0, 1, 2}, {0, 1}})
    ->ArgNames({"threads", "logs", "batched"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One log (paper_noise, NHESO: 10,001 rows of 31 numbers, 5.8 MB) written
// to a file as `bench` writes it (AtomicFile without sync), by the writer
// before 2026-12-23 (per row a std::string handed to operator<<, through the
// file stream's 8 KiB buffer; kept here as the reference: same bytes) (0)
// against WriteBenchLogCsv (1): the ratio in one binary.
void WriteBenchLogCsvPerRow(std::span<const StepSample> samples, std::ostream& out) {
  out << BenchLogHeader() << '\n';
  std::string line;
  char buf[kShortestNumberRoom];
  for (const StepSample& s : samples) {
    line.clear();
    const RunLogRow row = ToRunLogRow(s);
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) line += ',';
      line.append(buf, WriteShortestNumber(buf, row[c]));
    }
    for (const Eigen::Vector3d* v : {&s.f, &s.p_hat, &s.v_hat})
      for (int i = 0; i < 3; ++i) {
        line += ',';
        line.append(buf, WriteShortestNumber(buf, (*v)[i]));
      }
    line += '\n';
    out << line;
  }
}

// The recorded samples of the paper_noise/NHESO run, the log both
// benchmarks below write (31 numbers a row).
std::vector<StepSample> PaperNoiseNhesoSamples() {
  const BenchConfig& c = Config();
  std::size_t run = 0;
  while (c.runs[run].scenario != "paper_noise" || c.runs[run].variant != "NHESO") ++run;
  std::vector<StepSample> samples;
  RunBenchCase(c.runs[run], &samples);
  return samples;
}

void BM_BenchLogCsv(benchmark::State& state) {
  const std::vector<StepSample> samples = PaperNoiseNhesoSamples();
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("usvtune_bench_log_" + std::to_string(::getpid()) + ".csv"))
                               .string();
  const bool block = state.range(0) != 0;
  for (auto _ : state) {
    AtomicFile f(path, AtomicFile::Durability::kNoSync);
    if (block)
      WriteBenchLogCsv(samples, f.stream());
    else
      WriteBenchLogCsvPerRow(samples, f.stream());
    f.Commit();
  }
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
  state.counters["numbers_per_s"] = benchmark::Counter(
      static_cast<double>(samples.size()) * 31, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BenchLogCsv)->Arg(0)->Arg(1)->ArgName("block")->Unit(benchmark::kMillisecond);

// The numbers of that log (310,031) through std::to_chars (0) against
// WriteShortestNumber (1, Dragonbox digits, io/shortest_number.cc): the
// conversion alone, into one buffer, in one binary (the two give the same
// bytes, tests/shortest_number_test.cc).
void BM_ShortestNumber(benchmark::State& state) {
  const std::vector<StepSample> samples = PaperNoiseNhesoSamples();
  std::vector<double> numbers;
  for (const StepSample& s : samples) {
    for (double x : ToRunLogRow(s)) numbers.push_back(x);
    for (const Eigen::Vector3d* v : {&s.f, &s.p_hat, &s.v_hat})
      for (int i = 0; i < 3; ++i) numbers.push_back((*v)[i]);
  }
  std::vector<char> text(numbers.size() * (kShortestNumberChars + 1) + kShortestNumberRoom);
  const bool ours = state.range(0) != 0;
  std::size_t bytes = 0;
  for (auto _ : state) {
    char* p = text.data();
    for (double x : numbers) {
      p = ours ? WriteShortestNumber(p, x) : std::to_chars(p, p + kShortestNumberChars, x).ptr;
      *p++ = ',';
    }
    bytes = static_cast<std::size_t>(p - text.data());
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["numbers_per_s"] = benchmark::Counter(
      static_cast<double>(numbers.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ShortestNumber)->Arg(0)->Arg(1)->ArgName("ours")->Unit(benchmark::kMillisecond);

void BM_Studies(benchmark::State& state) {
  const BenchConfig& c = Config();
  const std::span<const BenchRun> runs = std::span<const BenchRun>(c.runs).subspan(MainRuns(c));
  BenchOptions o;
  o.threads = 2;
  o.batched = state.range(0) != 0;
  for (auto _ : state) {
    const std::vector<BenchResult> r = RunObserverBench(runs, o);
    benchmark::DoNotOptimize(r.data());
  }
  state.counters["runs"] = static_cast<double>(runs.size());
}
BENCHMARK(BM_Studies)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("batched")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// 32 draws of the paper scenario (eq. (36) disturbance, noise, saturation),
// 100 s each: plant scale, b0 and noise level drawn.
const std::vector<Scenario>& CampaignDraws() {
  static const std::vector<Scenario> draws = [] {
    Scenario base = PaperScenario();
    base.noise.std = Eigen::Vector3d(0.01, 0.01, 0.001);
    base.controller.tau_max = Eigen::Vector3d(20.0, 20.0, 5.0);
    UncertaintySpec spec;
    spec.samples = 32;
    spec.seed = 1;
    spec.plant_scale = Distribution{Distribution::Kind::kUniform, 0.7, 1.3};
    spec.b0 = Distribution{Distribution::Kind::kNormal, 1.0, 0.1};
    return DrawScenarios(base, spec, nullptr);
  }();
  return draws;
}

void BM_MonteCarlo(benchmark::State& state) {
  const std::vector<Scenario>& draws = CampaignDraws();
  const bool batched = state.range(0) != 0;
  MonteCarloOptions o;
  o.threads = 1;
  for (auto _ : state) {
    if (batched) {
      const std::vector<MonteCarloRun> r = RunMonteCarlo(draws, o);
      benchmark::DoNotOptimize(r.data());
    } else {
      for (const Scenario& s : draws) {
        const MonteCarloRun r = RunMonteCarloCase(s, 0.0);
        benchmark::DoNotOptimize(r.max_error);
      }
    }
  }
  const double steps = static_cast<double>(draws.size()) * (draws[0].sim.steps() + 1);
  state.counters["scenario_steps_per_s"] =
      benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MonteCarlo)->Arg(0)->Arg(1)->ArgName("batched")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace usvtune

BENCHMARK_MAIN();
