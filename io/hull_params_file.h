// The "params" of a hull.json written by `usvtune identify`
// (io/identification/hull_file.h): the nine coefficients m11 … Nrr, each
// > 0, no other key in "params" (the file's other keys are the
// identification's report). One reader for a config's vessel.params_file
// (io/config_reader.h) and `usvtune export --hull`.
#pragma once

#include <string>

#include "core/model/vessel_model.h"

namespace usvtune {

// With `defaults`, an absent coefficient keeps its default (a params_file
// over the config's preset); without, each must be present. Throws
// ConfigError naming the file and the JSON path.
HullParams ReadHullParamsFile(const std::string& path, const HullParams* defaults = nullptr);

}  // namespace usvtune
