// Open-loop force inputs for identification experiments: a replayed
// schedule held with zero-order hold, or a seeded multisine or chirp per
// DOF. No file reading here: the schedule arrives as numbers.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace usvtune {

struct ExcitationOptions {
  enum class Type { kMultisine, kChirp };
  Type type = Type::kMultisine;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();     // mean force [N, N, N m]
  Eigen::Vector3d amplitude = Eigen::Vector3d::Ones();  // multisine: RMS; chirp: peak
  double omega_min = 0.05;                              // lowest frequency [rad/s]
  double omega_max = 2.0;                               // highest frequency [rad/s]
  int components = 12;                                  // multisine: sinusoids per DOF
  std::uint64_t seed = 1;                               // random phases
  bool IsValid(std::string* error) const;
};

struct InputSchedule {
  std::vector<double> t;               // strictly increasing sample times [s]
  std::vector<Eigen::Vector3d> tau_b;  // force held from t[i] until t[i+1]
};

// τ(t) for an open-loop run. Replay holds each row until the next one
// (zero before the first, the last row after the end). Evaluate is called
// with non-decreasing t, which lets replay keep a cursor instead of
// searching.
class OpenLoopInput {
 public:
  OpenLoopInput(const ExcitationOptions& excitation, double duration_s);
  explicit OpenLoopInput(const InputSchedule& schedule);

  Eigen::Vector3d Evaluate(double t);

 private:
  bool replay_ = false;
  InputSchedule schedule_;
  std::size_t cursor_ = 0;
  ExcitationOptions ex_;
  double duration_ = 1.0;
  // Multisine components: DOF i uses omega_[3j+i], so the three inputs sit
  // on interleaved frequency grids and are orthogonal over long windows.
  std::vector<double> omega_, phase_;
  Eigen::Vector3d chirp_phase_ = Eigen::Vector3d::Zero();
};

}  // namespace usvtune
