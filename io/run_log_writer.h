// The `simulate --out` CSV: one row per StepSample, the logged row of
// equations.md §9.3 (η(t_k), ν(t_k), the reference at t_k, τ_k, τ_w(t_k) and
// the estimates ẑ_k), with the columns
//
//   t,x,y,psi,u,v,r,xd,yd,psid,tau_x,tau_y,tau_n,tauw_x,tauw_y,tauw_n,fhat_x,fhat_y,fhat_n,
//   x_meas,y_meas,psi_meas
//
// η earth frame [m, m, rad], ν body frame [m/s, m/s, rad/s], τ and τ_w body
// frame [N, N, N m], f̂ earth-frame channel units [m/s², m/s², rad/s²].
// The last three are the measured pose y_k = η(t_k) + N_k (equations.md §4), what a
// sensor would have logged: an identification experiment reads them.
// Each number is the shortest decimal that reads back to the same double
// (io/shortest_number.h).
#pragma once

#include <array>
#include <cstddef>
#include <ostream>
#include <string_view>
#include <vector>

#include "core/sim/simulator.h"
#include "io/shortest_number.h"

namespace usvtune {

inline constexpr int kRunLogColumns = 22;
inline constexpr std::array<std::string_view, kRunLogColumns> kRunLogHeader = {
    "t",      "x",      "y",      "psi",    "u",      "v",       "r",      "xd",
    "yd",     "psid",   "tau_x",  "tau_y",  "tau_n",  "tauw_x",  "tauw_y", "tauw_n",
    "fhat_x", "fhat_y", "fhat_n", "x_meas", "y_meas", "psi_meas"};

using RunLogRow = std::array<double, kRunLogColumns>;

RunLogRow ToRunLogRow(const StepSample& s);

// A Simulator sink that keeps every row in memory, for callers that want
// the log as values (tests, bindings). It asks for τ_w
// (kWantsDisturbance), which the simulator otherwise skips.
class RunLogRecorder {
 public:
  static constexpr bool kWantsDisturbance = true;

  // Reserves room for a run of K periods (K + 1 rows), so that recording
  // does not reallocate inside the step loop.
  explicit RunLogRecorder(long periods) { rows_.reserve(static_cast<std::size_t>(periods) + 1); }

  void operator()(const StepSample& s) { rows_.push_back(ToRunLogRow(s)); }

  const std::vector<RunLogRow>& rows() const { return rows_; }

 private:
  std::vector<RunLogRow> rows_;
};

// The header line, "t,x,…,psi_meas\n".
void WriteRunLogHeader(std::ostream& out);

// Room for one formatted row: 22 numbers of at most 24 characters
// ("-1.2345678901234567e-308"), their commas and the newline, and the
// scratch room the last number's conversion writes past its text.
inline constexpr std::size_t kRunLogRowChars =
    kRunLogColumns * (kShortestNumberChars + 1) + kShortestNumberRoom;

// Formats `row` as one CSV line ending in '\n' into `buf`; returns its
// length. No allocation, no locale (std::to_chars).
std::size_t FormatRunLogRow(const RunLogRow& row, char (&buf)[kRunLogRowChars]);

// A Simulator sink that writes each row to `out` as it is produced, so a
// long run's log never sits in memory. The row is formatted into a member buffer and handed to the
// stream's buffer: the step loop allocates nothing. Write the header first.
class RunLogStreamSink {
 public:
  static constexpr bool kWantsDisturbance = true;

  explicit RunLogStreamSink(std::ostream& out) : out_(&out) {}

  void operator()(const StepSample& s) {
    out_->write(line_, static_cast<std::streamsize>(FormatRunLogRow(ToRunLogRow(s), line_)));
    ++rows_;
  }

  long rows() const { return rows_; }

 private:
  std::ostream* out_;
  long rows_ = 0;
  char line_[kRunLogRowChars];
};

}  // namespace usvtune
