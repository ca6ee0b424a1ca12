#include "atlas/raster.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <gtest/gtest.h>

#include "core/random.h"

namespace lm::atlas {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

bool in_footprint(const Footprint& f, int x, int y) {
  for (const auto& r : f.rows[y])
    if (x >= r[0] && x <= r[1]) return true;
  return false;
}

// Random triangles against CGAL's exact triangle/square test, texel by texel.
TEST(Raster, ConservativeFootprintHoldsEveryTexelTheTriangleTouches) {
  for (int trial = 0; trial < 200; ++trial) {
    Rng rng(7, trial);
    std::vector<Eigen::Vector2d> p(3);
    for (auto& q : p) q = {rng.uniform() * 12, rng.uniform() * 12};
    const std::vector<std::array<int, 3>> tri{{0, 1, 2}};
    const Footprint f = conservative_footprint(tri, p, 12, 12);
    const K::Triangle_2 t({p[0].x(), p[0].y()}, {p[1].x(), p[1].y()}, {p[2].x(), p[2].y()});
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 12; ++x) {
        const bool touches = CGAL::do_intersect(t, K::Iso_rectangle_2(x, y, x + 1, y + 1));
        // Only texels within the 1e-4 safety margin may be extra; random triangles practically never are.
        EXPECT_EQ(in_footprint(f, x, y), touches) << "trial " << trial << " texel " << x << "," << y;
      }
  }
}

TEST(Raster, DilationGrowsByTheRadiusInChebyshevDistance) {
  Footprint f;
  f.width = f.height = 3;
  f.rows = {{}, {{1, 1}}, {}};
  const Footprint d = dilate(f, 2);
  EXPECT_EQ(d.width, 7);
  EXPECT_EQ(d.texels(), 25);  // a 5×5 square around texel (3, 3)
  EXPECT_TRUE(in_footprint(d, 1, 1) && in_footprint(d, 5, 5) && !in_footprint(d, 0, 3));
}

TEST(Raster, TexelCentresMatchExactPointInTriangle) {
  for (int trial = 0; trial < 100; ++trial) {
    Rng rng(11, trial);
    std::vector<Eigen::Vector2d> p(3);
    for (auto& q : p) q = {rng.uniform() * 16, rng.uniform() * 16};
    std::vector<char> covered(256, 0);
    cover_texel_centres({{0, 1, 2}}, p, 16, 16, covered);
    const K::Triangle_2 t({p[0].x(), p[0].y()}, {p[1].x(), p[1].y()}, {p[2].x(), p[2].y()});
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x)
        EXPECT_EQ(covered[y * 16 + x] != 0, t.bounded_side({x + 0.5, y + 0.5}) != CGAL::ON_UNBOUNDED_SIDE);
  }
}

}  // namespace
}  // namespace lm::atlas
