// The in-memory identification log of equations.md §13: one experiment's sampled
// time, applied body-frame force and whichever of the six channels
// [x, y, ψ, u, v, r] were measured. Several experiments with one θ are a
// vector of these. No file format here: io/identification/identification_log_reader.h
// fills it from a CSV.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace usvtune {

using Vec6d = Eigen::Matrix<double, 6, 1>;

// Channel order of the state x = [η; ν] (equations.md §2).
inline constexpr int kIdentChannels = 6;
inline constexpr std::array<std::string_view, kIdentChannels> kIdentChannelNames = {"x", "y", "psi",
                                                                                    "u", "v", "r"};

struct IdentificationLog {
  std::string name;                    // names the experiment in reports (its file)
  std::vector<double> t;               // strictly increasing sample times [s]
  std::vector<Eigen::Vector3d> tau_b;  // force applied from t[k] until t[k+1] [N, N, N m]
  std::vector<Vec6d> z;                // measured [x, y, ψ, u, v, r]; unmeasured entries unused
  std::array<bool, kIdentChannels> measured{};  // which channels z holds

  std::size_t size() const { return t.size(); }
  bool has_positions() const { return measured[0] && measured[1] && measured[2]; }
  bool has_velocities() const { return measured[3] && measured[4] && measured[5]; }
};

}  // namespace usvtune
