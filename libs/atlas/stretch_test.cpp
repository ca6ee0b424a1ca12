#include "atlas/stretch.h"

#include <cmath>

#include <gtest/gtest.h>

namespace lm::atlas {
namespace {

ChartUV right_triangle(const Eigen::Vector2d& u1, const Eigen::Vector2d& u2) {
  ChartUV c;
  c.xyz = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  c.uv = {{0, 0}, u1, u2};
  c.tri = {{0, 1, 2}};
  return c;
}

TEST(Stretch, IsometryAtAnyScaleScoresOne) {
  for (double scale : {1.0, 0.01, 37.0}) {
    const StretchSums s = stretch(right_triangle({scale, 0}, {0, scale}));
    EXPECT_NEAR(s.l2(), 1.0, 1e-12);
    EXPECT_NEAR(s.linf(), 1.0, 1e-12);
  }
}

TEST(Stretch, AnisotropicScaleMatchesSanderClosedForm) {
  // u doubled: Ss = (1/2, 0, 0), St = (0, 1, 0); Γ = 1, γ = 1/2, L2 = √(5/8),
  // normalised by √(A_uv / A_surface) = √2: L2 = √(5/4), L∞ = √2.
  const StretchSums s = stretch(right_triangle({2, 0}, {0, 1}));
  EXPECT_NEAR(s.l2(), std::sqrt(1.25), 1e-12);
  EXPECT_NEAR(s.linf(), std::sqrt(2.0), 1e-12);
}

TEST(Stretch, FlippedTriangleIsCountedNotAveraged) {
  const StretchSums s = stretch(right_triangle({0, 1}, {1, 0}));
  EXPECT_EQ(s.degenerate, 1);
}

}  // namespace
}  // namespace lm::atlas
