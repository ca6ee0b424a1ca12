#include "compose/smooth.h"

#include <gtest/gtest.h>

namespace lm::compose {
namespace {

// 6×5 map: chart = columns 0..3; R = x + 10 y in the chart, 1000 in the gutter.
Image ramp() {
  Image map(6, 5, lightmap_channels(), 0.0f);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 6; ++x) {
      const bool is_chart = x < 4;
      map.at(0, x, y) = is_chart ? float(x + 10 * y) : 1000.0f;
      map.at(3, x, y) = is_chart ? 1.0f : 0.0f;
    }
  return map;
}

TEST(Smooth, LinearRampIsKeptInsideTheChart) {
  // A symmetric kernel reproduces a linear function wherever its full footprint lies in the chart.
  for (Filter f : {Filter::Bilinear, Filter::Box}) {
    const Image out = smooth(ramp(), f);
    for (int y = 1; y < 4; ++y)
      for (int x = 1; x < 3; ++x) EXPECT_FLOAT_EQ(out.at(0, x, y), float(x + 10 * y)) << filter_name(f);
  }
}

TEST(Smooth, GutterNeverBleedsIntoTheChartAndStaysAsItWas) {
  const Image map = ramp();
  for (Filter f : {Filter::Bilinear, Filter::Box}) {
    const Image out = smooth(map, f);
    for (int y = 0; y < 5; ++y) {
      EXPECT_LT(out.at(0, 3, y), 100.0f) << filter_name(f);  // next to the 1000s of the gutter
      EXPECT_EQ(out.at(0, 4, y), 1000.0f);
      EXPECT_EQ(out.channel("A").texels, map.channel("A").texels);
    }
  }
}

TEST(Smooth, BorderTexelRenormalisesOverItsChartNeighbours) {
  const Image map = ramp();
  // Texel (3, 0): chart neighbours (2..3, 0..1) with tent weights 4 (self), 2 (left), 2 (below), 1 (diagonal).
  const double tent = (4.0 * 3 + 2.0 * 2 + 2.0 * 13 + 1.0 * 12) / 9.0;
  EXPECT_FLOAT_EQ(smooth(map, Filter::Bilinear).at(0, 3, 0), float(tent));
  EXPECT_FLOAT_EQ(smooth(map, Filter::Box).at(0, 3, 0), float((3 + 2 + 13 + 12) / 4.0));
  EXPECT_EQ(smooth(map, Filter::None).channels[0].texels, map.channels[0].texels);
}

}  // namespace
}  // namespace lm::compose
