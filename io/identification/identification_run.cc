#include "io/identification/identification_run.h"

#include <cmath>
#include <sstream>

#include "core/text/number_text.h"

namespace usvtune {
namespace {

// A table cell: `digits` significant digits, "-" where there is no value
// (no covariance, no hold-out).
std::string Cell(double x, int digits = 6) { return std::isfinite(x) ? Num(x, digits) : "-"; }

std::string Pad(const std::string& s, std::size_t w) {
  return s.size() >= w ? s + " " : s + std::string(w - s.size(), ' ');
}

}  // namespace

std::string IdentificationTable(const HullIdentificationResult& r,
                                const std::vector<IdentificationLog>& logs) {
  std::ostringstream o;
  long samples = 0;
  for (const IdentificationLog& l : logs) samples += static_cast<long>(l.size());
  o << "identify: " << logs.size() << (logs.size() == 1 ? " log, " : " logs, ") << samples
    << " samples (" << r.samples_estimation << " estimation, " << r.samples_validation
    << " validation), " << r.summary.segments << " segments\n\n";
  o << Pad("parameter", 11) << Pad("estimate", 13) << Pad("std", 12) << Pad("95% interval", 27)
    << "flag\n";
  for (int i = 0; i < HullParams::kSize; ++i) {
    o << Pad(std::string(HullParams::kNames[i]), 11) << Pad(Cell(r.theta[i]), 13)
      << Pad(Cell(r.std_dev[i], 3), 12)
      << Pad("[" + Cell(r.lower95[i]) + ", " + Cell(r.upper95[i]) + "]", 27) << r.flag[i] << "\n";
  }
  if (r.has_bias) {
    const char* dof[3] = {"bias_x", "bias_y", "bias_n"};
    for (int i = 0; i < 3; ++i)
      o << Pad(dof[i], 11) << Pad(Cell(r.bias[i]), 13) << Pad(Cell(r.bias_std[i], 3), 12)
        << Pad("[" + Cell(r.bias[i] - 1.959963984540054 * r.bias_std[i]) + ", " +
                   Cell(r.bias[i] + 1.959963984540054 * r.bias_std[i]) + "]",
               27)
        << "\n";
  }
  for (const GainEstimate& g : r.gain_estimates)
    o << Pad(g.name, 11) << Pad(Cell(g.value), 13) << Pad(Cell(g.std_dev, 3), 12)
      << Pad("[" + Cell(g.lower95) + ", " + Cell(g.upper95) + "]", 27) << g.flag << "\n";
  if (r.exact_fit)
    o << "\nexact fit: no measurable noise; std reflect the model/integration error (see "
         "warnings)\n";
  o << "\n" << Pad("channel", 11) << Pad("noise std", 14) << Pad("NRMSE est", 12) << "NRMSE val\n";
  for (int c = 0; c < kIdentChannels; ++c) {
    if (!r.used[c]) continue;
    o << Pad(std::string(kIdentChannelNames[c]), 11)
      << Pad(Cell(r.noise_std[c], 3) + (r.noise_estimated[c] ? " (est)" : ""), 14)
      << Pad(Cell(r.nrmse_estimation[c], 3), 12) << Cell(r.nrmse_validation[c], 3) << "\n";
  }
  o << "\nceres: " << r.summary.BriefReport() << "\n";
  if (!r.warnings.empty()) {
    o << "warnings:\n";
    for (const std::string& w : r.warnings) o << "  - " << w << "\n";
  }
  return o.str();
}

std::vector<IdentificationLog> ReadIdentificationLogs(const std::vector<std::string>& paths,
                                                      const IdentConfig& config) {
  std::vector<IdentificationLog> logs;
  for (const std::string& path : paths) logs.push_back(ReadIdentificationLog(path, config.log));
  return logs;
}

}  // namespace usvtune
