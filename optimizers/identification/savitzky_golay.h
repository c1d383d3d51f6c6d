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

}  // namespace usvtune
