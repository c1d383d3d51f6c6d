// Hull draws for Monte Carlo campaigns (equations.md §17): θ = θ̂ + L ξ
// with L Lᵀ = Σ and ξ ~ N(0, I), a draw with any θ_j ≤ 0 rejected and
// redrawn. Draw i takes its numbers from the stream StreamSeed(seed, i)
// alone, so it is the same for any campaign size, thread count or shard.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/model/vessel_model.h"

namespace usvtune {

using HullCovariance = Eigen::Matrix<double, HullParams::kSize, HullParams::kSize>;

// The identified hull and the covariance of its estimate, θ units
// (hull.json's "params", "std" and "correlation": Σ = D R D). A parameter
// with zero variance (one the fit held fixed) is never drawn.
struct HullDistribution {
  HullParams mean;
  HullCovariance covariance = HullCovariance::Zero();

  static HullDistribution FromStdAndCorrelation(const HullParams& mean,
                                                const std::array<double, HullParams::kSize>& std,
                                                const HullCovariance& correlation);

  // Mean positive and finite; Σ finite, symmetric, zero rows exactly where
  // the variance is zero, and positive definite on the rest (its Cholesky
  // factor exists). The message names the parameter(s) concerned.
  bool IsValid(std::string* error) const;
};

struct HullDraw {
  HullParams theta;
  long rejected = 0;  // non-physical draws redrawn for this one
};

class HullSampler {
 public:
  // Above this many rejections for a single draw the distribution is taken
  // to have (almost) no physical mass and the draw throws.
  static constexpr long kMaxRejectionsPerDraw = 10000;

  // Throws std::invalid_argument when !distribution.IsValid().
  explicit HullSampler(const HullDistribution& distribution);

  // Draw `index` of the campaign seeded by `seed`.
  HullDraw Draw(std::uint64_t seed, std::uint64_t index) const;

 private:
  HullDistribution d_;
  std::array<int, HullParams::kSize> free_{};  // θ indices with variance > 0
  int n_free_ = 0;
  Eigen::Matrix<double, HullParams::kSize, HullParams::kSize> lower_ =
      Eigen::Matrix<double, HullParams::kSize, HullParams::kSize>::Zero();  // L of the free block
};

struct HullDraws {
  std::vector<HullParams> theta;  // draws 0 … n − 1
  long rejected = 0;              // over all of them
};

// Draws 0 … n − 1. Throws std::invalid_argument when more than half of all
// the draws made were rejected (equations.md §17: the covariance is too wide
// for this model), naming the count.
HullDraws DrawHulls(const HullDistribution& distribution, std::uint64_t seed, long n);

}  // namespace usvtune
