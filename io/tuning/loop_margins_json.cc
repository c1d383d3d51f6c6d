#include "io/tuning/loop_margins_json.h"

#include <cmath>

namespace usvtune {
namespace {

nlohmann::ordered_json Finite(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json LoopMarginsToJson(const LoopMargins& m) {
  return {{"closed_loop_stable", m.closed_loop_stable},
          {"gain_margin_db", Finite(m.gain_margin_db)},
          {"phase_crossover_rad_s", Finite(m.phase_crossover_rad_s)},
          {"gain_reduction_margin_db", Finite(m.gain_reduction_margin_db)},
          {"phase_margin_deg", Finite(m.phase_margin_deg)},
          {"gain_crossover_rad_s", Finite(m.gain_crossover_rad_s)},
          {"delay_margin_s", Finite(m.delay_margin_s)},
          {"ms", Finite(m.ms)},
          {"mt", Finite(m.mt)},
          {"noise_hinf", Finite(m.noise_hinf)},
          {"noise_h2", Finite(m.noise_h2)}};
}

}  // namespace usvtune
