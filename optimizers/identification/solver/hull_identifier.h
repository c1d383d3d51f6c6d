// Hull identification (equations.md §13): θ = [m11, m22, m33, Xu, Yv, Nr, Xuu, Yvv,
// Nrr] (and optionally a constant force bias b per DOF) from one or more
// logs of (t, τ, some of x, y, ψ, u, v, r), by output error with multiple
// shooting in Ceres:
//
//   1. equation-error least squares on smoothed derivatives (equation_error.h)
//      gives the start;
//   2. each log's estimation part (all but the last `holdout_fraction`) is cut
//      into segments of `segment_length_s`; each segment's initial [η; ν] is
//      a free parameter (components nothing observes are held);
//   3. Ceres minimizes Σ ((x̂ − z)/σ)² + continuity terms with σ_cont =
//      `continuity_std_ratio` σ (shooting_residual.h), θ in log scale;
//   4. a channel whose noise std is not given gets σ̂ from the residuals of a
//      first fit (degrees of freedom counted), and the problem is refitted;
//      that first fit runs on shorter segments (the coarse fit, which
//      brings a poor start into the optimum's basin), and in every fit the
//      damping terms that stall on their bound are held there as an active
//      set (equations.md §13.3);
//   5. ceres::Covariance of log θ at the optimum (σ̂ in the weights, so no
//      guessed scale enters) gives std, 95 % intervals and correlations;
//   6. simulated-versus-logged NRMSE per channel on the estimation and the
//      hold-out parts.
#pragma once

#include <vector>

#include "optimizers/identification/hull_identification.h"
#include "optimizers/identification/identification_data.h"

namespace usvtune {

// Throws std::invalid_argument for invalid options or logs (sizes,
// ordering, no usable channel, too few samples, a value that is not finite
// or above 1e150 in magnitude). A fit that fails or leaves parameters
// undetermined is returned with `failure` set: its θ is not a hull.
HullIdentificationResult IdentifyHull(const std::vector<IdentificationLog>& logs,
                                      const HullIdentifierOptions& options);

}  // namespace usvtune
