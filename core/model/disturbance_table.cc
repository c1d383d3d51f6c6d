#include "core/model/disturbance_table.h"

#include <cmath>

namespace usvtune {

std::size_t DisturbanceTable::Bytes(const DisturbanceSum& sum, int substeps, long periods) {
  return static_cast<std::size_t>(periods) * static_cast<std::size_t>(substeps) * 3 *
         static_cast<std::size_t>(Stride(sum)) * sizeof(double);
}

DisturbanceTable::DisturbanceTable(const DisturbanceSum& sum, double Ts, int substeps, long periods)
    : Ts_(Ts), substeps_(substeps), periods_(periods), stride_(Stride(sum)) {
  data_.resize(Bytes(sum, substeps, periods) / sizeof(double));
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
    const double t = static_cast<double>(k) * Ts;
    for (int i = 0; i < substeps; ++i, ++j) {
      const double t0 = t + i * h;
      const bool reuse = CarriesTo(age, t_end, t0);
      if (!reuse) age = 0;
      if (phased) sum.FillStagePhasors(t0, reuse, half_step, stage);
      // The stage times exactly as Rk4Step forms them.
      const double half = h / 2.0;
      const double ts[3] = {t0, t0 + half, t0 + h};
      for (int s = 0; s < 3; ++s) {
        double* out = data_.data() + (static_cast<std::size_t>(j) * 3 + s) * stride_;
        const Eigen::Vector3d f = sum.TimeForce(ts[s], phased ? &stage[s] : nullptr);
        out[0] = f[0];
        out[1] = f[1];
        out[2] = f[2];
        for (int w = 0; w < sum.wave_count(); ++w) out[3 + w] = sum.wave(w).Elevation(ts[s]);
      }
      ++age;
      t_end = t0 + h;
    }
  }
}

}  // namespace usvtune
