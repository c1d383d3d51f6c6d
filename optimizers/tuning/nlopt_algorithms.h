// NLopt algorithms by name (equations.md §12): the global ones for the first phase,
// the derivative-free local ones for the polish. Names are NLopt's without
// the NLOPT_ prefix (GN_DIRECT_L, LN_BOBYQA, …).
#pragma once

#include <nlopt.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace usvtune {

struct NamedAlgorithm {
  std::string_view name;
  nlopt::algorithm algorithm;
  bool needs_local;  // G_MLSL*/AUGLAG-style: needs a local optimizer
};

std::span<const NamedAlgorithm> GlobalAlgorithms();
std::span<const NamedAlgorithm> LocalAlgorithms();

std::optional<NamedAlgorithm> FindGlobalAlgorithm(std::string_view name);
std::optional<NamedAlgorithm> FindLocalAlgorithm(std::string_view name);

// "GN_DIRECT_L, GN_CRS2_LM, …", for error messages.
std::string GlobalAlgorithmNames();
std::string LocalAlgorithmNames();

}  // namespace usvtune
