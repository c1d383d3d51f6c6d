#include "core/model/disturbance_table.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace usvtune {
namespace {

// The doubles of the stages (3 per substep, `stride` each) and of the
// sample forces (3 per period).
std::size_t StageDoubles(int stride, int substeps, long periods) {
  return static_cast<std::size_t>(periods) * static_cast<std::size_t>(substeps) * 3 *
         static_cast<std::size_t>(stride);
}
std::size_t SampleForceDoubles(long periods) { return static_cast<std::size_t>(periods) * 3; }

}  // namespace

std::size_t DisturbanceTable::Bytes(const DisturbanceSum& sum, int substeps, long periods) {
  return (StageDoubles(Stride(sum), substeps, periods) + SampleForceDoubles(periods)) *
         sizeof(double);
}

DisturbanceTable::DisturbanceTable(const DisturbanceSum& sum, double Ts, int substeps, long periods)
    : DisturbanceTable(sum, Ts, substeps, periods, {}) {}

DisturbanceTable::DisturbanceTable(const DisturbanceSum& sum, double Ts, int substeps, long periods,
                                   std::span<const double* const> elevations)
    : Ts_(Ts), substeps_(substeps), periods_(periods), stride_(Stride(sum)) {
  if (!elevations.empty() && elevations.size() != static_cast<std::size_t>(sum.wave_count()))
    throw std::invalid_argument("DisturbanceTable: one elevation series per wave train");
  data_.resize(StageDoubles(stride_, substeps, periods));
  sample_force_.resize(SampleForceDoubles(periods));
  for (long k = 0; k < periods; ++k) {
    // The sample time as the simulators form it (t = k Ts).
    const Eigen::Vector3d f = sum.TimeForce(static_cast<double>(k) * Ts, nullptr);
    for (int i = 0; i < 3; ++i) sample_force_[static_cast<std::size_t>(k) * 3 + i] = f[i];
  }
  const double h = Ts / substeps;
  const bool phased = sum.phasable();
  DisturbanceSum::Phasors half_step{}, stage[3]{};
  if (phased) sum.FillPhasors(0.5 * h, &half_step);
  // The carry rule of PlantStepper::Step (CarriesTo, FillStagePhasors),
  // along the time grid the simulator steps (its heading always starts
  // where the last step ended). The same phasors give the same rounding,
  // hence the same bits.
  int age = kRefreshSteps;
  double t_end = 0.0;
  long j = 0;
  for (long k = 0; k < periods; ++k) {
    for (int i = 0; i < substeps; ++i, ++j) {
      double ts[3];
      StageTimes(Ts, h, k, i, ts);
      const bool reuse = CarriesTo(age, t_end, ts[0]);
      if (!reuse) age = 0;
      if (phased) sum.FillStagePhasors(ts[0], reuse, half_step, stage);
      for (int s = 0; s < 3; ++s) {
        double* out = data_.data() + (static_cast<std::size_t>(j) * 3 + s) * stride_;
        const Eigen::Vector3d f = sum.TimeForce(ts[s], phased ? &stage[s] : nullptr);
        out[0] = f[0];
        out[1] = f[1];
        out[2] = f[2];
        for (int w = 0; w < sum.wave_count(); ++w)
          out[3 + w] = elevations.empty() ? sum.wave(w).Elevation(ts[s])
                                          : elevations[w][static_cast<std::size_t>(j) * 3 + s];
      }
      ++age;
      t_end = ts[0] + h;
    }
  }
}

std::vector<double> DisturbanceTable::Elevations(const WaveTrain& wave, double Ts, int substeps,
                                                 long periods) {
  std::vector<double> zeta(static_cast<std::size_t>(periods) * static_cast<std::size_t>(substeps) *
                           3);
  const double h = Ts / substeps;
  std::size_t at = 0;
  // A substep's first stage time is often the previous one's last
  // (k Ts = (k − 1) Ts + Ts unless the rounding differs): the same t, the
  // same ζ, without its cosines again.
  double last_t = std::numeric_limits<double>::quiet_NaN(), last_zeta = 0.0;
  for (long k = 0; k < periods; ++k)
    for (int i = 0; i < substeps; ++i) {
      double ts[3];
      StageTimes(Ts, h, k, i, ts);
      for (double t : ts) {
        if (t != last_t) {
          last_t = t;
          last_zeta = wave.Elevation(t);
        }
        zeta[at++] = last_zeta;
      }
    }
  return zeta;
}

}  // namespace usvtune
