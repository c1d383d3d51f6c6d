// Shared helpers for the core tests: comparisons that print both sides,
// an extended-precision characteristic polynomial, and a single-channel
// driver for the running observer (core/estimation/eso.h).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/estimation/eso.h"
#include "core/estimation/eso_design.h"

namespace usvtune::testing {

// |actual − expected| ≤ rel_tol · scale, scale = |expected| unless given.
// Prints both sides, the difference and the tolerance on failure.
inline ::testing::AssertionResult RelNear(long double actual, long double expected,
                                          long double rel_tol, long double scale = -1.0L) {
  const long double s = scale >= 0 ? scale : std::fabs(expected);
  const long double diff = std::fabs(actual - expected);
  if (std::isfinite(static_cast<double>(actual)) && diff <= rel_tol * s)
    return ::testing::AssertionSuccess();
  std::ostringstream m;
  m.precision(19);
  m << "actual " << actual << " vs expected " << expected << ": |diff| = " << diff << " > "
    << rel_tol << " * scale " << s << " (relative " << (s > 0 ? diff / s : diff) << ")";
  return ::testing::AssertionFailure() << m.str();
}

// "1.234e-05": for RecordProperty and printed measurements.
inline std::string Sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", x);
  return buf;
}

// Coefficients c[0..n] of det(sI − M) = Σ c_k s^k (c[n] = 1), by the
// Faddeev–LeVerrier recursion in long double:
//   M_0 = 0, c_n = 1;  M_k = M M_{k−1} + c_{n−k+1} I,  c_{n−k} = −tr(M M_k)/k.
// Independent of the eigen-decomposition, so it tests the polynomial the
// design claims without the ε^{1/n} scatter of a repeated eigenvalue.
inline std::vector<long double> CharPoly(const MatX<long double>& m) {
  const int n = static_cast<int>(m.rows());
  std::vector<long double> c(n + 1, 0.0L);
  c[n] = 1.0L;
  MatX<long double> mk = MatX<long double>::Zero(n, n);
  const MatX<long double> id = MatX<long double>::Identity(n, n);
  for (int k = 1; k <= n; ++k) {
    mk = m * mk + c[n - k + 1] * id;
    c[n - k] = -(m * mk).trace() / static_cast<long double>(k);
  }
  return c;
}

// Coefficients of (s − root)^n: c_k = C(n, k) (−root)^{n−k}.
inline std::vector<long double> RepeatedRootPoly(int n, long double root) {
  std::vector<long double> c(n + 1);
  long double binom = 1.0L;  // C(n, k)
  for (int k = 0; k <= n; ++k) {
    c[k] = binom * std::pow(-root, static_cast<long double>(n - k));
    binom = binom * (n - k) / (k + 1);
  }
  return c;
}

inline long double Binomial(int n, int k) {
  long double b = 1.0L;
  for (int i = 0; i < k; ++i) b = b * (n - i) / (i + 1);
  return b;
}

template <typename S>
MatX<long double> ToLongDouble(const MatX<S>& m) {
  return m.template cast<long double>();
}

// One observer channel run through the core's EsoBank<N> (channel 0; the
// other two channels see zeros). y_k are the samples of the measured
// position, u_k the held virtual inputs. For the N-variants the driver
// integrates y itself with `integrator`:
//   kTrapezoid (equations.md §8): y_I,0 = 0, y_I,k = y_I,k−1 + Ts (y_k + y_k−1)/2
//   kLeftRiemann (a deliberately wrong "staircase"): y_I,k = y_I,k−1 + Ts y_k−1
enum class Integrator { kTrapezoid, kLeftRiemann };

struct ObserverTrace {
  std::vector<double> p, v, f;  // ẑ_k used by U_k (after the correction)
};

template <int N>
ObserverTrace RunBank(const DiscreteEso<double>& d, int ip, double Ts, const std::vector<double>& y,
                      const std::vector<double>& u, Integrator integrator) {
  const std::array<DiscreteEso<double>, 3> designs{d, d, d};
  EsoBank<N> bank(designs, ip);
  const bool integral = ip == 1;
  ObserverTrace out;
  const std::size_t K = y.size();
  out.p.resize(K);
  out.v.resize(K);
  out.f.resize(K);
  double y_int = 0.0;
  for (std::size_t k = 0; k < K; ++k) {
    if (integral && k > 0) {
      y_int += integrator == Integrator::kTrapezoid ? 0.5 * Ts * (y[k] + y[k - 1]) : Ts * y[k - 1];
    }
    const Eigen::Vector3d y_obs(integral ? y_int : y[k], 0.0, 0.0);
    if (k == 0) {
      bank.Reset(Eigen::Vector3d(y[0], 0.0, 0.0));
    } else if (bank.is_current()) {
      bank.Correct(y_obs);
    }
    out.p[k] = bank.position(0);
    out.v[k] = bank.velocity(0);
    out.f[k] = bank.disturbance(0);
    bank.Advance(Eigen::Vector3d(u[k], 0.0, 0.0), y_obs);
  }
  return out;
}

// Dispatches on the state count n = rows of the design (3 … kMaxObserverStates).
inline ObserverTrace RunObserverChannel(const DiscreteEso<double>& d, int ip, double Ts,
                                        const std::vector<double>& y, const std::vector<double>& u,
                                        Integrator integrator = Integrator::kTrapezoid) {
  const int n = static_cast<int>(d.Ad.rows());
  ObserverTrace out;
  [&]<int... Ns>(std::integer_sequence<int, Ns...>) {
    ((n == Ns + 3 ? (out = RunBank<Ns + 3>(d, ip, Ts, y, u, integrator), true) : false) || ...);
  }
  (std::make_integer_sequence<int, kMaxObserverStates - 2>{});
  EXPECT_EQ(out.p.size(), y.size()) << "no EsoBank instantiation for n = " << n;
  return out;
}

}  // namespace usvtune::testing
