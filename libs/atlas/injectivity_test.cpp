#include "atlas/injectivity.h"

#include <gtest/gtest.h>

namespace lm::atlas {
namespace {

using Tris = std::vector<std::array<int, 3>>;
using Uvs = std::vector<Eigen::Vector2d>;

// A 3×1 strip of unit squares, two triangles each, counter-clockwise.
Tris strip_triangles() {
  // Vertices: bottom row 0..3, top row 4..7.
  return {{0, 1, 5}, {0, 5, 4}, {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}};
}

Uvs strip_uvs() {
  Uvs uv;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) uv.emplace_back(x, y);
  return uv;
}

TEST(Injectivity, CounterClockwiseTrianglesAreNotFlipped) {
  EXPECT_EQ(flipped_triangles(strip_triangles(), strip_uvs()), 0);
}

TEST(Injectivity, MirroredAndCollinearTrianglesCountAsFlipped) {
  Uvs uv = strip_uvs();
  uv[6] = {2, 0.5};                                           // still counter-clockwise
  EXPECT_EQ(flipped_triangles(strip_triangles(), uv), 0);
  uv[6] = {1.5, 0};                                           // {1,2,6} collinear, {1,6,5} and {2,7,6} still fine
  EXPECT_EQ(flipped_triangles(strip_triangles(), uv), 1);
  uv[6] = {1.5, -1};                                          // {1,2,6} clockwise now
  EXPECT_GE(flipped_triangles(strip_triangles(), uv), 1);
}

TEST(Injectivity, StripIsADiskAndAnAnnulusOrBowtieIsNot) {
  EXPECT_TRUE(is_disk(strip_triangles(), 8));
  // Closing the strip into a ring (vertex 3 = 0, 7 = 4) makes an annulus: χ = 0.
  Tris ring = strip_triangles();
  for (auto& t : ring)
    for (int& v : t) v = v == 3 ? 0 : v == 7 ? 4 : v;
  EXPECT_FALSE(is_disk(ring, 8));
  // Two triangles sharing only vertex 0.
  EXPECT_FALSE(is_disk({{0, 1, 2}, {0, 3, 4}}, 5));
}

TEST(Injectivity, FoldedStripOverlapsItselfAndFlatStripDoesNot) {
  EXPECT_FALSE(overlaps_itself(strip_triangles(), strip_uvs()));
  // An annular strip wound 1.5 turns: every triangle counter-clockwise, but
  // the second lap lies on the first.
  Tris spiral;
  Uvs uv;
  const int n = 12;  // a strip wound 1.5 times around the origin
  for (int i = 0; i <= n; ++i) {
    const double a = 3 * 3.14159265358979 * i / n;
    uv.emplace_back(std::cos(a), std::sin(a));
    uv.emplace_back(2 * std::cos(a), 2 * std::sin(a));
  }
  for (int i = 0; i < n; ++i) {
    spiral.push_back({2 * i, 2 * i + 1, 2 * i + 3});
    spiral.push_back({2 * i, 2 * i + 3, 2 * i + 2});
  }
  ASSERT_EQ(flipped_triangles(spiral, uv), 0);
  EXPECT_TRUE(overlaps_itself(spiral, uv));
}

TEST(Injectivity, OverlappingTrianglesSeesInteriorsOnly) {
  const std::vector<Eigen::Vector2d> uv{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 0}, {0.2, 0.1}, {0.9, 0.1}, {0.9, 0.8}};
  // Two halves of a square share an edge; a third triangle touches a corner only.
  EXPECT_EQ(overlapping_triangles({{0, 1, 2}, {0, 2, 3}, {1, 4, 2}}, uv), (std::array<int, 2>{-1, -1}));
  // A triangle inside another (no shared vertex), and one crossing a neighbour's edge.
  EXPECT_EQ(overlapping_triangles({{0, 1, 2}, {5, 6, 7}}, uv), (std::array<int, 2>{0, 1}));
  EXPECT_EQ(overlapping_triangles({{0, 2, 3}, {0, 1, 2}, {0, 4, 3}}, uv), (std::array<int, 2>{0, 2}));
  // The same triangle twice (a soup) overlaps itself.
  EXPECT_EQ(overlapping_triangles({{0, 1, 2}, {0, 1, 2}}, uv), (std::array<int, 2>{0, 1}));
}

}  // namespace
}  // namespace lm::atlas
