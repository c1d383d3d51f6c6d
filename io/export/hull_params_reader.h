// The "params" of a hull.json written by `usvtune identify`
// (io/identification/hull_file.h) for `usvtune export --hull`: the nine
// coefficients m11 … Nrr, strictly (each present, > 0, no other key in
// "params"; the file's other keys are the identification's report).
#pragma once

#include <string>

#include "core/model/vessel_model.h"

namespace usvtune {

// Throws ConfigError naming the file and the JSON path.
HullParams LoadHullParams(const std::string& path);

}  // namespace usvtune
