#include "io/identification/identification_log_reader.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "io/json_reader.h"

namespace usvtune {
namespace {

std::string Show(double x) { return JsonReader::ShowNumber(x); }

IdentificationLog FromTable(const CsvTable& table, const LogReadOptions& o) {
  const std::string& src = table.source();
  IdentificationLog log;
  log.name = src;
  const std::size_t t_col = table.RequireColumn("t");
  const std::string t_where = "column " + std::to_string(t_col + 1) + " \"t\": ";
  log.t = table.Numeric("t");
  // τ columns, or the actuator columns of the mapping (each throws naming
  // the missing column or the bad cell).
  std::vector<double> tx, ty, tn;
  std::vector<std::vector<double>> act;
  if (o.actuators)
    for (const std::string& name : o.actuators->columns) act.push_back(table.Numeric(name));
  else
    tx = table.Numeric("tau_x"), ty = table.Numeric("tau_y"), tn = table.Numeric("tau_n");
  std::array<std::vector<double>, kIdentChannels> ch;
  for (int c = 0; c < kIdentChannels; ++c) {
    const std::string& name = o.columns[c];
    if (name.empty()) continue;
    if (o.required[c] || table.FindColumn(name)) {
      ch[c] = table.Numeric(name);  // throws naming the missing column or bad cell
      log.measured[c] = true;
    }
  }
  const auto header_fail = [&](const std::string& what) -> void {
    throw CsvError(src + ":" + std::to_string(table.header_line()) + ": " + what);
  };
  if (!log.has_positions() && !log.has_velocities()) {
    std::string missing;
    for (int c = 0; c < kIdentChannels; ++c)
      if (!log.measured[c] && !o.columns[c].empty())
        missing += (missing.empty() ? "\"" : ", \"") + o.columns[c] + "\"";
    header_fail(
        "needs all three position columns (x, y, psi) or all three velocity columns "
        "(u, v, r); missing " +
        (missing.empty() ? std::string("(skipped)") : missing));
  }
  const std::size_t n = log.t.size();
  if (n < 3) header_fail(std::to_string(n) + " data rows; at least 3 are needed");
  // Strictly increasing, then regular within the tolerance.
  for (std::size_t k = 1; k < n; ++k)
    if (!(log.t[k] > log.t[k - 1]))
      throw CsvError(src + ":" + std::to_string(table.line(k)) + ": " + t_where + Show(log.t[k]) +
                     " is not greater than the previous t = " + Show(log.t[k - 1]) +
                     " (t must be strictly increasing)");
  std::vector<double> dt(n - 1);
  for (std::size_t k = 1; k < n; ++k) dt[k - 1] = log.t[k] - log.t[k - 1];
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (std::size_t k = 1; k < n; ++k)
    if (std::abs(dt[k - 1] - median) > o.sampling_tolerance * median)
      throw CsvError(src + ":" + std::to_string(table.line(k)) + ": " + t_where + "interval " +
                     Show(dt[k - 1]) + " s (from t = " + Show(log.t[k - 1]) +
                     ") differs from the median interval " + Show(median) +
                     " s by more than sampling_tolerance " + Show(100 * o.sampling_tolerance) +
                     " % (irregular sampling)");
  if (o.minimum_samples) {
    const std::size_t need = o.minimum_samples(median);
    if (n < need)
      throw CsvError(src + ":" + std::to_string(table.line(n - 1)) + ": " + t_where + "only " +
                     std::to_string(n) + " samples (Ts = " + Show(median) + " s); " + o.needs +
                     " needs at least " + std::to_string(need));
  }
  log.tau_b.resize(n);
  log.z.assign(n, Vec6d::Zero());
  std::vector<double> row(act.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (o.actuators) {
      for (std::size_t i = 0; i < act.size(); ++i) row[i] = act[i][k];
      log.tau_b[k] = o.actuators->Tau(row);
    } else {
      log.tau_b[k] = Eigen::Vector3d(tx[k], ty[k], tn[k]);
    }
    for (int c = 0; c < kIdentChannels; ++c)
      if (log.measured[c]) log.z[k][c] = ch[c][k];
  }
  if (log.measured[2]) {
    constexpr double kTwoPi = 2 * std::numbers::pi;
    double offset = 0.0;
    for (std::size_t k = 1; k < n; ++k) {
      const double raw_step = ch[2][k] - ch[2][k - 1];
      offset -= kTwoPi * std::round(raw_step / kTwoPi);
      log.z[k][2] = ch[2][k] + offset;
    }
  }
  return log;
}

}  // namespace

IdentificationLog ReadIdentificationLog(const std::string& path, const LogReadOptions& options) {
  return FromTable(CsvTable::ReadFile(path), options);
}

IdentificationLog ParseIdentificationLog(std::string_view text, const std::string& source,
                                         const LogReadOptions& options) {
  return FromTable(CsvTable::Parse(text, source), options);
}

}  // namespace usvtune
