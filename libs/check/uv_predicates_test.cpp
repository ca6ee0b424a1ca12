#include "check/uv_predicates.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/intersections.h>
#include <gtest/gtest.h>

namespace lm::check {
namespace {

UvTriangle tri(double a, double b, double c, double d, double e, double f) {
  return UvTriangle{Uv(a, b), Uv(c, d), Uv(e, f)};
}

// Independent reference: the exact area of the intersection of the two
// triangles, with exact constructions (Epeck), is positive.
bool reference_overlap(const UvTriangle& a, const UvTriangle& b) {
  using K = CGAL::Exact_predicates_exact_constructions_kernel;
  auto to_k = [](const UvTriangle& t) {
    return K::Triangle_2(K::Point_2(t[0].x(), t[0].y()), K::Point_2(t[1].x(), t[1].y()),
                         K::Point_2(t[2].x(), t[2].y()));
  };
  const K::Triangle_2 ta = to_k(a), tb = to_k(b);
  if (ta.is_degenerate() || tb.is_degenerate()) return false;
  const auto result = CGAL::intersection(ta, tb);
  if (!result) return false;
  if (const auto* t = boost::get<K::Triangle_2>(&*result)) return !t->is_degenerate();
  if (const auto* poly = boost::get<std::vector<K::Point_2>>(&*result)) {
    return CGAL::Polygon_2<K>(poly->begin(), poly->end()).area() != 0;
  }
  return false;  // a point or a segment
}

TEST(Orientation, SignFollowsWindingInTheUvPlane) {
  EXPECT_EQ(orientation(tri(0, 0, 1, 0, 0, 1)), 1);
  EXPECT_EQ(orientation(tri(0, 0, 0, 1, 1, 0)), -1);
  EXPECT_EQ(orientation(tri(0, 0, 0.5, 0.5, 1, 1)), 0);
}

TEST(Orientation, NearlyCollinearTriangleIsDecidedExactly) {
  // Kettner et al.'s classic: (0.5, 0.5), (12, 12), (24, 24) are collinear
  // exactly, and moving the last point by one ulp makes a left turn.
  EXPECT_EQ(orientation(tri(0.5, 0.5, 12, 12, 24, 24)), 0);
  EXPECT_EQ(orientation(tri(0.5, 0.5, 12, 12, 24, std::nextafter(24.0, 25.0))), 1);
  EXPECT_EQ(orientation(tri(0, 0, 1, 1e-300, 2, 0)), -1);
}

TEST(InteriorsOverlap, SharedEdgeAndSharedVertexAreNotOverlaps) {
  EXPECT_FALSE(interiors_overlap(tri(0, 0, 1, 0, 1, 1), tri(0, 0, 1, 1, 0, 1)));
  EXPECT_FALSE(interiors_overlap(tri(0, 0, 1, 0, 1, 1), tri(1, 1, 2, 1, 2, 2)));
  EXPECT_TRUE(interiors_overlap(tri(0, 0, 2, 0, 0, 2), tri(1, 0, 3, 0, 3, 2)));
}

TEST(InteriorsOverlap, FoldedNeighbourNestedAndStarOverlap) {
  // Across the shared edge (0,0)-(1,1) the third vertex lands on the same side: a fold.
  EXPECT_TRUE(interiors_overlap(tri(0, 0, 1, 0, 1, 1), tri(0, 0, 1, 1, 0.9, 0.1)));
  EXPECT_TRUE(interiors_overlap(tri(0, 0, 4, 0, 0, 4), tri(1, 1, 2, 1, 1, 2)));
  EXPECT_TRUE(interiors_overlap(tri(0, 0, 2, 0, 1, 2), tri(0, 1.5, 1, -0.5, 2, 1.5)));
  EXPECT_TRUE(interiors_overlap(tri(0, 0, 1, 0, 0, 1), tri(0, 0, 0, 1, 1, 0)));  // same, either winding
}

TEST(InteriorsOverlap, TouchingAlongPartOfAnEdgeIsNotAnOverlap) {
  EXPECT_FALSE(interiors_overlap(tri(0, 0, 2, 0, 0, 2), tri(0.5, 0, 1.5, -1, 1.5, 0)));
  EXPECT_FALSE(interiors_overlap(tri(0, 0, 2, 0, 1, 1), tri(2, 0, 4, 0, 3, 1)));
}

TEST(InteriorsOverlap, AgreesWithExactIntersectionAreaOnRandomSnappedTriangles) {
  // Coordinates on a coarse lattice make touching, collinear and shared
  // vertices common: the cases a tolerance would get wrong.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(0, 4);
  int overlaps = 0;
  for (int n = 0; n < 3000; ++n) {
    UvTriangle a, b;
    for (auto& p : a) p = Uv(coord(rng) * 0.25, coord(rng) * 0.25);
    for (auto& p : b) p = Uv(coord(rng) * 0.25, coord(rng) * 0.25);
    const bool expected = reference_overlap(a, b);
    overlaps += expected;
    ASSERT_EQ(interiors_overlap(a, b), expected) << "pair " << n;
  }
  EXPECT_GT(overlaps, 300);  // the sample holds both outcomes
}

// Reference L∞ distance by brute force over points sampled densely on both boundaries.
double sampled_linf(const UvTriangle& a, const UvTriangle& b, double sx, double sy) {
  auto samples = [&](const UvTriangle& t) {
    std::vector<Uv> s;
    for (int e = 0; e < 3; ++e) {
      for (int k = 0; k < 400; ++k) {
        const Uv p = t[std::size_t(e)] + (t[std::size_t((e + 1) % 3)] - t[std::size_t(e)]) * (k / 400.0);
        s.emplace_back(p.x() * sx, p.y() * sy);
      }
    }
    return s;
  };
  const auto sa = samples(a), sb = samples(b);
  double best = std::numeric_limits<double>::infinity();
  for (const Uv& p : sa) {
    for (const Uv& q : sb) best = std::min(best, std::max(std::abs(p.x() - q.x()), std::abs(p.y() - q.y())));
  }
  return best;
}

TEST(LinfDistance, MatchesClosedFormsAndBruteForce) {
  // Side by side, 3 apart in u; scaled by 10 texels per unit.
  EXPECT_NEAR(linf_distance(tri(0, 0, 1, 0, 0, 1), tri(4, 0, 5, 0, 4, 1), 10, 10), 30.0, 1e-12);
  // Corner to corner on the diagonal: max(|du|, |dv|) = 1.
  EXPECT_NEAR(linf_distance(tri(0, 0, 1, 0, 1, 1), tri(2, 2, 3, 2, 3, 3), 1, 1), 1.0, 1e-12);
  // A vertex facing a slanted edge: the L∞ ball touches with its corner.
  EXPECT_NEAR(linf_distance(tri(0, 0, 2, 0, 0, 2), tri(2, 2, 3, 2, 2, 3), 1, 1), 1.0, 1e-12);
  EXPECT_EQ(linf_distance(tri(0, 0, 2, 0, 0, 2), tri(1, 0.5, 3, 0.5, 1, 3), 1, 1), 0.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(0, 1);
  for (int n = 0; n < 20; ++n) {
    UvTriangle a, b;
    for (auto& p : a) p = Uv(coord(rng), coord(rng));
    for (auto& p : b) p = Uv(coord(rng) + 1.2, coord(rng) + 0.3);
    // The sampling's spacing (edge length / 400, times 64 texels) bounds its excess.
    EXPECT_NEAR(linf_distance(a, b, 64, 32), sampled_linf(a, b, 64, 32), 64 * 1.5 / 400) << n;
    EXPECT_LE(linf_distance(a, b, 64, 32), sampled_linf(a, b, 64, 32) + 1e-9) << n;
  }
}

}  // namespace
}  // namespace lm::check
