#include "analysis/hull_draws.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "core/model/random.h"
#include "core/text/number_text.h"

namespace usvtune {
namespace {

constexpr int P = HullParams::kSize;

std::string Name(int i) { return std::string(HullParams::kNames[i]); }

// The θ indices with variance > 0 (the drawn ones), and Σ over them.
struct FreeBlock {
  std::array<int, P> index{};
  int n = 0;
  Eigen::MatrixXd covariance;
};

FreeBlock DrawnBlock(const HullCovariance& covariance) {
  FreeBlock b;
  for (int i = 0; i < P; ++i)
    if (covariance(i, i) > 0) b.index[b.n++] = i;
  b.covariance.resize(b.n, b.n);
  for (int a = 0; a < b.n; ++a)
    for (int c = 0; c < b.n; ++c) b.covariance(a, c) = covariance(b.index[a], b.index[c]);
  return b;
}

}  // namespace

HullDistribution HullDistribution::FromStdAndCorrelation(
    const HullParams& mean, const std::array<double, HullParams::kSize>& std,
    const HullCovariance& correlation) {
  HullDistribution d;
  d.mean = mean;
  for (int i = 0; i < P; ++i)
    for (int j = 0; j < P; ++j) d.covariance(i, j) = std[i] * correlation(i, j) * std[j];
  return d;
}

bool HullDistribution::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  for (int i = 0; i < P; ++i)
    if (!(mean[i] > 0) || !std::isfinite(mean[i]))
      return fail("mean." + Name(i) + ": " + Num(mean[i]) + " must be > 0");
  if (!covariance.allFinite()) return fail("covariance: not finite");
  for (int i = 0; i < P; ++i) {
    if (!(covariance(i, i) >= 0))
      return fail("covariance: the variance of " + Name(i) + " is " + Num(covariance(i, i)) +
                  " (must be >= 0)");
    for (int j = 0; j < i; ++j) {
      const double scale = std::sqrt(covariance(i, i) * covariance(j, j));
      if (std::abs(covariance(i, j) - covariance(j, i)) > 1e-12 * scale)
        return fail("covariance: not symmetric at " + Name(i) + ", " + Name(j));
      if (scale == 0 && covariance(i, j) != 0)
        return fail("covariance: " + Name(i) + ", " + Name(j) +
                    " covary although one has zero variance");
    }
  }
  const FreeBlock b = DrawnBlock(covariance);
  if (b.n > 0 && Eigen::LLT<Eigen::MatrixXd>(b.covariance).info() != Eigen::Success) {
    std::string names;
    for (int a = 0; a < b.n; ++a) names += (a ? ", " : "") + Name(b.index[a]);
    return fail("covariance: not positive definite over the drawn parameters (" + names + ")");
  }
  return true;
}

HullSampler::HullSampler(const HullDistribution& distribution) : d_(distribution) {
  std::string error;
  if (!d_.IsValid(&error)) throw std::invalid_argument("hull distribution: " + error);
  const FreeBlock b = DrawnBlock(d_.covariance);
  free_ = b.index;
  n_free_ = b.n;
  if (n_free_ > 0) lower_.topLeftCorner(n_free_, n_free_) = b.covariance.llt().matrixL();
}

HullDraw HullSampler::Draw(std::uint64_t seed, std::uint64_t index) const {
  Rng rng(StreamSeed(seed, index));
  HullDraw out;
  for (;; ++out.rejected) {
    if (out.rejected > kMaxRejectionsPerDraw)
      throw std::invalid_argument("hull distribution: draw " + std::to_string(index) + ": " +
                                  std::to_string(kMaxRejectionsPerDraw) +
                                  " draws in a row had a parameter <= 0");
    Eigen::Matrix<double, P, 1> xi = Eigen::Matrix<double, P, 1>::Zero();
    for (int a = 0; a < n_free_; ++a) xi[a] = rng.Normal();
    const Eigen::Matrix<double, P, 1> step = lower_ * xi;
    out.theta = d_.mean;
    for (int a = 0; a < n_free_; ++a) out.theta[free_[a]] += step[a];
    bool physical = true;
    for (int i = 0; i < P; ++i) physical = physical && out.theta[i] > 0;
    if (physical) return out;
  }
}

HullDraws DrawHulls(const HullDistribution& distribution, std::uint64_t seed, long n) {
  if (n < 1) throw std::invalid_argument("hull draws: n = " + std::to_string(n) + " must be >= 1");
  const HullSampler sampler(distribution);
  HullDraws out;
  out.theta.reserve(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    const HullDraw d = sampler.Draw(seed, static_cast<std::uint64_t>(i));
    out.theta.push_back(d.theta);
    out.rejected += d.rejected;
  }
  if (out.rejected > n)  // more than half of the n + rejected draws made
    throw std::invalid_argument("hull distribution: " + std::to_string(out.rejected) + " of " +
                                std::to_string(out.rejected + n) +
                                " draws had a parameter <= 0 (more than half): the covariance is "
                                "too wide for this model");
  return out;
}

}  // namespace usvtune
