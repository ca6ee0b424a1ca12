#include "wavelet/compare.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace lm::wavelet {
namespace {

// A vertical 100 -> 400 lux step, sharp or spread over `ramp` texels.
Image step_lightmap(int ramp) {
  Image image(64, 32, lightmap_channels(), 1.0f);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const double t = ramp == 0 ? (x >= 32 ? 1.0 : 0.0) : std::clamp((x - 32 + 0.5 * ramp) / ramp, 0.0, 1.0);
      for (int c = 0; c < 3; ++c) image.at(c, x, y) = float(100.0 + 300.0 * t);
    }
  return image;
}

TEST(Compare, SpreadTransitionHasLowerPeakAndSpansMoreTexels) {
  // Haar: the sharp step is one edge of 300/sqrt2 per row, the ramp eight of 37.5/sqrt2.
  GradientOptions haar;
  haar.filter = Filter::Haar;
  const Comparison c = compare_gradients(step_lightmap(0), step_lightmap(8), haar);
  EXPECT_EQ(c.a.chart_texels, 64u * 32u);
  EXPECT_GT(c.a.p99, 3.0 * c.b.p99);
  EXPECT_GT(c.b.transition_texels, 3 * c.a.transition_texels);
  EXPECT_GT(c.a.transition_texels, 0u);
  // The same step moves the same total: means agree within a factor 2.
  EXPECT_NEAR(c.a.mean / c.b.mean, 1.0, 1.0);
  // D4 has two vanishing moments: the ramp only shows at its two kinks, far lower.
  const Comparison d4 = compare_gradients(step_lightmap(0), step_lightmap(8), GradientOptions{});
  EXPECT_GT(d4.a.p99, 3.0 * d4.b.p99);
}

TEST(Compare, IdenticalLightmapsGiveIdenticalStatistics) {
  const Comparison c = compare_gradients(step_lightmap(4), step_lightmap(4), GradientOptions{});
  EXPECT_EQ(c.a.mean, c.b.mean);
  EXPECT_EQ(c.a.p99, c.b.p99);
  EXPECT_EQ(c.a.transition_texels, c.b.transition_texels);
}

}  // namespace
}  // namespace lm::wavelet
