// Every observer variant in both observer forms, for tests parameterised
// over the whole family: the list, its gtest printer, and the test-name
// suffix ("HESO_current", "NLESO_predictive", …).
#pragma once

#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <vector>

#include "core/estimation/eso_design.h"

namespace usvtune::testing {

struct VariantForm {
  ObserverKind kind;
  ObserverForm form;
};

inline std::string VariantFormName(const VariantForm& c) {
  return std::string(ObserverName(c.kind)) +
         (c.form == ObserverForm::kCurrent ? "_current" : "_predictive");
}

inline void PrintTo(const VariantForm& c, std::ostream* os) { *os << VariantFormName(c); }

// For INSTANTIATE_TEST_SUITE_P's name generator.
inline std::string VariantFormTestName(const ::testing::TestParamInfo<VariantForm>& info) {
  return VariantFormName(info.param);
}

inline std::vector<VariantForm> AllVariantForms() {
  std::vector<VariantForm> out;
  for (ObserverKind k : {ObserverKind::kLeso, ObserverKind::kGeso, ObserverKind::kHeso,
                         ObserverKind::kNleso, ObserverKind::kNgeso, ObserverKind::kNheso})
    for (ObserverForm f : {ObserverForm::kCurrent, ObserverForm::kPredictive})
      out.push_back({k, f});
  return out;
}

}  // namespace usvtune::testing
