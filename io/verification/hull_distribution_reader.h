// Reads the identified hull and the covariance of its estimate from a
// hull.json that `usvtune identify` wrote (io/identification/hull_file.h):
// "params" θ̂, "std" D and "correlation" R, Σ = D R D (equations.md §17.1).
// A hull without covariance (std or correlation missing or null: identify
// could not estimate it) and a Σ that is not positive definite over the
// drawn parameters are ConfigErrors naming the file and the field.
#pragma once

#include <string>

#include "analysis/hull_draws.h"

namespace usvtune {

// Throws ConfigError.
HullDistribution LoadHullDistributionFile(const std::string& path);
HullDistribution ReadHullDistributionText(std::string_view text, const std::string& source);

}  // namespace usvtune
