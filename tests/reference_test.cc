// Reference trajectories (equations.md §5, core/model/reference.h): the analytic ṙ and r̈
// against central finite differences of r, with the truncation and rounding
// bounds of the difference formulas, and the geometry of each path.
//
//   (r(t+h) − r(t−h)) / 2h        − ṙ = h²/6 r⃛(ξ)           + rounding ≤ 2δ/2h
//   (r(t+h) − 2r(t) + r(t−h)) / h² − r̈ = h²/12 r⁗(ξ)         + rounding ≤ 4δ/h²
// with δ the absolute rounding of one evaluation of r.
#include "core/model/reference.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace usvtune {
namespace {

using std::numbers::pi;
constexpr double kEps = std::numeric_limits<double>::epsilon();

struct Bounds {
  Eigen::Vector3d m3, m4;  // bounds on |r⃛|, |r⁗| per channel
  double magnitude;        // bound on the terms that make up r (for δ)
};

// δ = 8 ε · magnitude: each r is a sum of ≤ 3 rounded terms of that size
// (sin/cos themselves are within 1 ulp), 8 ulp is generous.
void CheckDerivatives(const Reference& ref, const Bounds& b, double t, const std::string& what) {
  const double delta = 8 * kEps * b.magnitude;
  const ReferenceSample s = ref.Evaluate(t);
  {
    const double h = 1e-3;
    const Eigen::Vector3d d1 = (ref.Evaluate(t + h).r - ref.Evaluate(t - h).r) / (2 * h);
    for (int i = 0; i < 3; ++i) {
      const double tol = h * h / 6 * b.m3[i] + 2 * delta / (2 * h);
      EXPECT_NEAR(s.rd[i], d1[i], tol) << what << " ṙ channel " << i << " t = " << t;
    }
  }
  {
    const double h = 1e-2;  // larger: the rounding term 4δ/h² dominates
    const Eigen::Vector3d d2 = (ref.Evaluate(t + h).r - 2 * s.r + ref.Evaluate(t - h).r) / (h * h);
    const Eigen::Vector3d d1v = (ref.Evaluate(t + h).rd - ref.Evaluate(t - h).rd) / (2 * h);
    for (int i = 0; i < 3; ++i) {
      const double tol2 = h * h / 12 * b.m4[i] + 4 * delta / (h * h);
      EXPECT_NEAR(s.rdd[i], d2[i], tol2) << what << " r̈ channel " << i << " t = " << t;
      // r̈ against the difference of ṙ as well (ṙ's terms are ≤ speed).
      const double tol1 = h * h / 6 * b.m4[i] + 2 * (8 * kEps * 10.0) / (2 * h);
      EXPECT_NEAR(s.rdd[i], d1v[i], tol1) << what << " r̈ vs Δṙ channel " << i << " t = " << t;
    }
  }
}

const double kTimes[] = {0.0, 0.37, 5.0, 31.4, 77.7, 150.0};

TEST(Reference, PaperDerivatives) {
  // x_d = 0.5 t, y_d = 10 cos(0.01 t), ψ_d constant: |y⃛| ≤ 10·0.01³, |y⁗| ≤ 10·0.01⁴.
  const Reference ref(ReferenceOptions{});
  const Bounds b{{0.0, 1e-5, 0.0}, {0.0, 1e-7, 0.0}, 0.5 * 160 + 10};
  for (double t : kTimes) CheckDerivatives(ref, b, t, "paper");
}

TEST(Reference, PaperValuesAndConstantHeading) {
  const Reference ref;                         // default options: paper
  const double psi_d = 10.0 * std::sin(0.01);  // equations.md §5: ≈ 0.1 rad, constant
  EXPECT_DOUBLE_EQ(Reference::kPaperHeading, psi_d);
  EXPECT_NEAR(psi_d, 0.0999983, 1e-7);
  for (double t : kTimes) {
    const ReferenceSample s = ref.Evaluate(t);
    EXPECT_DOUBLE_EQ(s.r[0], 0.5 * t);
    EXPECT_DOUBLE_EQ(s.r[1], 10.0 * std::cos(0.01 * t));
    EXPECT_EQ(s.r[2], psi_d) << "not 10 sin(0.01 t): t = " << t;
    EXPECT_EQ(s.rd[2], 0.0);
    EXPECT_EQ(s.rdd[2], 0.0);
  }
  // Starts 10 m off the zero initial state in y.
  EXPECT_DOUBLE_EQ(ref.Evaluate(0.0).r[1], 10.0);
}

ReferenceOptions Circle(double x0, double y0, double psi0, double radius, double speed,
                        bool clockwise) {
  ReferenceOptions o;
  o.type = ReferenceOptions::Type::kCircle;
  o.x0 = x0;
  o.y0 = y0;
  o.psi0 = psi0;
  o.radius = radius;
  o.speed = speed;
  o.clockwise = clockwise;
  return o;
}

const ReferenceOptions kCircles[] = {
    Circle(0.0, 0.0, 0.0, 10.0, 0.5, false),
    Circle(0.0, 0.0, 0.0, 10.0, 0.5, true),
    Circle(5.0, -2.0, 0.7, 3.0, 1.2, false),
    Circle(5.0, -2.0, 0.7, 3.0, 1.2, true),
};

TEST(Reference, CircleDerivatives) {
  for (const ReferenceOptions& o : kCircles) {
    // x, y: R(sin θ, −cos θ) with θ = ψ0 ± (V/R) t: |r⃛| = V w², |r⁗| = V w³.
    const double w = o.speed / o.radius;
    const Bounds b{{o.speed * w * w, o.speed * w * w, 0.0},
                   {o.speed * w * w * w, o.speed * w * w * w, 0.0},
                   std::abs(o.x0) + std::abs(o.y0) + 2 * o.radius + std::abs(o.psi0) + w * 160};
    for (double t : kTimes)
      CheckDerivatives(Reference(o), b, t, o.clockwise ? "circle cw" : "circle ccw");
  }
}

TEST(Reference, CircleGeometry) {
  for (const ReferenceOptions& o : kCircles) {
    const Reference ref(o);
    const double sign = o.clockwise ? -1.0 : 1.0;
    // Centre to the left of the initial heading (counter-clockwise) or to
    // the right (clockwise).
    const Eigen::Vector2d c(o.x0 - sign * o.radius * std::sin(o.psi0),
                            o.y0 + sign * o.radius * std::cos(o.psi0));
    const ReferenceSample s0 = ref.Evaluate(0.0);
    EXPECT_NEAR(s0.r[0], o.x0, 1e-12);
    EXPECT_NEAR(s0.r[1], o.y0, 1e-12);
    EXPECT_NEAR(s0.r[2], o.psi0, 1e-15);
    const double w = sign * o.speed / o.radius;
    // Rounding of O(|x0| + 2R) terms: 1e-13 absolute.
    constexpr double kTol = 1e-13;
    for (double t : kTimes) {
      const ReferenceSample s = ref.Evaluate(t);
      const Eigen::Vector2d rel = s.r.head<2>() - c;
      EXPECT_NEAR(rel.norm(), o.radius, kTol * 10) << "radius at t = " << t;
      EXPECT_NEAR(s.rd.head<2>().norm(), o.speed, kTol) << "speed at t = " << t;
      // Heading along the path, continuous and never wrapped.
      EXPECT_NEAR(s.r[2], o.psi0 + w * t, kTol * 10);
      EXPECT_NEAR(s.rd[0], o.speed * std::cos(s.r[2]), kTol);
      EXPECT_NEAR(s.rd[1], o.speed * std::sin(s.r[2]), kTol);
      EXPECT_NEAR(s.rd[2], w, 1e-15);
      // Centripetal: r̈ = −w² (r − c).
      EXPECT_NEAR(s.rdd[0], -w * w * rel[0], kTol);
      EXPECT_NEAR(s.rdd[1], -w * w * rel[1], kTol);
      EXPECT_EQ(s.rdd[2], 0.0);
    }
    // After one full turn the heading has moved by ±2π (not wrapped to 0).
    const double T_turn = 2 * pi * o.radius / o.speed;
    EXPECT_NEAR(ref.Evaluate(T_turn).r[2], o.psi0 + sign * 2 * pi, 1e-12);
    EXPECT_NEAR(ref.Evaluate(T_turn).r[0], o.x0, 1e-11);
    EXPECT_NEAR(ref.Evaluate(T_turn).r[1], o.y0, 1e-11);
    // Clockwise turns right: heading decreasing.
    EXPECT_EQ(ref.Evaluate(1.0).r[2] < o.psi0, o.clockwise);
  }
}

TEST(Reference, LineDerivativesAndGeometry) {
  ReferenceOptions o;
  o.type = ReferenceOptions::Type::kLine;
  o.x0 = 1.0;
  o.y0 = -3.0;
  o.psi0 = 2.2;
  o.speed = 0.8;
  const Reference ref(o);
  const Bounds b{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 4.0 + 0.8 * 160 + 2.2};
  for (double t : kTimes) {
    CheckDerivatives(ref, b, t, "line");
    const ReferenceSample s = ref.Evaluate(t);
    EXPECT_NEAR(s.r[0], 1.0 + 0.8 * t * std::cos(2.2), 1e-13);
    EXPECT_NEAR(s.r[1], -3.0 + 0.8 * t * std::sin(2.2), 1e-13);
    EXPECT_EQ(s.r[2], 2.2);
    EXPECT_NEAR(s.rd.head<2>().norm(), 0.8, 1e-15);
    EXPECT_EQ(s.rdd, Eigen::Vector3d::Zero());
  }
}

// ReferenceSequence (equations.md §5.3, "the carried phasor") against the
// direct evaluation: each carried rotation adds ≤ 4 ε to cos/sin (three
// roundings of the angle addition, one ulp of the rotation itself), and
// they are recomputed every 32 periods, so after ≤ 31 rotations each sample
// is within 124 ε of cos/sin, times the largest factor on them (10 m in
// y_d for paper, R = 10 m for the circle): below 128 · 10 · ε ≈ 2.8e-13.
// The recomputed periods, and any period out of order, are the direct values.
TEST(Reference, SequenceFollowsTheDirectEvaluation) {
  ReferenceOptions circle;
  circle.type = ReferenceOptions::Type::kCircle;
  circle.x0 = 2.0;
  circle.psi0 = 0.3;
  circle.radius = 10.0;
  circle.speed = 1.5;
  circle.clockwise = true;
  ReferenceOptions line;
  line.type = ReferenceOptions::Type::kLine;
  line.psi0 = 0.7;
  for (const ReferenceOptions& o : {ReferenceOptions{}, circle, line}) {
    const double Ts = 0.01;
    const Reference direct(o);
    ReferenceSequence seq(o, Ts);
    double worst = 0.0;
    for (long k = 0; k <= 20000; ++k) {
      const ReferenceSample got = seq.At(k);
      const ReferenceSample want = direct.Evaluate(static_cast<double>(k) * Ts);
      double err = 0.0;
      for (int i = 0; i < 3; ++i)
        err = std::max({err, std::abs(got.r[i] - want.r[i]), std::abs(got.rd[i] - want.rd[i]),
                        std::abs(got.rdd[i] - want.rdd[i])});
      ASSERT_LE(err, 128 * 10 * kEps) << "k = " << k;
      if (k % ReferenceSequence::kRefreshSteps == 0) {
        ASSERT_EQ(err, 0.0) << "refresh at k = " << k;
      }
      worst = std::max(worst, err);
    }
    // The phasor is used at all (not the direct path everywhere) for the
    // periodic ones, whose rotations do round.
    if (o.type != ReferenceOptions::Type::kLine) {
      EXPECT_GT(worst, 0.0);
    }
    // Out of order: the direct value.
    const ReferenceSample back = seq.At(17);
    const ReferenceSample want = direct.Evaluate(17 * Ts);
    EXPECT_EQ(back.r, want.r);
    EXPECT_EQ(back.rd, want.rd);
    EXPECT_EQ(back.rdd, want.rdd);
  }
}

}  // namespace
}  // namespace usvtune
