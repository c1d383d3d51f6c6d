// Reads an identification log CSV (equations.md §13 input) on top of io/csv_table.h:
// `t,tau_x,tau_y,tau_n` required, plus any of the channel columns
// x, y, psi, u, v, r (each may be read from another column name, e.g.
// x_meas), with at least all three positions or all three velocities.
// Other columns are ignored, so `usvtune simulate --out` logs read as is.
//
// Each check fails with a CsvError naming the file, the line and the column:
//
//   exp.csv:1: missing column "tau_y" (header: t,x,y,psi,tau_x,tau_n)
//   exp.csv:7: column 3 "y": "abc" is not a number       (also NaN, Inf, empty)
//   exp.csv:9: column 1 "t": 0.7 is not greater than the previous t = 0.8
//   exp.csv:12: column 1 "t": interval 0.2 s differs from the median 0.1 s by
//               more than sampling_tolerance 1 %
//   exp.csv:32: column 1 "t": 31 samples are too few …; at least 63 needed
//
// With an actuator mapping (ident.json "actuators") the actuator columns
// it names replace `tau_x,tau_y,tau_n`, and τ_k = g(u_k) is computed on
// reading (optimizers/identification/actuator_mapping.h).
//
// ψ is unwrapped on reading (a step of more than π between samples is a
// wrap), because the fit compares headings by difference.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "io/csv_table.h"
#include "optimizers/identification/actuator_mapping.h"
#include "optimizers/identification/identification_data.h"

namespace usvtune {

struct LogReadOptions {
  // Column read for each channel [x, y, ψ, u, v, r]; an empty name skips
  // the channel.
  std::array<std::string, kIdentChannels> columns = {"x", "y", "psi", "u", "v", "r"};
  // A channel whose column must exist (a column the user named); the
  // others are read when present.
  std::array<bool, kIdentChannels> required{};
  double sampling_tolerance = 0.01;  // max |Δt − median Δt| / median Δt
  // The fewest samples the fit needs at sampling period Ts (0: no check).
  std::function<std::size_t(double)> minimum_samples;
  std::string needs;  // what the minimum is for, in the message
  // Logged actuator columns mapped to τ instead of the tau_* columns.
  std::optional<ActuatorMapping> actuators;
};

IdentificationLog ReadIdentificationLog(const std::string& path, const LogReadOptions& options);
IdentificationLog ParseIdentificationLog(std::string_view text, const std::string& source,
                                         const LogReadOptions& options);

}  // namespace usvtune
