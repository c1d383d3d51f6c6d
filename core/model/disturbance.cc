#include "core/model/disturbance.h"

#include <cmath>
#include <type_traits>

namespace usvtune {

DisturbanceSum::DisturbanceSum(const std::vector<DisturbanceTerm>& terms) {
  for (const DisturbanceTerm& term : terms) {
    std::visit(
        [this](const auto& d) {
          using T = std::decay_t<decltype(d)>;
          if constexpr (std::is_same_v<T, BiasDisturbance>) {
            poly_d0_ += d.value;
          } else if constexpr (std::is_same_v<T, PolynomialDisturbance>) {
            poly_d0_ += d.d0;
            poly_d1_ += d.d1;
            poly_d2_ += d.d2;
          } else if constexpr (std::is_same_v<T, SinusoidDisturbance>) {
            for (int i = 0; i < 3; ++i) {
              if (d.amplitude[i] == 0.0) continue;
              SineGroup* group = nullptr;
              for (SineGroup& g : sines_)
                if (g.omega == d.omega[i]) group = &g;
              if (group == nullptr) {
                sines_.push_back({d.omega[i], Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
                group = &sines_.back();
              }
              group->sin_coeff[i] += d.amplitude[i] * std::cos(d.phase[i]);
              group->cos_coeff[i] += d.amplitude[i] * std::sin(d.phase[i]);
            }
          } else if constexpr (std::is_same_v<T, WindOptions>) {
            winds_.push_back(d);
          } else {
            static_assert(std::is_same_v<T, WaveOptions>);
            waves_.emplace_back(d);
          }
        },
        term);
  }
}

}  // namespace usvtune
