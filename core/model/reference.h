// Reference trajectories r(t), ṙ(t), r̈(t) for the channels x, y, ψ
// (equations.md §5): paper, circle and line with analytic derivatives, and a table
// (from a CSV) through a cubic spline.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <memory>

#include "core/model/cubic_spline.h"

namespace usvtune {

struct ReferenceSample {
  Eigen::Vector3d r, rd, rdd;  // [m, m, rad], their first and second derivatives
};

struct ReferenceOptions {
  enum class Type { kPaper, kCircle, kLine, kTable };
  Type type = Type::kPaper;
  // circle: starts at (x0, y0) with heading psi0 and turns with `radius`
  // at `speed`, counter-clockwise unless `clockwise`; the heading follows
  // the path and is continuous (never wrapped).
  // line: from (x0, y0) along `psi0` at `speed`, heading psi0.
  double x0 = 0.0, y0 = 0.0, psi0 = 0.0;  // [m, m, rad]
  double radius = 10.0;                   // [m]
  double speed = 0.5;                     // [m/s]
  bool clockwise = false;
  // table: r(t) through the tabulated (t, x_d, y_d, ψ_d); shared, since
  // every copy of a scenario (the tuner makes one per evaluation) reads the
  // same immutable table.
  std::shared_ptr<const CubicSpline3> table;
};

class Reference {
 public:
  explicit Reference(const ReferenceOptions& options = {}) : o_(options) {}

  // Every case returns a sample it filled (GCC 12 warned of a maybe
  // uninitialized one when the periodic case fell through the switch).
  ReferenceSample Evaluate(double t) const {
    switch (o_.type) {
      case ReferenceOptions::Type::kLine: {
        const double c = std::cos(o_.psi0), sn = std::sin(o_.psi0);
        return {{o_.x0 + o_.speed * t * c, o_.y0 + o_.speed * t * sn, o_.psi0},
                {o_.speed * c, o_.speed * sn, 0.0},
                Eigen::Vector3d::Zero()};
      }
      case ReferenceOptions::Type::kTable: {
        ReferenceSample s;
        o_.table->Evaluate(t, &s.r, &s.rd, &s.rdd);
        return s;
      }
      case ReferenceOptions::Type::kPaper:
      case ReferenceOptions::Type::kCircle:
        break;
    }
    const double th = Phase(t);
    return Periodic(t, th, std::cos(th), std::sin(th));
  }

  const ReferenceOptions& options() const { return o_; }

  // Whether r(t) is a function of one angle θ(t) = θ0 + ω t through its
  // cos and sin (paper, circle): what ReferenceSequence carries.
  bool periodic() const {
    return o_.type == ReferenceOptions::Type::kPaper || o_.type == ReferenceOptions::Type::kCircle;
  }
  // θ(t) of a periodic reference.
  double Phase(double t) const {
    if (o_.type == ReferenceOptions::Type::kPaper) return 0.01 * t;
    return o_.psi0 + TurnRate() * t;
  }
  // Its ω [rad/s].
  double PhaseRate() const { return o_.type == ReferenceOptions::Type::kPaper ? 0.01 : TurnRate(); }
  // A periodic reference at t, given θ = Phase(t) and c = cos θ, sn = sin θ.
  ReferenceSample Periodic(double t, double th, double c, double sn) const {
    ReferenceSample s;
    if (o_.type == ReferenceOptions::Type::kPaper) {
      // Eq. (35) as equations.md §5 reads it: x_d = 0.5 t, y_d = 10 cos(0.01 t),
      // ψ_d = 10 sin(0.01), a constant.
      s.r = {0.5 * t, 10.0 * c, kPaperHeading};
      s.rd = {0.5, -0.1 * sn, 0.0};
      s.rdd = {0.0, -0.001 * c, 0.0};
      return s;
    }
    const double sign = o_.clockwise ? -1.0 : 1.0;
    const double w = TurnRate();
    const double R = sign * o_.radius;  // signed radius
    const double c0 = std::cos(o_.psi0), s0 = std::sin(o_.psi0);
    s.r = {o_.x0 + R * (sn - s0), o_.y0 - R * (c - c0), th};
    s.rd = {o_.speed * c, o_.speed * sn, w};
    s.rdd = {-o_.speed * w * sn, o_.speed * w * c, 0.0};
    return s;
  }

  static inline const double kPaperHeading = 10.0 * std::sin(0.01);

 private:
  // The circle's signed turn rate (path heading θ = ψ0 + w t).
  double TurnRate() const { return (o_.clockwise ? -1.0 : 1.0) * o_.speed / o_.radius; }

  ReferenceOptions o_;
};

// r(t_k) at the periods t_k = k Ts of a run, k = 0, 1, 2, … in order
// (equations.md §5, "Code choice"): for a periodic reference, cos θ and
// sin θ come from a phasor carried from period to period and rotated by
// the angle step ω Ts (angle addition, ≤ 2 ε of rounding per step), and
// are recomputed exactly every kRefreshSteps periods, so they stay within
// ~1e-15 of std::cos/std::sin and a run calls sin/cos once per 32 periods
// instead of at every one. Any other k, and the other references, are
// evaluated directly. Allocates nothing; one per run.
class ReferenceSequence {
 public:
  static constexpr long kRefreshSteps = 32;

  ReferenceSequence(const ReferenceOptions& options, double Ts)
      : reference_(options), Ts_(Ts), periodic_(reference_.periodic()) {
    if (periodic_) {
      const double step = reference_.PhaseRate() * Ts;
      rot_c_ = std::cos(step);
      rot_s_ = std::sin(step);
    }
  }

  ReferenceSample At(long k) {
    const double t = static_cast<double>(k) * Ts_;
    if (!periodic_) return reference_.Evaluate(t);
    const double th = reference_.Phase(t);
    if (k == next_ && k % kRefreshSteps != 0) {
      const double c = c_ * rot_c_ - s_ * rot_s_;
      s_ = s_ * rot_c_ + c_ * rot_s_;
      c_ = c;
    } else {
      c_ = std::cos(th);
      s_ = std::sin(th);
    }
    next_ = k + 1;
    return reference_.Periodic(t, th, c_, s_);
  }

  const Reference& reference() const { return reference_; }

 private:
  Reference reference_;
  double Ts_;
  bool periodic_;
  double rot_c_ = 1.0, rot_s_ = 0.0;  // the rotation by ω Ts
  double c_ = 1.0, s_ = 0.0;          // cos θ, sin θ at period next_ − 1
  long next_ = -1;
};

}  // namespace usvtune
