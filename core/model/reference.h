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

  ReferenceSample Evaluate(double t) const {
    ReferenceSample s;
    switch (o_.type) {
      case ReferenceOptions::Type::kPaper: {
        // Eq. (35) as equations.md §5 reads it: x_d = 0.5 t, y_d = 10 cos(0.01 t),
        // ψ_d = 10 sin(0.01), a constant.
        const double c = std::cos(0.01 * t), sn = std::sin(0.01 * t);
        s.r = {0.5 * t, 10.0 * c, kPaperHeading};
        s.rd = {0.5, -0.1 * sn, 0.0};
        s.rdd = {0.0, -0.001 * c, 0.0};
        break;
      }
      case ReferenceOptions::Type::kCircle: {
        const double sign = o_.clockwise ? -1.0 : 1.0;
        const double w = sign * o_.speed / o_.radius;  // signed turn rate
        const double th = o_.psi0 + w * t;             // path heading
        const double R = sign * o_.radius;             // signed radius
        const double c = std::cos(th), sn = std::sin(th);
        const double c0 = std::cos(o_.psi0), s0 = std::sin(o_.psi0);
        s.r = {o_.x0 + R * (sn - s0), o_.y0 - R * (c - c0), th};
        s.rd = {o_.speed * c, o_.speed * sn, w};
        s.rdd = {-o_.speed * w * sn, o_.speed * w * c, 0.0};
        break;
      }
      case ReferenceOptions::Type::kLine: {
        const double c = std::cos(o_.psi0), sn = std::sin(o_.psi0);
        s.r = {o_.x0 + o_.speed * t * c, o_.y0 + o_.speed * t * sn, o_.psi0};
        s.rd = {o_.speed * c, o_.speed * sn, 0.0};
        s.rdd = Eigen::Vector3d::Zero();
        break;
      }
      case ReferenceOptions::Type::kTable:
        o_.table->Evaluate(t, &s.r, &s.rd, &s.rdd);
        break;
    }
    return s;
  }

  const ReferenceOptions& options() const { return o_; }

  static inline const double kPaperHeading = 10.0 * std::sin(0.01);

 private:
  ReferenceOptions o_;
};

}  // namespace usvtune
