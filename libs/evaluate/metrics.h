// Error and density statistics over the sampled points. The error of a
// point is the RMS over R, G, B of (lightmap − reference), in lux, so that
// for grey light it is |lightmap − reference|. Points are uniform by area,
// so a mean over points is an area-weighted mean over the surface.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace lm::evaluate {

struct ErrorStats {
  int count = 0;
  double rmse = 0;            ///< lux
  double relative_rmse = 0;   ///< RMSE / mean reference irradiance; NaN when that mean is 0 or no point is selected
  double mean_abs = 0;        ///< lux
  double p99 = 0;             ///< 99th percentile of the point errors, lux
  double mean_reference = 0;  ///< mean over points of the R, G, B mean, lux
};

/// Per-point error: √(((Δr)² + (Δg)² + (Δb)²) / 3).
double point_error(const Eigen::Vector3d& value, const Eigen::Vector3d& reference);

/// q-quantile (q in [0, 1]) with linear interpolation between order
/// statistics (NumPy's default): position q·(n − 1). 0 for no values.
double quantile(std::vector<double> values, double q);

/// Statistics over the points i with `selected[i]` (all points when empty).
ErrorStats error_stats(const std::vector<Eigen::Vector3d>& value, const std::vector<Eigen::Vector3d>& reference,
                       const std::vector<char>& selected = {});

/// Mean of `values` over the selected points (all when empty); NaN when none is.
double selected_mean(const std::vector<double>& values, const std::vector<char>& selected = {});

}  // namespace lm::evaluate
