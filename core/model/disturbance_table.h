// The state-independent part of τ_w tabulated once per scenario at the RK4
// stage times (equations.md §3.1 and §9.1, "Disturbance table").
//
// Per RK4 substep j (period k = j / substeps, substep i = j mod substeps,
// t0 = k Ts + i h) the table holds, at the three stage times t0, t0 + h/2,
// t0 + h, the time-only force (bias, polynomial and sinusoids summed as
// DisturbanceSum::TimeForce does, from the same carried phasors the direct
// step uses) and the elevation ζ of every wave train. The heading- and
// velocity-dependent factors (wind, the wave's heading projection) stay
// per-stage products, so a tabulated step gives the same bits as a direct
// one. The table is immutable once built and shared read-only by every
// simulator and thread of a campaign.
#pragma once

#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "core/model/disturbance.h"

namespace usvtune {

class DisturbanceTable {
 public:
  // The doubles of one stage: the time-only force, then one ζ per wave train.
  static int Stride(const DisturbanceSum& sum) { return 3 + sum.wave_count(); }
  // The bytes a table of `periods` periods of `substeps` substeps needs
  // (its stages and its sample forces).
  static std::size_t Bytes(const DisturbanceSum& sum, int substeps, long periods);

  // Tabulates `sum` for periods k = 0 … periods − 1 of Ts, each of
  // `substeps` RK4 substeps (substeps ≥ 1, periods ≥ 0).
  DisturbanceTable(const DisturbanceSum& sum, double Ts, int substeps, long periods);
  // The same table, with wave train w's ζ column copied from elevations[w]
  // (one per wave train, each Elevations(sum.wave(w), Ts, substeps,
  // periods): the values the constructor above sums) instead of summed
  // again. Scenarios that differ in anything but a wave train (wind on or
  // off, another sinusoid) share its ζ: each value is 50 cosines.
  DisturbanceTable(const DisturbanceSum& sum, double Ts, int substeps, long periods,
                   std::span<const double* const> elevations);

  // ζ of `wave` at the three stage times of every substep, in the table's
  // order (substep j, stage s at index 3 j + s).
  static std::vector<double> Elevations(const WaveTrain& wave, double Ts, int substeps,
                                        long periods);

  // Stage s ∈ {0: t0, 1: t0 + h/2, 2: t0 + h} of substep j.
  const double* Stage(long j, int s) const {
    return data_.data() + (static_cast<std::size_t>(j) * 3 + s) * stride_;
  }
  // The time-only force at the sample time k Ts (k < periods) as the
  // direct evaluation gives it, DisturbanceSum::TimeForce(k Ts) without
  // phasors: what a logged τ_w sums (SampleDisturbance), once per scenario
  // instead of once per run and lane (each sinusoid group is a sincos).
  const double* SampleForce(long k) const {
    return sample_force_.data() + static_cast<std::size_t>(k) * 3;
  }
  double Ts() const { return Ts_; }
  int substeps() const { return substeps_; }
  long periods() const { return periods_; }
  std::size_t bytes() const { return (data_.size() + sample_force_.size()) * sizeof(double); }

  // Kept equal to PlantStepper's: the phasors are recomputed exactly every
  // this many carried steps, and the table reproduces that sequence.
  static constexpr int kRefreshSteps = 32;

  // The time half of the carry rule that PlantStepper and the table share:
  // values carried from a step that ended at t_end, `age` steps after their
  // last exact refresh, still hold at t. k Ts and (k−1) Ts + Ts may differ
  // in the last bit; phasors 1 ulp of t apart are the same to rounding.
  static bool CarriesTo(int age, double t_end, double t) {
    return age < kRefreshSteps && std::abs(t - t_end) <= 4e-16 * std::abs(t);
  }

  // The stage times of substep i of period k exactly as Rk4Step forms them
  // (t0 = k Ts + i h, t0 + h/2, t0 + h): one definition for the table and
  // Elevations, so that a copied ζ is the summed one bit for bit.
  static void StageTimes(double Ts, double h, long k, int i, double ts[3]) {
    const double t0 = static_cast<double>(k) * Ts + i * h;
    ts[0] = t0;
    ts[1] = t0 + h / 2.0;
    ts[2] = t0 + h;
  }

 private:
  double Ts_;
  int substeps_;
  long periods_;
  int stride_;
  std::vector<double> data_;
  std::vector<double> sample_force_;  // 3 per period
};

}  // namespace usvtune
