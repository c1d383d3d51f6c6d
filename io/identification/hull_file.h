// hull.json, the output of `usvtune identify`: θ with its std and 95 %
// interval, the correlation matrix, the noise std, NRMSE figures, the Ceres
// run and the warnings. Its "params" object has exactly the form of a
// config's vessel.params, so a scenario takes it through
// vessel.params_file (io/config_reader.h), or by copying it.
//
//   {"params": {"m11": 25.8, …}, "std": {…}, "ci95": {"m11": [lo, hi], …},
//    "flags": {…}, "fixed": [names], "initial": {…},
//    "correlation": {"names": […], "matrix": [[…]]},
//    "bias": {"value": [3], "std": [3]} (when identified),
//    "actuators": {"lever_arm": {"value", "initial", "std", "ci95", "flag"},
//                  "thrust_curve.k1": {…}} (when identified),
//    "noise_std": {"x": {"value": σ, "estimated": bool, "discretization": δ}, …},
//    "nrmse": {"estimation": {…}, "validation": {…}},
//    "samples": {"estimation": n, "validation": n},
//    "solver": {status, termination, message, iterations, fits, time_s, …},
//    "warnings": […], "logs": […], "config": {resolved ident config}}
//
// NaN (no covariance, unused channel, no hold-out) is written as null.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/model/vessel_model.h"
#include "optimizers/identification/solver/hull_identifier.h"

namespace usvtune {

nlohmann::ordered_json HullResultJson(const HullIdentificationResult& result,
                                      const std::vector<std::string>& logs,
                                      const nlohmann::ordered_json& config);

}  // namespace usvtune
