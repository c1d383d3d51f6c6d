// The CSV files of `usvtune replay` (docs/cli_reference.md, "replay"):
//
// Input, one row per controller period, columns by name (others ignored):
//   t                          [s], strictly increasing
//   x_meas, y_meas, psi_meas   the measured pose y_k fed to the observer
//   xd, yd, psid               the reference r_k
//   optionally all six of xd_dot, yd_dot, psid_dot, xd_ddot, yd_ddot,
//   psid_ddot: ṙ_k, r̈_k. Without them, ṙ and r̈ come from the scenario's
//   reference at t (a `usvtune simulate --out` log has these columns
//   except the derivatives, so it replays on its own config).
//
// Output: t, tau_x, tau_y, tau_n, fhat_x, fhat_y, fhat_n (τ in the body
// frame [N, N, N m], f̂ in channel units [m/s², m/s², rad/s²]), numbers in
// shortest round-trip text.
#pragma once

#include <array>
#include <ostream>
#include <string>
#include <vector>

namespace usvtune {

struct ReplayLog {
  std::vector<double> t;
  std::vector<std::array<double, 3>> y, r;
  bool has_derivatives = false;
  std::vector<std::array<double, 3>> rd, rdd;  // empty without the columns
};

// Throws CsvError naming the file, the line and the column.
ReplayLog LoadReplayLog(const std::string& path);

struct ReplayRow {
  double t;
  std::array<double, 3> tau, f_hat;
};

void WriteReplayHeader(std::ostream& out);
void WriteReplayRow(std::ostream& out, const ReplayRow& row);

}  // namespace usvtune
