#include "atlas/raster.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <gtest/gtest.h>

#include "atlas/injectivity.h"
#include "core/random.h"

namespace lm::atlas {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

bool in_footprint(const Footprint& f, int x, int y) {
  for (const auto& r : f.row(y))
    if (x >= r[0] && x <= r[1]) return true;
  return false;
}

// Random triangles against CGAL's exact triangle/square test, texel by texel.
TEST(Raster, ConservativeFootprintHoldsEveryTexelTheTriangleTouches) {
  for (int trial = 0; trial < 200; ++trial) {
    Rng rng(7, trial);
    std::vector<Eigen::Vector2d> p(3);
    for (auto& q : p) q = {rng.uniform() * 12, rng.uniform() * 12};
    const Footprint f = conservative_footprint(chart_border({{0, 1, 2}}).edges, p, 12, 12);
    const K::Triangle_2 t({p[0].x(), p[0].y()}, {p[1].x(), p[1].y()}, {p[2].x(), p[2].y()});
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 12; ++x) {
        const bool touches = CGAL::do_intersect(t, K::Iso_rectangle_2(x, y, x + 1, y + 1));
        // Only texels within the 1e-4 safety margin may be extra; random triangles practically never are.
        EXPECT_EQ(in_footprint(f, x, y), touches) << "trial " << trial << " texel " << x << "," << y;
      }
  }
}

// A ring of triangles (a region with a hole) drawn from its border alone:
// exactly the texels that one of its triangles touches, by CGAL's exact test.
TEST(Raster, FootprintOfARingIsTheUnionOfItsTrianglesFootprints) {
  constexpr double kPi = 3.14159265358979323846;
  for (int trial = 0; trial < 20; ++trial) {
    Rng rng(13, trial);
    const int sides = 5 + trial % 7;
    const Eigen::Vector2d centre(10 + rng.uniform(), 10 + rng.uniform());
    const double turn = rng.uniform() * 2 * kPi;
    std::vector<Eigen::Vector2d> p;
    for (int k = 0; k < sides; ++k) {
      const double a = turn + 2 * kPi * k / sides;
      const Eigen::Vector2d d(std::cos(a), std::sin(a));
      p.push_back(centre + (2 + rng.uniform()) * d);  // inner vertex 2k
      p.push_back(centre + (6 + 3 * rng.uniform()) * d);  // outer vertex 2k + 1
    }
    std::vector<std::array<int, 3>> tri;
    for (int k = 0; k < sides; ++k) {
      const int i0 = 2 * k, o0 = 2 * k + 1, i1 = 2 * ((k + 1) % sides), o1 = i1 + 1;
      tri.push_back({i0, o0, o1});
      tri.push_back({i0, o1, i1});
    }
    const Footprint f = conservative_footprint(chart_border(tri).edges, p, 21, 21);
    for (int y = 0; y < 21; ++y)
      for (int x = 0; x < 21; ++x) {
        bool touches = false;
        for (const auto& t : tri)
          touches |= CGAL::do_intersect(K::Triangle_2({p[t[0]].x(), p[t[0]].y()}, {p[t[1]].x(), p[t[1]].y()},
                                                      {p[t[2]].x(), p[t[2]].y()}),
                                        K::Iso_rectangle_2(x, y, x + 1, y + 1));
        EXPECT_EQ(in_footprint(f, x, y), touches) << "trial " << trial << " texel " << x << "," << y;
      }
  }
}

TEST(Raster, DilationGrowsByTheRadiusInChebyshevDistance) {
  Footprint f;
  f.width = f.height = 3;
  f.runs = {{1, 1}};
  f.row_start = {0, 0, 1, 1};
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
