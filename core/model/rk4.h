// Classic fourth-order Runge–Kutta step (docs/equations.md (9.1)).
#pragma once

namespace usvtune {

// One RK4 step of ẋ = f(t, x) from (t, x) over h. `f` is any callable
// (t, x) -> ẋ; it is inlined, so the step allocates nothing for fixed-size x.
template <typename State, typename Scalar, typename Deriv>
State Rk4Step(const Deriv& f, Scalar t, const State& x, Scalar h) {
  const Scalar half = h / Scalar(2);
  const State k1 = f(t, x);
  const State k2 = f(t + half, State(x + half * k1));
  const State k3 = f(t + half, State(x + half * k2));
  const State k4 = f(t + h, State(x + h * k3));
  return x + (h / Scalar(6)) * (k1 + Scalar(2) * k2 + Scalar(2) * k3 + k4);
}

}  // namespace usvtune
