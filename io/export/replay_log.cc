#include "io/export/replay_log.h"

#include "io/csv_table.h"
#include "io/export/export_text.h"

namespace usvtune {
namespace {

std::vector<std::array<double, 3>> Triple(const CsvTable& csv, const char* a, const char* b,
                                          const char* c) {
  const std::vector<double> x = csv.Numeric(a), y = csv.Numeric(b), z = csv.Numeric(c);
  std::vector<std::array<double, 3>> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = {x[i], y[i], z[i]};
  return out;
}

}  // namespace

ReplayLog LoadReplayLog(const std::string& path) {
  const CsvTable csv = CsvTable::ReadFile(path);
  if (csv.rows() == 0) throw CsvError(csv.source() + ": has a header but no rows to replay");
  ReplayLog log;
  log.t = csv.Numeric("t");
  for (std::size_t k = 1; k < log.t.size(); ++k)
    if (!(log.t[k] > log.t[k - 1]))
      throw CsvError(csv.source() + ":" + std::to_string(csv.line(k)) +
                     ": column \"t\": times must increase strictly");
  log.y = Triple(csv, "x_meas", "y_meas", "psi_meas");
  log.r = Triple(csv, "xd", "yd", "psid");
  const char* deriv[6] = {"xd_dot", "yd_dot", "psid_dot", "xd_ddot", "yd_ddot", "psid_ddot"};
  int found = 0;
  for (const char* d : deriv) found += csv.FindColumn(d).has_value();
  if (found != 0 && found != 6)
    throw CsvError(csv.source() +
                   ": give all six reference derivative columns (xd_dot, yd_dot, "
                   "psid_dot, xd_ddot, yd_ddot, psid_ddot) or none");
  if (found == 6) {
    log.has_derivatives = true;
    log.rd = Triple(csv, deriv[0], deriv[1], deriv[2]);
    log.rdd = Triple(csv, deriv[3], deriv[4], deriv[5]);
  }
  return log;
}

void WriteReplayHeader(std::ostream& out) { out << "t,tau_x,tau_y,tau_n,fhat_x,fhat_y,fhat_n\n"; }

void WriteReplayRow(std::ostream& out, const ReplayRow& row) {
  std::string line = ShortestText(row.t);
  for (const double v : row.tau) line += "," + ShortestText(v);
  for (const double v : row.f_hat) line += "," + ShortestText(v);
  out << line << '\n';
}

}  // namespace usvtune
