#include "core/sim/simulator.h"

namespace usvtune {

const char* RunFailureName(RunFailure f) {
  switch (f) {
    case RunFailure::kNone:
      return "none";
    case RunFailure::kNonFinite:
      return "non-finite state";
    case RunFailure::kErrorBound:
      return "tracking error bound exceeded";
    case RunFailure::kVelocityBound:
      return "velocity bound exceeded";
  }
  return "?";
}

Simulator::Simulator(const Scenario& scenario, DisturbancePath path) : s_(scenario) {
  std::string error;
  if (!s_.IsValid(&error)) throw std::invalid_argument(error);
  if (path == DisturbancePath::kTabulated) {
    SharedDisturbance shared = SharedDisturbanceFor(s_);
    disturbance_ = std::move(shared.sum);
    table_ = std::move(shared.table);
  } else {
    disturbance_ = std::make_shared<const DisturbanceSum>(s_.disturbances);
  }
  if (s_.controller.type == ControllerOptions::Type::kPid)
    for (int i = 0; i < 3; ++i)
      pids_[i] =
          ChannelPid(s_.controller.pid.ChannelGains(i), s_.sim.Ts, s_.controller.feedforward);
  if (s_.controller.type != ControllerOptions::Type::kAdrc) return;
  const AdrcOptions& o = s_.controller.adrc;
  for (int i = 0; i < 3; ++i)
    designs_[i] = DesignDiscreteEso<double>(o.ChannelSpec(i), o.omega0[i], s_.sim.Ts, o.form);
  params_ = AdrcRuntimeParams(s_, designs_);
  n_ = static_cast<int>(designs_[0].Ad.rows());
}

}  // namespace usvtune
