#include "compose/dilate.h"

#include <algorithm>
#include <climits>
#include <cstdlib>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "core/random.h"

namespace lm::compose {
namespace {

constexpr float kUnfilled = -7.0f;  // gutter sentinel: dilation only writes averages of positive values

// 40×30 map with three charts (a disc, a rectangle, a single texel) and positive, varying values.
Image three_charts() {
  Image map(40, 30, {"R", "G", "B", "A", "extra"}, kUnfilled);
  Rng rng(3, 0);
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const bool is_disc = (x - 10) * (x - 10) + (y - 10) * (y - 10) <= 36;
      const bool is_rectangle = x >= 25 && x < 33 && y >= 5 && y < 22;
      const bool is_dot = x == 8 && y == 24;
      map.at(3, x, y) = (is_disc || is_rectangle || is_dot) ? 1.0f : 0.0f;
      if (map.at(3, x, y) > 0)
        for (int c : {0, 1, 2, 4}) map.at(c, x, y) = float(1.0 + 10.0 * rng.uniform());
    }
  return map;
}

// Chebyshev distance to the nearest chart texel, brute force.
int chart_distance(const Image& map, int x, int y) {
  int best = INT_MAX;
  for (int j = 0; j < map.height; ++j)
    for (int i = 0; i < map.width; ++i)
      if (map.at(3, i, j) > 0) best = std::min(best, std::max(std::abs(i - x), std::abs(j - y)));
  return best;
}

TEST(Dilate, FillsExactlyTheTexelsWithinNOfAChartAndNeverTouchesCoverage) {
  const Image map = three_charts();
  for (int n : {0, 1, 2, 3, 5}) {
    const Image out = dilate(map, n);
    for (int y = 0; y < map.height; ++y)
      for (int x = 0; x < map.width; ++x) {
        EXPECT_EQ(out.at(3, x, y), map.at(3, x, y));
        const int d = chart_distance(map, x, y);
        for (int c : {0, 1, 2, 4}) {
          if (d == 0) EXPECT_EQ(out.at(c, x, y), map.at(c, x, y));
          else if (d <= n) EXPECT_GT(out.at(c, x, y), 0.0f) << "n=" << n << " (" << x << "," << y << ")";
          else EXPECT_EQ(out.at(c, x, y), kUnfilled) << "n=" << n << " (" << x << "," << y << ")";
        }
      }
  }
}

TEST(Dilate, FirstRingIsTheMeanOfItsChartNeighbours) {
  const Image map = three_charts();
  const Image out = dilate(map, 1);
  int checked = 0;
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      if (chart_distance(map, x, y) != 1) continue;
      double sum = 0;
      int count = 0;
      for (int j = std::max(0, y - 1); j <= std::min(map.height - 1, y + 1); ++j)
        for (int i = std::max(0, x - 1); i <= std::min(map.width - 1, x + 1); ++i)
          if (map.at(3, i, j) > 0) sum += map.at(0, i, j), ++count;
      EXPECT_FLOAT_EQ(out.at(0, x, y), float(sum / count));
      ++checked;
    }
  EXPECT_GT(checked, 50);
}

TEST(Dilate, ConstantChartSpreadsItsValue) {
  Image map(9, 9, lightmap_channels(), 0.0f);
  map.at(3, 4, 4) = 1.0f;
  for (int c = 0; c < 3; ++c) map.at(c, 4, 4) = 2.5f;
  const Image out = dilate(map, 2);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 9; ++x) {
      const bool is_near = std::max(std::abs(x - 4), std::abs(y - 4)) <= 2;
      EXPECT_EQ(out.at(1, x, y), is_near ? 2.5f : 0.0f);
    }
}

TEST(Dilate, SameBytesAtAnyThreadCount) {
  const Image map = three_charts();
  Image one, many;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = dilate(map, 4);
  }
  many = dilate(map, 4);
  for (std::size_t c = 0; c < map.channels.size(); ++c) EXPECT_EQ(one.channels[c].texels, many.channels[c].texels);
}

}  // namespace
}  // namespace lm::compose
