#include "io/run_log_writer.h"

#include <string>

#include "io/shortest_number.h"

namespace usvtune {

RunLogRow ToRunLogRow(const StepSample& s) {
  return {s.t,        s.x[0],     s.x[1],     s.x[2],     s.x[3],     s.x[4],
          s.x[5],     s.ref.r[0], s.ref.r[1], s.ref.r[2], s.tau_b[0], s.tau_b[1],
          s.tau_b[2], s.tau_w[0], s.tau_w[1], s.tau_w[2], s.f_hat[0], s.f_hat[1],
          s.f_hat[2], s.y[0],     s.y[1],     s.y[2]};
}

void WriteRunLogHeader(std::ostream& out) {
  std::string line;
  for (std::size_t i = 0; i < kRunLogHeader.size(); ++i) {
    if (i) line += ',';
    line += kRunLogHeader[i];
  }
  out << line << '\n';
}

std::size_t FormatRunLogRow(const RunLogRow& row, char (&buf)[kRunLogRowChars]) {
  char* p = buf;
  for (int i = 0; i < kRunLogColumns; ++i) {
    if (i) *p++ = ',';
    p = WriteShortestNumber(p, row[i]);
  }
  *p++ = '\n';
  return static_cast<std::size_t>(p - buf);
}

}  // namespace usvtune
