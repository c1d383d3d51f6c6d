// Everything that defines one closed-loop (or open-loop) run, as plain
// structs with in-class defaults. The config reader fills these; the core
// never sees JSON.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/control/input_mapping.h"
#include "core/control/open_loop_input.h"
#include "core/control/pid_law.h"
#include "core/estimation/eso_design.h"
#include "core/model/disturbance.h"
#include "core/model/reference.h"
#include "core/model/vessel_model.h"

namespace usvtune {

struct SimOptions {
  double T = 100.0;  // horizon [s]; a whole number of periods Ts
  double Ts = 0.01;  // controller period [s]
  int substeps = 1;  // RK4 plant steps per period
  // Stability bounds (equations.md §11): a run stops at the first sample whose
  // tracking error or body velocity leaves them, or turns non-finite.
  Eigen::Vector3d error_bound{20.0, 20.0, std::numbers::pi};  // [m, m, rad]
  double velocity_bound = 100.0;                              // |u|,|v|,|r| limit
  Eigen::Matrix<double, 6, 1> initial_state = Eigen::Matrix<double, 6, 1>::Zero();  // [η; ν]

  // The most periods a run may have. K periods are simulated (and logged)
  // one by one: the bound keeps a run within minutes, a `simulate --out`
  // log within ~45 GB, and K far inside a long (std::lround of a larger
  // ratio overflows).
  static constexpr double kMaxSteps = 1e8;

  // Number of periods K = T / Ts; rows are logged at k = 0 … K.
  long steps() const;
  bool IsValid(std::string* error) const;
};

struct NoiseOptions {
  Eigen::Vector3d std = Eigen::Vector3d::Zero();  // σ per DOF [m, m, rad]
  std::uint64_t seed = 1;
  bool enabled() const { return (std.array() > 0.0).any(); }
};

struct AdrcOptions {
  ObserverKind observer = ObserverKind::kHeso;
  int geso_order = 3;  // GESO/NGESO polynomial order m
  ObserverForm form = ObserverForm::kCurrent;
  std::array<double, 3> omega0{10.0, 10.0, 10.0};  // observer bandwidth per channel [rad/s]
  std::array<double, 3> omegac{2.0, 2.0, 2.0};     // controller bandwidth [rad/s]
  // Embedded disturbance frequencies per channel (HESO/NHESO) [rad/s].
  std::array<std::vector<double>, 3> omegad{{{1.0}, {1.0}, {1.0}}};
  double b0 = 1.0;

  ObserverSpec ChannelSpec(int channel) const;
  bool IsValid(std::string* error) const;
};

// The PID baseline (equations.md §15), per channel (x, y, ψ): by bandwidth
// (15.4) from ωc, or with explicit Kp, Ki, Kd; ωf filters the derivative.
struct PidOptions {
  std::array<double, 3> omegac{2.0, 2.0, 2.0};        // closed-loop bandwidth [rad/s]
  std::array<double, 3> omegaf{100.0, 100.0, 100.0};  // derivative filter [rad/s]
  // Explicit gains replace (15.4); all three or none, so a struct.
  struct Explicit {
    std::array<double, 3> kp{}, ki{}, kd{};  // [1/s², 1/s³, 1/s]
  };
  std::optional<Explicit> gains;
  std::optional<std::array<double, 3>> tt;  // tracking time [s]; default √(Kd/Ki)

  PidGains ChannelGains(int channel) const;
  bool IsValid(std::string* error) const;
};

struct OpenLoopOptions {
  std::optional<InputSchedule> schedule;  // replay; otherwise `excitation`
  ExcitationOptions excitation;
};

struct ControllerOptions {
  enum class Type { kAdrc, kOpenLoop, kPid };
  Type type = Type::kAdrc;
  // How a closed-loop controller's virtual inputs reach the vessel
  // (equations.md §6) and the actuator limits (§6.4, §14), body frame.
  InputMapping mapping = InputMapping::kRotated;
  bool feedforward = true;
  std::optional<Eigen::Vector3d> tau_max;       // |τ_i| limit [N, N, N m]
  std::optional<Eigen::Vector3d> tau_rate_max;  // |dτ_i/dt| limit [N/s, N/s, N m/s]
  AdrcOptions adrc;
  OpenLoopOptions open_loop;
  PidOptions pid;

  ActuatorLimits Limits() const { return {tau_max, tau_rate_max}; }
  bool IsValid(std::string* error) const;
};

// The first i with t[i] not greater than t[i - 1], if any. A time base (an
// input schedule, a reference table) must increase strictly; the one test
// of that rule, for the scenario's check and for the reader that can name
// the file line.
std::optional<std::size_t> FirstNonIncreasing(std::span<const double> t);

struct Scenario {
  HullParams nominal = PaperHull();  // the controller's model M̂
  HullParams plant = PaperHull();    // the simulated vessel
  std::vector<DisturbanceTerm> disturbances;
  NoiseOptions noise;
  ReferenceOptions reference;
  ControllerOptions controller;
  SimOptions sim;

  bool IsValid(std::string* error) const;
};

}  // namespace usvtune
