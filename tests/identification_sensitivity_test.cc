// The analytic segment Jacobian of the shooting fit (forward sensitivities,
// optimizers/identification/shooting_sensitivity.h, equations.md §13.3)
// against automatic differentiation of the same residual functor: the
// residuals are those of the functor on doubles to the bit (the state is
// integrated by the same expressions) and every Jacobian entry agrees to 1e-8 of its column's
// largest entry. Both differentiate the same RK4 map exactly, so they
// differ only by rounding: ~1e-16 per operation, amplified over the 50
// steps and the condition of the segment's state transition by well under
// 1e8.
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "optimizers/identification/shooting_residual.h"
#include "optimizers/identification/solver/shooting_cost.h"
#include "testing/identification_log_maker.h"
#include "testing/test_util.h"

namespace usvtune {
namespace {

using testing::IssueNoise;
using testing::RelNear;
constexpr int P = HullParams::kSize;

struct Case {
  IdentLoss loss = IdentLoss::kNone;
  double theta_scale = 1.1;  // every θ times this
  double mass_scale = 1.0;   // the masses once more: < 1 makes θ fast (more substeps)
  int substeps = 1;
};

// Compares ShootingCost<kBias, kNext> with the autodiff of the same
// functor at a point away from the truth and off the log's states.
template <bool kBias, bool kNext>
void ExpectSameAsAutodiff(const IdentificationLog& log, const Case& c) {
  const std::array<double, kIdentChannels> sigma = IssueNoise();
  ShootingWeights w;
  for (int i = 0; i < kIdentChannels; ++i) {
    w.inv_sigma[i] = 1.0 / sigma[i];
    w.inv_continuity[i] = 10.0 / sigma[i];
  }
  w.loss = c.loss;
  w.loss_scale = 1.5;  // so that the robust losses act on many residuals
  ShootingSegment seg;
  seg.log = &log;
  seg.i0 = 100;
  seg.i1 = 150;
  seg.has_next = kNext;
  seg.substeps = c.substeps;
  seg.used = {true, true, true, true, true, true};
  seg.max_speed = Eigen::Vector3d(1.5, 0.5, 0.5);
  for (std::size_t k = seg.i0; k < seg.i1; ++k)
    seg.max_dt = std::max(seg.max_dt, log.t[k + 1] - log.t[k]);
  seg.weights = &w;
  const int nr = seg.num_residuals();

  using F = ShootingResidual<kBias, kNext>;
  std::unique_ptr<ceres::CostFunction> autodiff;
  if constexpr (kBias && kNext)
    autodiff.reset(new ceres::AutoDiffCostFunction<F, ceres::DYNAMIC, P, 3, 6, 6>(new F(seg), nr));
  else if constexpr (kBias)
    autodiff.reset(new ceres::AutoDiffCostFunction<F, ceres::DYNAMIC, P, 3, 6>(new F(seg), nr));
  else if constexpr (kNext)
    autodiff.reset(new ceres::AutoDiffCostFunction<F, ceres::DYNAMIC, P, 6, 6>(new F(seg), nr));
  else
    autodiff.reset(new ceres::AutoDiffCostFunction<F, ceres::DYNAMIC, P, 6>(new F(seg), nr));
  const ShootingCost<kBias, kNext> analytic(seg);
  ASSERT_EQ(analytic.num_residuals(), nr);
  ASSERT_EQ(analytic.parameter_block_sizes(), autodiff->parameter_block_sizes());

  std::array<double, P> q;
  for (int i = 0; i < P; ++i)
    q[i] = BlockValue(i, c.theta_scale * Cybership2Hull()[i] * (i < 3 ? c.mass_scale : 1.0));
  std::array<double, 3> b = {0.1, -0.05, 0.02};
  std::array<double, 6> s0, s1;
  for (int i = 0; i < 6; ++i) {
    s0[i] = log.z[seg.i0][i] + 0.01;
    s1[i] = log.z[seg.i1][i] - 0.01;
  }
  std::vector<double*> blocks = {q.data()};
  if (kBias) blocks.push_back(b.data());
  blocks.push_back(s0.data());
  if (kNext) blocks.push_back(s1.data());
  const std::vector<int32_t>& sizes = autodiff->parameter_block_sizes();
  const std::size_t nb = sizes.size();
  std::vector<std::vector<double>> ja(nb), jb(nb);
  std::vector<double*> pa(nb), pb(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    ja[k].assign(nr * sizes[k], 0.0);
    jb[k].assign(nr * sizes[k], 7.0);  // every entry must be written
    pa[k] = ja[k].data();
    pb[k] = jb[k].data();
  }
  std::vector<double> ra(nr), rb(nr), rc(nr);
  ASSERT_TRUE(autodiff->Evaluate(blocks.data(), ra.data(), pa.data()));
  ASSERT_TRUE(analytic.Evaluate(blocks.data(), rb.data(), pb.data()));
  ASSERT_TRUE(analytic.Evaluate(blocks.data(), rc.data(), nullptr));
  // The double path is the functor on doubles itself; the Jet path rounds
  // its values differently (a Jet divides by multiplying with 1/b), so
  // against it the residuals agree to rounding, not to the bit.
  for (int i = 0; i < nr; ++i) {
    EXPECT_EQ(rb[i], rc[i]) << "residual " << i;
    EXPECT_TRUE(RelNear(rb[i], ra[i], 1e-12, std::max(1.0, std::abs(ra[i])))) << "residual " << i;
  }
  for (std::size_t k = 0; k < nb; ++k)
    for (int j = 0; j < sizes[k]; ++j) {
      double scale = 0.0;
      for (int i = 0; i < nr; ++i) scale = std::max(scale, std::abs(ja[k][i * sizes[k] + j]));
      for (int i = 0; i < nr; ++i)
        ASSERT_TRUE(RelNear(jb[k][i * sizes[k] + j], ja[k][i * sizes[k] + j], 1e-8,
                            std::max(scale, 1e-300)))
            << "block " << k << " column " << j << " residual " << i;
    }

  // A null Jacobian pointer (a constant block) is skipped, the others kept.
  std::vector<double> j0(nr * P);
  std::vector<double*> some(nb, nullptr);
  some[0] = j0.data();
  ASSERT_TRUE(analytic.Evaluate(blocks.data(), rb.data(), some.data()));
  for (int i = 0; i < nr * P; ++i) ASSERT_EQ(j0[i], jb[0][i]);
}

const IdentificationLog& NoisyLog() {
  static const IdentificationLog log = [] {
    testing::ExperimentSpec spec;
    spec.T = 20.0;  // 201 samples at 10 Hz: the segment is 100 … 150
    spec.noise = IssueNoise();
    return testing::MakeExperimentLog(spec);
  }();
  return log;
}

TEST(ShootingSensitivity, MatchesAutodiffEveryBlockLayout) {
  const Case c;
  ExpectSameAsAutodiff<false, false>(NoisyLog(), c);
  ExpectSameAsAutodiff<false, true>(NoisyLog(), c);
  ExpectSameAsAutodiff<true, false>(NoisyLog(), c);
  ExpectSameAsAutodiff<true, true>(NoisyLog(), c);
}

TEST(ShootingSensitivity, MatchesAutodiffWithRobustLosses) {
  for (IdentLoss loss : {IdentLoss::kHuber, IdentLoss::kCauchy}) {
    Case c;
    c.loss = loss;
    ExpectSameAsAutodiff<true, true>(NoisyLog(), c);
  }
}

TEST(ShootingSensitivity, MatchesAutodiffWithSubsteps) {
  // Given substeps, and a trial θ fast enough (masses / 64: the sway time
  // constant below the sample interval) that StableSubsteps adds more.
  Case c;
  c.substeps = 3;
  ExpectSameAsAutodiff<true, true>(NoisyLog(), c);
  c.substeps = 1;
  c.mass_scale = 1.0 / 64;
  ASSERT_GT(StableSubsteps(
                [&] {
                  HullParams p = Cybership2Hull();
                  for (int i = 0; i < 3; ++i) p[i] *= 1.1 * c.mass_scale;
                  for (int i = 3; i < P; ++i) p[i] *= 1.1;
                  return p;
                }(),
                Eigen::Vector3d(1.5, 0.5, 0.5), NoisyLog().t[1] - NoisyLog().t[0], 1),
            1);
  ExpectSameAsAutodiff<false, true>(NoisyLog(), c);
}

}  // namespace
}  // namespace usvtune
