#include "evaluate/metrics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace lm::evaluate {
namespace {

using Eigen::Vector3d;

TEST(Quantile, InterpolatesBetweenOrderStatisticsLikeNumPy) {
  std::vector<double> values;
  for (int i = 100; i >= 1; --i) values.push_back(i);
  // numpy.percentile(range(1, 101), 99) = 99.01.
  EXPECT_NEAR(quantile(values, 0.99), 99.01, 1e-12);
  EXPECT_EQ(quantile(values, 0.0), 1.0);
  EXPECT_EQ(quantile(values, 1.0), 100.0);
  EXPECT_EQ(quantile({4.0}, 0.99), 4.0);
  EXPECT_EQ(quantile({}, 0.5), 0.0);
}

TEST(PointError, IsTheRmsOverChannels) {
  EXPECT_NEAR(point_error(Vector3d(1, 2, 3), Vector3d::Zero()), std::sqrt(14.0 / 3.0), 1e-15);
  EXPECT_EQ(point_error(Vector3d(5, 5, 5), Vector3d(2, 2, 2)), 3.0);
}

TEST(ErrorStats, ConstantOffsetGivesThatOffsetEverywhere) {
  std::vector<Vector3d> reference, value;
  for (int i = 0; i < 50; ++i) {
    reference.emplace_back(i, i, i);
    value.emplace_back(i + 2.0, i + 2.0, i + 2.0);
  }
  const ErrorStats s = error_stats(value, reference);
  EXPECT_EQ(s.count, 50);
  EXPECT_NEAR(s.rmse, 2.0, 1e-12);
  EXPECT_NEAR(s.mean_abs, 2.0, 1e-12);
  EXPECT_NEAR(s.p99, 2.0, 1e-12);
  EXPECT_NEAR(s.mean_reference, 24.5, 1e-12);
  EXPECT_NEAR(s.relative_rmse, 2.0 / 24.5, 1e-12);
}

TEST(ErrorStats, SelectionRestrictsThePoints) {
  const std::vector<Vector3d> reference(4, Vector3d(1, 1, 1));
  const std::vector<Vector3d> value{{1, 1, 1}, {4, 4, 4}, {1, 1, 1}, {-2, -2, -2}};
  const ErrorStats s = error_stats(value, reference, {0, 1, 0, 1});
  EXPECT_EQ(s.count, 2);
  EXPECT_NEAR(s.rmse, 3.0, 1e-12);
  const ErrorStats none = error_stats(value, reference, {0, 0, 0, 0});
  EXPECT_EQ(none.count, 0);
  EXPECT_TRUE(std::isnan(none.relative_rmse));
  EXPECT_TRUE(std::isnan(selected_mean({1, 2}, {0, 0})));
  const ErrorStats dark = error_stats(value, std::vector<Vector3d>(4, Vector3d::Zero()));
  EXPECT_TRUE(std::isnan(dark.relative_rmse));
  // Against a zero reference the errors are the values' sizes 1, 4, 1, 2.
  EXPECT_NEAR(dark.rmse, std::sqrt((1 + 16 + 1 + 4) / 4.0), 1e-12);
  EXPECT_NEAR(selected_mean({1, 2, 3, 4}, {1, 0, 0, 1}), 2.5, 1e-15);
}

}  // namespace
}  // namespace lm::evaluate
