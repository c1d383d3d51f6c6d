#include "optimizers/tuning/nlopt_algorithms.h"

#include <array>

namespace usvtune {
namespace {

// Only derivative-free algorithms: the cost is a simulation.
constexpr std::array<NamedAlgorithm, 14> kGlobal = {{
    {"GN_DIRECT", nlopt::GN_DIRECT, false},
    {"GN_DIRECT_L", nlopt::GN_DIRECT_L, false},
    {"GN_DIRECT_L_RAND", nlopt::GN_DIRECT_L_RAND, false},
    {"GN_DIRECT_NOSCAL", nlopt::GN_DIRECT_NOSCAL, false},
    {"GN_DIRECT_L_NOSCAL", nlopt::GN_DIRECT_L_NOSCAL, false},
    {"GN_ORIG_DIRECT", nlopt::GN_ORIG_DIRECT, false},
    {"GN_ORIG_DIRECT_L", nlopt::GN_ORIG_DIRECT_L, false},
    {"GN_CRS2_LM", nlopt::GN_CRS2_LM, false},
    {"GN_ISRES", nlopt::GN_ISRES, false},
    {"GN_ESCH", nlopt::GN_ESCH, false},
    {"GN_AGS", nlopt::GN_AGS, false},
    {"GN_MLSL", nlopt::GN_MLSL, true},
    {"GN_MLSL_LDS", nlopt::GN_MLSL_LDS, true},
    {"G_MLSL_LDS", nlopt::G_MLSL_LDS, true},
}};

constexpr std::array<NamedAlgorithm, 6> kLocal = {{
    {"LN_BOBYQA", nlopt::LN_BOBYQA, false},
    {"LN_SBPLX", nlopt::LN_SBPLX, false},
    {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD, false},
    {"LN_COBYLA", nlopt::LN_COBYLA, false},
    {"LN_NEWUOA_BOUND", nlopt::LN_NEWUOA_BOUND, false},
    {"LN_PRAXIS", nlopt::LN_PRAXIS, false},
}};

std::optional<NamedAlgorithm> Find(std::span<const NamedAlgorithm> list, std::string_view name) {
  for (const NamedAlgorithm& a : list)
    if (a.name == name) return a;
  return std::nullopt;
}

std::string Join(std::span<const NamedAlgorithm> list) {
  std::string s;
  for (const NamedAlgorithm& a : list) s += (s.empty() ? "" : ", ") + std::string(a.name);
  return s;
}

}  // namespace

std::span<const NamedAlgorithm> GlobalAlgorithms() { return kGlobal; }
std::span<const NamedAlgorithm> LocalAlgorithms() { return kLocal; }
std::optional<NamedAlgorithm> FindGlobalAlgorithm(std::string_view n) { return Find(kGlobal, n); }
std::optional<NamedAlgorithm> FindLocalAlgorithm(std::string_view n) { return Find(kLocal, n); }
std::string GlobalAlgorithmNames() { return Join(kGlobal); }
std::string LocalAlgorithmNames() { return Join(kLocal); }

}  // namespace usvtune
