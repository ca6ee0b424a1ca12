#include "core/bilinear.h"

#include <gtest/gtest.h>

namespace lm {
namespace {

// A linear ramp f(x, y) = 2x + 3y over texel indices: bilinear reconstruction
// reproduces a linear function exactly between texel centres.
Image linear_ramp(int width, int height) {
  Image image(width, height, {"R"});
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) image.at(0, x, y) = float(2 * x + 3 * y);
  return image;
}

TEST(Bilinear, TexelCentresReturnTheTexel) {
  const Image image = linear_ramp(5, 4);
  EXPECT_DOUBLE_EQ(bilinear(image, 0, texel_center_u(2, 5), texel_center_v(1, 4)), 2 * 2 + 3 * 1);
}

TEST(Bilinear, ReproducesALinearFieldBetweenCentres) {
  const Image image = linear_ramp(8, 8);
  const double u = (3.25 + 0.5) / 8, v = (5.75 + 0.5) / 8;
  EXPECT_NEAR(bilinear(image, 0, u, v), 2 * 3.25 + 3 * 5.75, 1e-12);
}

TEST(Bilinear, ClampsAtTheBorderLikeClampToEdge) {
  const Image image = linear_ramp(4, 4);
  // Within half a texel of the border, only the border texels contribute.
  EXPECT_DOUBLE_EQ(bilinear(image, 0, 0.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(bilinear(image, 0, 1.0, 1.0), 2 * 3 + 3 * 3);
}

}  // namespace
}  // namespace lm
