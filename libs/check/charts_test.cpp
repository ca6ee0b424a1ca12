#include "check/charts.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "check/grid_layout.h"

namespace lm::check {
namespace {

TEST(ConnectedCharts, SeparateGridsAreSeparateCharts) {
  const GridLayout g = merged(grid_layout(3, 2, 0, 0, 0.4, 0.4), grid_layout(2, 2, 0.5, 0.5, 0.9, 0.9));
  const std::vector<int> charts = connected_charts(g.F, g.UV.rows());
  ASSERT_EQ(charts.size(), std::size_t(12 + 8));
  for (int f = 0; f < 12; ++f) EXPECT_EQ(charts[std::size_t(f)], 0);
  for (int f = 12; f < 20; ++f) EXPECT_EQ(charts[std::size_t(f)], 1);
  EXPECT_EQ(chart_count(charts), 2);
}

TEST(ChartBoundaryTriangles, OnlyTheOuterRingOfAGridIsOnTheBoundary) {
  const int n = 5;
  const GridLayout g = grid_layout(n, n, 0, 0, 1, 1);
  const std::vector<char> boundary = chart_boundary_triangles(g.F, connected_charts(g.F, g.UV.rows()));
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      // Triangle (a, b, d) has the cell's bottom and right edges, (a, d, c) its left and top.
      EXPECT_EQ(boundary[std::size_t(2 * (j * n + i))] != 0, j == 0 || i == n - 1) << i << "," << j;
      EXPECT_EQ(boundary[std::size_t(2 * (j * n + i) + 1)] != 0, i == 0 || j == n - 1) << i << "," << j;
    }
  }
}

TEST(ChartBoundaryTriangles, GivenChartsCutAlongTheirCommonEdges) {
  const GridLayout g = grid_layout(2, 1, 0, 0, 1, 1);  // 4 triangles, 2 cells
  const std::vector<int> charts{0, 0, 1, 1};
  const std::vector<char> boundary = chart_boundary_triangles(g.F, charts);
  EXPECT_EQ(std::count(boundary.begin(), boundary.end(), 1), 4);
}

}  // namespace
}  // namespace lm::check
