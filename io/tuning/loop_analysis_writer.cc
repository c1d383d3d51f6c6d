#include "io/tuning/loop_analysis_writer.h"

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string_view>

#include "io/shortest_number.h"
#include "io/tuning/loop_margins_json.h"

namespace usvtune {
namespace {

using nlohmann::ordered_json;
constexpr const char* kChannels[] = {"x", "y", "psi"};

ordered_json Finite(double x) { return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr); }

ordered_json Triple(const std::array<double, 3>& a) {
  return ordered_json::array({a[0], a[1], a[2]});
}

ordered_json ChannelJson(const ChannelAnalysis& a) {
  ordered_json j = LoopMarginsToJson(a.margins);
  j["delay_margin_samples"] = Finite(a.margins.delay_margin_s / a.loop.Ts);
  j["noise_hinf_force"] = Finite(a.margins.noise_hinf * a.m_hat);
  j["noise_h2_force"] = Finite(a.margins.noise_h2 * a.m_hat);
  j["spectral_radius"] = Finite(a.spectral_radius);
  j["kappa"] = a.loop.kappa;
  return j;
}

}  // namespace

ordered_json LoopAnalysisToJson(const std::vector<AnalyzedController>& analysed,
                                const std::string& config_path, const std::string& gains_path) {
  ordered_json doc = {
      {"config", config_path},
      {"gains", gains_path.empty() ? ordered_json(nullptr) : ordered_json(gains_path)},
      {"variants", ordered_json::array()}};
  for (const AnalyzedController& c : analysed) {
    ordered_json gains = ordered_json::object();
    if (c.variant.is_pid()) {
      gains = {{"omegac", Triple(c.gains.omegac)}, {"omegaf", Triple(c.gains.omegaf)}};
    } else {
      gains = {{"omega0", Triple(c.gains.omega0)}, {"omegac", Triple(c.gains.omegac)}};
      if (c.has_omegad) gains["omegad"] = Triple(c.gains.omegad);
    }
    ordered_json channels = ordered_json::object();
    for (int i = 0; i < 3; ++i) channels[kChannels[i]] = ChannelJson(c.channels[i]);
    doc["variants"].push_back(
        {{"observer", c.variant.name()}, {"gains", gains}, {"channels", channels}});
  }
  return doc;
}

void WriteFrequencyResponseCsv(std::ostream& out, const std::vector<AnalyzedController>& analysed) {
  out << "variant,channel,omega_rad_s,mag_L,phase_L_deg,mag_S,mag_T\n";
  char line[256];
  for (const AnalyzedController& c : analysed)
    for (int i = 0; i < 3; ++i) {
      const ChannelLoop& l = c.channels[i].loop;
      // The grid of AnalyzeChannelLoop (equations.md §16), coarser.
      const double w_hi = std::numbers::pi / l.Ts * (1.0 - 1e-9), w_lo = 1e-4 * w_hi;
      double phase = 0.0, last = 0.0;
      for (int k = 0; k < kFrequencyPoints; ++k) {
        const double w = w_lo * std::pow(w_hi / w_lo, double(k) / (kFrequencyPoints - 1));
        const std::complex<double> L = l.Gain(w);
        const double arg = std::arg(L);
        // Unwrapped, starting in (−360°, 0°] as a loop with integral action does.
        if (k == 0)
          phase = arg > 0.0 ? arg - 2.0 * std::numbers::pi : arg;
        else
          phase += std::remainder(arg - last, 2.0 * std::numbers::pi);
        last = arg;
        // The shortest round-trip form, as every other CSV (io/shortest_number.h).
        char* end = line;
        for (const double x : {w, std::abs(L), phase * 180.0 / std::numbers::pi,
                               std::abs(1.0 / (1.0 + L)), std::abs(L / (1.0 + L))}) {
          *end++ = ',';
          end = WriteShortestNumber(end, x);
        }
        out << c.variant.name() << ',' << kChannels[i] << std::string_view(line, end - line)
            << '\n';
      }
    }
}

std::string LoopAnalysisTable(const std::vector<AnalyzedController>& analysed) {
  std::ostringstream out;
  char line[320];
  std::snprintf(line, sizeof(line), "%-7s %-3s %11s %11s %11s %11s %11s %11s %11s %11s %11s %11s\n",
                "variant", "ch", "GM_dB", "GMlo_dB", "PM_deg", "DM_s", "DM_samples", "Ms", "Mt",
                "Tnu_inf*m", "Tnu_2*m", "rho");
  out << line;
  for (const AnalyzedController& c : analysed)
    for (int i = 0; i < 3; ++i) {
      const ChannelAnalysis& a = c.channels[i];
      const LoopMargins& m = a.margins;
      std::snprintf(line, sizeof(line),
                    "%-7s %-3s %11.6g %11.6g %11.6g %11.6g %11.6g %11.6g %11.6g %11.6g %11.6g "
                    "%11.6g\n",
                    c.variant.name(), kChannels[i], m.gain_margin_db, m.gain_reduction_margin_db,
                    m.phase_margin_deg, m.delay_margin_s, m.delay_margin_s / a.loop.Ts, m.ms, m.mt,
                    m.noise_hinf * a.m_hat, m.noise_h2 * a.m_hat, a.spectral_radius);
      out << line;
    }
  return out.str();
}

}  // namespace usvtune
