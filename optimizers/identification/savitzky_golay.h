// Savitzky–Golay smoothing and differentiation of a regularly sampled
// signal: at each sample, the least-squares polynomial of degree `order`
// through the 2m+1 samples of a window, evaluated (or differentiated) at
// that sample (Savitzky & Golay 1964). Near the ends the window stops at
// the first/last 2m+1 samples and the polynomial is evaluated off-centre,
// so every sample gets a value and no edge is padded.
#pragma once

#include <vector>

namespace usvtune {

// The `derivative`-th time derivative (0, 1 or 2) of the smoothed signal,
// for samples `dt` seconds apart. Throws std::invalid_argument when the
// signal is shorter than the window or order ≥ 2m+1.
std::vector<double> SavitzkyGolay(const std::vector<double>& y, double dt, int half_window,
                                  int order, int derivative);

// The weights c_j, j = −m … m, of the centred filter for dt = 1: the
// filtered value at sample k is Σ c_j y_{k+j} / dt^derivative. White noise
// of std σ on y leaves σ ‖c‖ / dt^derivative on it (equations.md §13.2).
std::vector<double> SavitzkyGolayCentreWeights(int half_window, int order, int derivative);

// The std σ̂ of white noise on y from its third differences: for white
// noise, Δ³y has variance 20 σ² (the binomial weights 1, −3, 3, −1), and
// a smooth signal adds only ~y‴ dt³. The median absolute value (× 1.4826,
// the normal consistency factor) ignores the few differences that
// straddle a kink of the signal (a switching input). 0 for fewer than 4
// samples.
double DifferenceNoiseStd(const std::vector<double>& y);

// The half window m of the `derivative`-th derivative D_m of y whose white
// noise is small against its signal (equations.md §13.2): the first of
// m_0 = m_min, m_{k+1} = max(m_k + 1, round(1.5 m_k)), …, m_max with
//
//   V(m) = σ̂² ‖c_m‖² / dt^(2d)  ≤  ρ · (var D_m − V(m)),
//
// var over the interior samples (m_max from either end), σ̂ =
// DifferenceNoiseStd(y), ρ = `noise_ratio`; m_max when none is. In a
// regression on D_m, its noise V against the signal's variance is the
// relative attenuation of the coefficient (errors in variables), so ρ
// bounds that bias. Requires 1 ≤ m_min ≤ m_max, order < 2 m_min + 1 and
// y.size() ≥ 2 m_max + 1.
struct SavitzkyGolayWindow {
  int half_window = 0;
  double noise_std = 0.0;    // σ̂ of y (DifferenceNoiseStd)
  double noise_ratio = 0.0;  // V / (var D − V) at the chosen window (inf: no signal)
};
SavitzkyGolayWindow ChooseSavitzkyGolayWindow(const std::vector<double>& y, double dt, int order,
                                              int derivative, int m_min, int m_max,
                                              double noise_ratio);

}  // namespace usvtune
