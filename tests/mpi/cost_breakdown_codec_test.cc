// The exchange's codec (mpi/cost_breakdown_codec.h): every field comes back
// with the same bits, messages of any length included, and a truncated or
// overlong buffer is refused rather than read past.
#include "mpi/cost_breakdown_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

namespace usvtune {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::vector<CostBreakdown> Samples() {
  std::vector<CostBreakdown> v(3);
  v[0] = {CostStatus::kStable, "", 1.0 / 3.0, 2e-300, 4.9e-324, 0.0, 7.25, 0.0, 0.5, true};
  v[1] = {CostStatus::kUnstableRun,
          "diverged at t = 1.5 s",
          -0.0,
          1e300,
          3.0,
          1e6,
          1e6 + 3.0,
          1.5,
          1.01,
          true};
  v[2].status = CostStatus::kInvalid;
  v[2].message = std::string(1000, 'x') + "\n\xce\xbb";  // long, with a non-ASCII byte
  v[2].total = std::numeric_limits<double>::infinity();
  v[2].spectral_radius = std::numeric_limits<double>::quiet_NaN();
  return v;
}

TEST(CostBreakdownCodec, RoundTripKeepsEveryFieldsBits) {
  const std::vector<CostBreakdown> in = Samples();
  std::vector<char> bytes;
  EncodeCostBreakdowns(in, &bytes);
  std::vector<CostBreakdown> out(in.size());
  DecodeCostBreakdowns(bytes, out);
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].status, in[i].status) << i;
    EXPECT_EQ(out[i].message, in[i].message) << i;
    EXPECT_EQ(out[i].simulated, in[i].simulated) << i;
    for (auto f : {&CostBreakdown::error, &CostBreakdown::effort, &CostBreakdown::rate,
                   &CostBreakdown::penalty, &CostBreakdown::total, &CostBreakdown::t_fail,
                   &CostBreakdown::spectral_radius})
      EXPECT_TRUE(SameBits(out[i].*f, in[i].*f)) << i;
  }
}

TEST(CostBreakdownCodec, ConcatenatedBlocksDecodeInOrder) {
  // What MPI_Allgatherv hands every rank: the blocks one after another.
  const std::vector<CostBreakdown> in = Samples();
  std::vector<char> bytes;
  EncodeCostBreakdowns(std::span(in).first(1), &bytes);
  EncodeCostBreakdowns(std::span(in).subspan(1), &bytes);
  std::vector<CostBreakdown> out(in.size());
  DecodeCostBreakdowns(bytes, out);
  for (std::size_t i = 0; i < in.size(); ++i) EXPECT_EQ(out[i].message, in[i].message) << i;
}

TEST(CostBreakdownCodec, RefusesTruncatedAndOverlongBytes) {
  std::vector<char> bytes;
  EncodeCostBreakdowns(Samples(), &bytes);
  std::vector<CostBreakdown> out(3);
  for (std::size_t cut : {std::size_t{1}, std::size_t{10}, bytes.size() - 1})
    EXPECT_THROW(DecodeCostBreakdowns(std::span(bytes).first(bytes.size() - cut), out),
                 std::runtime_error)
        << cut;
  std::vector<CostBreakdown> fewer(2);
  EXPECT_THROW(DecodeCostBreakdowns(bytes, fewer), std::runtime_error);
}

}  // namespace
}  // namespace usvtune
