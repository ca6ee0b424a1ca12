#include "compose/preview.h"

#include <cmath>

#include <gtest/gtest.h>

namespace lm::compose {
namespace {

// IEC 61966-2-1, written out here independently of exr::srgb_encode.
double srgb(double linear) {
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
}

TEST(PreviewImage, ExposureScalesByPowersOfTwoBeforeTheSrgbCurve) {
  Image map(3, 1, lightmap_channels(), 0.0f);
  map.at(0, 0, 0) = 0.25f;   // × 2^1 = 0.5
  map.at(1, 1, 0) = 0.001f;  // linear segment: 0.002 × 12.92
  map.at(2, 2, 0) = 40.0f;   // clipped to white
  const Image out = preview_image(map, 1.0);
  ASSERT_EQ(out.channels.size(), 3u);
  EXPECT_NEAR(out.at(0, 0, 0), srgb(0.5), 1e-6);
  EXPECT_NEAR(out.at(1, 1, 0), srgb(0.002), 1e-6);
  EXPECT_NEAR(out.at(2, 2, 0), 1.0f, 1e-6);
  EXPECT_EQ(out.at(0, 1, 0), 0.0f);
  EXPECT_NEAR(preview_image(map, -2.0).at(0, 0, 0), srgb(0.0625), 1e-6);
}

TEST(ClampToHalfRange, CountsAndClampsOnlyValuesBeyondTheLargestHalf) {
  Image map(4, 1, {"R"}, 1.0f);
  map.at(0, 0, 0) = 1e5f;
  map.at(0, 1, 0) = -7e4f;
  map.at(0, 2, 0) = 65504.0f;
  EXPECT_EQ(clamp_to_half_range(map), 2u);
  EXPECT_EQ(map.at(0, 0, 0), 65504.0f);
  EXPECT_EQ(map.at(0, 1, 0), -65504.0f);
  EXPECT_EQ(map.at(0, 2, 0), 65504.0f);
  EXPECT_EQ(map.at(0, 3, 0), 1.0f);
}

}  // namespace
}  // namespace lm::compose
