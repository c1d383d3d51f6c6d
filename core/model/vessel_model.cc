#include "core/model/vessel_model.h"

namespace usvtune {

HullParams PaperHull() {
  return {21.8, 13.8, 0.78, 0.72253, 0.88965, 1.9, 1.32742, 36.47287, 0.75};
}

HullParams Cybership2Hull() {
  return {25.8, 33.8, 2.76, 0.72253, 0.88965, 1.9, 1.32742, 36.47287, 0.75};
}

std::optional<HullParams> HullPreset(std::string_view name) {
  if (name == "paper") return PaperHull();
  if (name == "cybership2") return Cybership2Hull();
  return std::nullopt;
}

}  // namespace usvtune
