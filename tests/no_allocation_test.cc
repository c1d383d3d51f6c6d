// The step loop allocates nothing (STYLE "Speed by construction"): a
// Simulator for the paper scenario with waves and wind, for every observer
// variant and both forms, runs with two independent instruments armed:
//   - Eigen's runtime check (EIGEN_RUNTIME_NO_MALLOC with
//     set_is_malloc_allowed(false)); eigen_assert is redefined to record a
//     violation, because the stock one is compiled out under NDEBUG;
//   - a replacement of every global operator new/delete that counts calls.
// Both instruments are first shown to fire on a deliberate allocation.
//
// These macros must precede every include (Eigen reads them once).
#define EIGEN_RUNTIME_NO_MALLOC
void UsvtuneRecordEigenAssert(const char* what, const char* file, int line);
#define eigen_assert(x) \
  ((x) ? static_cast<void>(0) : UsvtuneRecordEigenAssert(#x, __FILE__, __LINE__))

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <new>
#include <numbers>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

#include "core/sim/paper_scenario.h"
#include "core/sim/run_metrics.h"
#include "core/sim/runtime_params.h"
#include "core/sim/simulator.h"
#include "io/run_log_writer.h"
#include "runtime/adrc_controller.h"
#include "testing/paper_on_reference.h"
#include "testing/variant_forms.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_news{0}, g_deletes{0}, g_eigen_violations{0};

void* CountedAlloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n ? n : 1);
}
void* CountedAlignedAlloc(std::size_t n, std::align_val_t a) {
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  void* p = nullptr;
  const std::size_t al = std::max(static_cast<std::size_t>(a), sizeof(void*));
  return posix_memalign(&p, al, n ? n : 1) == 0 ? p : nullptr;
}
void CountedFree(void* p) {
  if (p && g_counting.load(std::memory_order_relaxed))
    g_deletes.fetch_add(1, std::memory_order_relaxed);
  std::free(p);
}
}  // namespace

void UsvtuneRecordEigenAssert(const char* what, const char* file, int line) {
  g_eigen_violations.fetch_add(1, std::memory_order_relaxed);
  std::fprintf(stderr, "eigen_assert failed: %s (%s:%d)\n", what, file, line);
}

void* operator new(std::size_t n) {
  if (void* p = CountedAlloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = CountedAlloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return CountedAlloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return CountedAlloc(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = CountedAlignedAlloc(n, a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  if (void* p = CountedAlignedAlloc(n, a)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return CountedAlignedAlloc(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return CountedAlignedAlloc(n, a);
}
void operator delete(void* p) noexcept { CountedFree(p); }
void operator delete[](void* p) noexcept { CountedFree(p); }
void operator delete(void* p, std::size_t) noexcept { CountedFree(p); }
void operator delete[](void* p, std::size_t) noexcept { CountedFree(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { CountedFree(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { CountedFree(p); }
void operator delete(void* p, std::align_val_t) noexcept { CountedFree(p); }
void operator delete[](void* p, std::align_val_t) noexcept { CountedFree(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { CountedFree(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { CountedFree(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { CountedFree(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  CountedFree(p);
}

namespace usvtune {
namespace {

struct Counts {
  long news = 0, deletes = 0, eigen = 0;
  bool operator==(const Counts&) const = default;
};

std::ostream& operator<<(std::ostream& os, const Counts& c) {
  return os << "{new " << c.news << ", delete " << c.deletes << ", Eigen malloc " << c.eigen << "}";
}

// Runs f with both instruments armed. f must not use gtest assertions
// (their messages allocate).
template <typename F>
Counts Counted(F&& f) {
  g_news = 0;
  g_deletes = 0;
  g_eigen_violations = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  g_counting = true;
  f();
  g_counting = false;
  Eigen::internal::set_is_malloc_allowed(true);
  return {g_news.load(), g_deletes.load(), g_eigen_violations.load()};
}

TEST(NoAllocationInstruments, FireOnDeliberateAllocations) {
  // The counters are not vacuous: a std::vector and an Eigen dynamic matrix
  // are caught by their respective instrument.
  std::vector<int>* keep = nullptr;
  const Counts c1 = Counted([&] { keep = new std::vector<int>(10); });
  EXPECT_EQ(c1.news, 2);  // the vector object and its buffer
  delete keep;
  Eigen::MatrixXd* m = nullptr;
  const Counts c2 = Counted([&] { m = new Eigen::MatrixXd(4, 4); });
  EXPECT_EQ(c2.eigen, 1);  // Eigen's own aligned_malloc check
  delete m;
  // Fixed-size Eigen arithmetic allocates nothing.
  const Counts c3 = Counted([] {
    Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Identity();
    volatile double s = (a * a).sum();
    (void)s;
  });
  EXPECT_EQ(c3, Counts{});
}

// The paper scenario (core/sim/paper_scenario.h), with the
// JONSWAP waves and a wind term added. It starts on the reference (y = 10 m,
// u = 0.5 m/s) instead of 10 m off it: from the paper's zero start the
// transient yaws the vessel through ±1.5 rad, and GESO, NGESO and NHESO at
// these gains leave the 20 m error bound at t ≈ 1.3–1.6 s, which would end
// the run before the 10,000 steps this test needs.
Scenario PaperWithWavesAndWind(ObserverKind kind, ObserverForm form, double T) {
  Scenario s = testing::PaperScenarioOnReference(kind);
  WaveOptions waves;
  waves.direction_rad = 0.5;
  waves.seed = 11;
  WindOptions wind;
  wind.speed_m_s = 3.0;
  wind.direction_rad = 2.0;
  s.disturbances.push_back(waves);
  s.disturbances.push_back(wind);
  s.controller.adrc.form = form;
  s.sim.T = T;
  return s;
}

using Config = testing::VariantForm;
using testing::AllVariantForms;
using testing::VariantFormTestName;

class NoAllocation : public ::testing::TestWithParam<Config> {
 protected:
  // Allocation counts of one Run with a MetricsAccumulator sink.
  Counts RunMetrics(const Scenario& s, RunStatus* status) {
    const Simulator sim(s);  // designs the observers: allowed to allocate
    MetricsAccumulator acc(s.sim.Ts, s.sim.steps(), 0.5 * s.sim.T);
    const Counts c = Counted([&] { *status = sim.Run(acc); });
    (void)acc.Finish(*status);
    return c;
  }
};

TEST_P(NoAllocation, MetricsSinkRunAllocatesNothing) {
  const Config cfg = GetParam();
  const Scenario s = PaperWithWavesAndWind(cfg.kind, cfg.form, 100.0);
  RunStatus st;
  const Counts c = RunMetrics(s, &st);
  ASSERT_TRUE(st.stable) << RunFailureName(st.failure) << " at " << st.t_fail;
  ASSERT_EQ(st.samples, s.sim.steps() + 1);  // all 10,001 samples ran
  EXPECT_EQ(c, Counts{});
}

TEST_P(NoAllocation, CountIndependentOfHorizon) {
  // The robust form of "no allocation per step": whatever Run might do once
  // at its start, 100 steps and 10,000 steps must allocate the same.
  const Config cfg = GetParam();
  RunStatus short_st, long_st;
  const Counts short_c = RunMetrics(PaperWithWavesAndWind(cfg.kind, cfg.form, 1.0), &short_st);
  const Counts long_c = RunMetrics(PaperWithWavesAndWind(cfg.kind, cfg.form, 100.0), &long_st);
  ASSERT_EQ(short_st.samples, 101);
  ASSERT_EQ(long_st.samples, 10001);
  EXPECT_EQ(short_c, long_c);
}

TEST_P(NoAllocation, NoiseAndSaturationPathsAllocateNothing) {
  // The measurement-noise generator and the clipping branch of the mapping
  // (magnitude and rate limits).
  const Config cfg = GetParam();
  Scenario s = PaperWithWavesAndWind(cfg.kind, cfg.form, 100.0);
  s.noise.std = {0.001, 0.001, 0.0005};
  s.noise.seed = 5;
  const Eigen::Vector3d tau_max(8.0, 8.0, 5.0);  // |τ_w| reaches ≈ 8 N, 4.5 N m
  s.controller.tau_max = tau_max;
  s.controller.tau_rate_max = Eigen::Vector3d(80.0, 80.0, 50.0);
  RunStatus st;
  const Counts c = RunMetrics(s, &st);
  ASSERT_EQ(st.samples, s.sim.steps() + 1) << RunFailureName(st.failure) << " at " << st.t_fail;
  EXPECT_EQ(c, Counts{});
  // Premise: the clipping branch really ran (checked outside the count).
  long clipped = 0;
  Simulator(s).Run(
      [&](const StepSample& x) { clipped += (x.tau_b.cwiseAbs() - tau_max).maxCoeff() >= 0.0; });
  EXPECT_GT(clipped, 0);
  RecordProperty("clipped_samples", static_cast<int>(clipped));
}

TEST_P(NoAllocation, ReservedRecordingSinkAllocatesNothing) {
  const Config cfg = GetParam();
  const Scenario s = PaperWithWavesAndWind(cfg.kind, cfg.form, 20.0);
  const Simulator sim(s);
  std::vector<StepSample> log;
  log.reserve(s.sim.steps() + 1);
  RunStatus st;
  const Counts c = Counted([&] { st = sim.Run([&](const StepSample& x) { log.push_back(x); }); });
  ASSERT_EQ(log.size(), static_cast<std::size_t>(s.sim.steps() + 1));
  EXPECT_EQ(c, Counts{});
  EXPECT_EQ(log.back().k, s.sim.steps());
}

// A stream buffer that only counts: what `simulate --out` streams the log
// through, without a file. Its put area is a fixed array, so that overflow()
// runs as a file's would.
class CountingStreamBuf : public std::streambuf {
 public:
  CountingStreamBuf() { setp(buf_, buf_ + sizeof buf_); }
  long bytes() const { return bytes_ + (pptr() - pbase()); }

 protected:
  int_type overflow(int_type c) override {
    bytes_ += pptr() - pbase();
    setp(buf_, buf_ + sizeof buf_);
    if (!traits_type::eq_int_type(c, traits_type::eof())) sputc(traits_type::to_char_type(c));
    return traits_type::not_eof(c);
  }

 private:
  char buf_[8192];
  long bytes_ = 0;
};

// simulate's LoggingSink: metrics and log in one pass, τ_w computed.
struct MetricsAndLog {
  static constexpr bool kWantsDisturbance = true;
  MetricsAccumulator* acc;
  RunLogStreamSink* log;
  void operator()(const StepSample& x) const {
    (*acc)(x);
    (*log)(x);
  }
};

TEST_P(NoAllocation, StreamingLogSinkAllocatesNothing) {
  const Config cfg = GetParam();
  const Scenario s = PaperWithWavesAndWind(cfg.kind, cfg.form, 20.0);
  const Simulator sim(s);
  CountingStreamBuf buf;
  std::ostream out(&buf);
  RunLogStreamSink log(out);
  MetricsAccumulator acc(s.sim.Ts, s.sim.steps(), 0.5 * s.sim.T);
  const Counts c = Counted([&] { sim.Run(MetricsAndLog{&acc, &log}); });
  EXPECT_EQ(c, Counts{});
  EXPECT_EQ(log.rows(), s.sim.steps() + 1);
  EXPECT_GT(buf.bytes(), 100 * log.rows());  // the rows really went out
}

INSTANTIATE_TEST_SUITE_P(AllVariants, NoAllocation, ::testing::ValuesIn(AllVariantForms()),
                         VariantFormTestName);

TEST(NoAllocationTableReference, SplineReferenceRunAllocatesNothing) {
  // The csv reference: a binary search and a cubic per step, on a table
  // built (and allocated) before the run.
  Scenario s = PaperWithWavesAndWind(ObserverKind::kHeso, ObserverForm::kCurrent, 100.0);
  const Reference paper;
  std::vector<double> t;
  std::vector<Eigen::Vector3d> r;
  for (int k = 0; k <= 1000; ++k) {
    t.push_back(0.1 * k);
    r.push_back(paper.Evaluate(0.1 * k).r);
  }
  s.reference.type = ReferenceOptions::Type::kTable;
  s.reference.table = std::make_shared<const CubicSpline3>(std::move(t), std::move(r));
  const Simulator sim(s);
  MetricsAccumulator acc(s.sim.Ts, s.sim.steps(), 0.5 * s.sim.T);
  RunStatus st;
  const Counts c = Counted([&] { st = sim.Run(acc); });
  ASSERT_TRUE(st.stable);
  ASSERT_EQ(st.samples, s.sim.steps() + 1);
  EXPECT_EQ(c, Counts{});
}

TEST(NoAllocationPid, LimitedNoisyRunAllocatesNothing) {
  // The PID path (equations.md §15), with noise and both limits binding so
  // that the back-calculation and the clipping branch run.
  Scenario s = PaperWithWavesAndWind(ObserverKind::kHeso, ObserverForm::kCurrent, 100.0);
  s.controller.type = ControllerOptions::Type::kPid;
  s.noise.std = {0.001, 0.001, 0.0005};
  const Eigen::Vector3d tau_max(8.0, 8.0, 5.0);
  s.controller.tau_max = tau_max;
  s.controller.tau_rate_max = Eigen::Vector3d(80.0, 80.0, 50.0);
  const Simulator sim(s);
  MetricsAccumulator acc(s.sim.Ts, s.sim.steps(), 0.5 * s.sim.T);
  RunStatus st;
  const Counts c = Counted([&] { st = sim.Run(acc); });
  ASSERT_EQ(st.samples, s.sim.steps() + 1) << RunFailureName(st.failure) << " at " << st.t_fail;
  EXPECT_EQ(c, Counts{});
  long clipped = 0;
  sim.Run(
      [&](const StepSample& x) { clipped += (x.tau_b.cwiseAbs() - tau_max).maxCoeff() >= 0.0; });
  EXPECT_GT(clipped, 0);
  // The streaming log sink on the same path.
  CountingStreamBuf buf;
  std::ostream out(&buf);
  RunLogStreamSink log(out);
  MetricsAccumulator acc2(s.sim.Ts, s.sim.steps(), 0.5 * s.sim.T);
  const Counts c2 = Counted([&] { sim.Run(MetricsAndLog{&acc2, &log}); });
  EXPECT_EQ(c2, Counts{});
  EXPECT_EQ(log.rows(), s.sim.steps() + 1);
}

TEST(NoAllocationOpenLoop, CountIndependentOfHorizon) {
  // Open loop: Run builds its OpenLoopInput (a copy of the multisine's
  // frequency and phase tables) once at its start; that is per run, not per
  // step. The count is printed for the record.
  auto run = [](double T) {
    Scenario s = PaperWithWavesAndWind(ObserverKind::kHeso, ObserverForm::kCurrent, T);
    s.controller.type = ControllerOptions::Type::kOpenLoop;
    const Simulator sim(s);
    MetricsAccumulator acc(s.sim.Ts, s.sim.steps(), 0.0);
    RunStatus st;
    const Counts c = Counted([&] { st = sim.Run(acc); });
    EXPECT_EQ(st.samples, s.sim.steps() + 1);
    return c;
  };
  const Counts short_c = run(1.0), long_c = run(100.0);
  std::printf("open loop, per run: %ld new, %ld delete, %ld Eigen malloc\n", long_c.news,
              long_c.deletes, long_c.eigen);
  EXPECT_EQ(short_c, long_c);
}

}  // namespace
}  // namespace usvtune

namespace usvtune {
namespace {

// The runtime controller alone (runtime/adrc_controller.h), as firmware
// steps it, at the default capacity: constructed (allowed to allocate
// nothing either, but outside the count), then 1,000 steps counted.
TEST(NoAllocationRuntime, ControllerStepAllocatesNothing) {
  for (const Config& cfg : AllVariantForms()) {
    Scenario s = PaperWithWavesAndWind(cfg.kind, cfg.form, 10.0);
    s.controller.tau_max = Eigen::Vector3d(8.0, 8.0, 5.0);
    const Simulator sim(s);
    const runtime::AdrcParams<double> p =
        AdrcRuntimeParams(s, {sim.design(0), sim.design(1), sim.design(2)});
    runtime::AdrcController<double> controller(p);
    double tau_sum = 0.0;
    const Counts c = Counted([&] {
      for (int k = 0; k < 1000; ++k) {
        const double t = 0.01 * k;
        const double y[3] = {0.5 * t, 10.0 + 0.1 * std::sin(t), 0.1};
        const double r[3] = {0.5 * t, 10.0, 0.1}, rd[3] = {0.5, 0.0, 0.0}, rdd[3] = {};
        double tau[3];
        controller.Step(y, r, rd, rdd, tau);
        tau_sum += tau[0] + tau[1] + tau[2];
      }
    });
    EXPECT_EQ(c, Counts{}) << ObserverName(cfg.kind);
    EXPECT_TRUE(std::isfinite(tau_sum));
  }
}

}  // namespace
}  // namespace usvtune
