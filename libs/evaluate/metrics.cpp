#include "evaluate/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lm::evaluate {

double point_error(const Eigen::Vector3d& value, const Eigen::Vector3d& reference) {
  return std::sqrt((value - reference).squaredNorm() / 3.0);
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = std::clamp(q, 0.0, 1.0) * double(values.size() - 1);
  const std::size_t below = std::size_t(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double t = position - double(below);
  return values[below] + t * (values[above] - values[below]);
}

ErrorStats error_stats(const std::vector<Eigen::Vector3d>& value, const std::vector<Eigen::Vector3d>& reference,
                       const std::vector<char>& selected) {
  ErrorStats s;
  std::vector<double> errors;
  double squared = 0, absolute = 0, irradiance = 0;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!selected.empty() && !selected[i]) continue;
    const double e = point_error(value[i], reference[i]);
    errors.push_back(e);
    squared += e * e;
    absolute += e;
    irradiance += reference[i].mean();
  }
  s.count = int(errors.size());
  if (s.count == 0) {
    s.relative_rmse = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  s.rmse = std::sqrt(squared / s.count);
  s.mean_abs = absolute / s.count;
  s.mean_reference = irradiance / s.count;
  s.relative_rmse = s.mean_reference > 0 ? s.rmse / s.mean_reference : std::numeric_limits<double>::quiet_NaN();
  s.p99 = quantile(std::move(errors), 0.99);
  return s;
}

double selected_mean(const std::vector<double>& values, const std::vector<char>& selected) {
  double sum = 0;
  int count = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!selected.empty() && !selected[i]) continue;
    sum += values[i];
    ++count;
  }
  return count > 0 ? sum / count : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace lm::evaluate
