#include "bake/rasterize.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "bake/test_scenes.h"
#include "core/random.h"
#include "warp/warp_grid.h"

namespace lm::bake {
namespace {

using Eigen::Vector2d;

// Area of triangle ∩ texel square by Sutherland–Hodgman: an independent overlap measure.
double overlap_area(std::vector<Vector2d> poly, int x, int y) {
  const double bounds[4] = {double(x), double(x + 1), double(y), double(y + 1)};
  for (int side = 0; side < 4; ++side) {
    std::vector<Vector2d> out;
    auto inside = [&](const Vector2d& p) {
      const double c = side < 2 ? p.x() : p.y();
      return side % 2 == 0 ? c >= bounds[side] : c <= bounds[side];
    };
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
      if (inside(a)) out.push_back(a);
      if (inside(a) != inside(b)) {
        const int k = side < 2 ? 0 : 1;
        const double t = (bounds[side] - a[k]) / (b[k] - a[k]);
        out.push_back(a + t * (b - a));
      }
    }
    poly = out;
    if (poly.empty()) return 0;
  }
  double area = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    area += a.x() * b.y() - a.y() * b.x();
  }
  return std::abs(area) / 2;
}

TEST(Rasterize, CoversExactlyTheTexelsATriangleOverlaps) {
  Rng rng(3, 0);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector2d a(rng.uniform() * 16, rng.uniform() * 16), b(rng.uniform() * 16, rng.uniform() * 16),
        c(rng.uniform() * 16, rng.uniform() * 16);
    for (int y = 0; y < 16; ++y) {
      for (int x = 0; x < 16; ++x) {
        const double area = overlap_area({a, b, c}, x, y);
        if (area > 1e-9) {
          EXPECT_TRUE(triangle_overlaps_texel(a, b, c, x, y)) << trial << " " << x << "," << y;
        } else if (area == 0.0) {
          EXPECT_FALSE(triangle_overlaps_texel(a, b, c, x, y)) << trial << " " << x << "," << y;
        }
      }
    }
  }
}

TEST(Rasterize, ScanlineSpansAgreeWithTheExactTestOnEveryTexel) {
  Rng rng(5, 0);
  for (int trial = 0; trial < 40; ++trial) {
    lm::scene::Scene scene;
    const int m = test::add_material(scene, Vector3d(1, 1, 1));
    std::vector<Vector2d> uv;
    for (int k = 0; k < 3; ++k) uv.emplace_back(rng.uniform(), rng.uniform());
    if (trial % 4 == 0) uv[2] = Vector2d(uv[1].x(), uv[0].y());  // axis-aligned edges on texel lines
    test::add_mesh(scene, {{uv[0].x(), uv[0].y(), 0}, {uv[1].x(), uv[1].y(), 0}, {uv[2].x(), uv[2].y(), 0}},
                   {{0, 1, 2}}, uv, m);
    const Geometry g = flatten_scene(scene, "t");
    if (!g.receiver[0]) continue;
    const TexelCover cover = rasterize(g, 16, 16);
    for (int y = 0; y < 16; ++y) {
      for (int x = 0; x < 16; ++x) {
        const bool exact = triangle_overlaps_texel(uv[0] * 16, uv[1] * 16, uv[2] * 16, x, y);
        EXPECT_EQ(cover.is_covered(y * 16 + x), exact) << trial << " " << x << "," << y;
      }
    }
  }
}

TEST(Rasterize, ThinSliverStillGetsEveryTexelItCrosses) {
  // A needle from texel (0, 0) to texel (9, 0), far thinner than a texel.
  const Vector2d a(0.5, 0.5), b(9.5, 0.5), c(9.5, 0.5001);
  for (int x = 0; x < 10; ++x) EXPECT_TRUE(triangle_overlaps_texel(a, b, c, x, 0)) << x;
  EXPECT_FALSE(triangle_overlaps_texel(a, b, c, 10, 0));
  EXPECT_FALSE(triangle_overlaps_texel(a, b, c, 3, 1));
}

// One triangle whose UVs are its world (x, y), legs 0.9 long: the diagonal
// x + y = 0.9 crosses texels of an 8² map.
Geometry diagonal_triangle() {
  lm::scene::Scene scene;
  const int m = test::add_material(scene, Vector3d(1, 1, 1));
  test::add_mesh(scene, {{0, 0, 0}, {0.9, 0, 0}, {0, 0.9, 0}}, {{0, 1, 2}}, {{0, 0}, {0.9, 0}, {0, 0.9}}, m);
  return flatten_scene(scene, "test");
}

// A fan of 12 triangles about the middle of the atlas and a needle from
// corner to corner (its box is the whole lightmap), UVs = world (x, y).
Geometry fan_and_needle() {
  lm::scene::Scene scene;
  const int m = test::add_material(scene, Vector3d(1, 1, 1));
  std::vector<Vector3d> V{{0.5, 0.5, 0}};
  std::vector<Eigen::Vector3i> F;
  for (int k = 0; k < 12; ++k) {
    V.emplace_back(0.5 + 0.4 * std::cos(k * M_PI / 6), 0.5 + 0.4 * std::sin(k * M_PI / 6), 0);
    F.emplace_back(0, 1 + k, 1 + (k + 1) % 12);
  }
  V.insert(V.end(), {{0.02, 0.03, 0}, {0.97, 0.95, 0}, {0.97, 0.953, 0}});
  F.emplace_back(13, 14, 15);
  std::vector<Vector2d> UV;
  for (const Vector3d& v : V) UV.push_back(v.head<2>());
  test::add_mesh(scene, V, F, UV, m);
  return flatten_scene(scene, "test");
}

TEST(Rasterize, WarpedCoverHoldsEveryTexelATriangleImageReachesOnceInOrder) {
  const Geometry g = fan_and_needle();
  const warp::WarpGrid warp = warp::warp_from_function(16, 16, [](const Vector2d& p) {
    const double bump = std::sin(M_PI * p.x()) * std::sin(M_PI * p.y());
    return Vector2d(p.x() + 0.06 * bump * std::cos(5 * p.y()), p.y() + 0.06 * bump * std::sin(4 * p.x()));
  });
  warp::validate_warp(warp, "swirl");
  const TexelCover cover = rasterize(g, 64, 64, warp);
  for (int texel = 0; texel < cover.texel_count(); ++texel) {
    const auto [first, last] = cover.triangles_of(texel);
    for (const int* t = first; t != last && t + 1 != last; ++t) EXPECT_LT(t[0], t[1]) << texel;
  }
  // Points spread over each triangle, as the warp moves them, land in texels that list it.
  for (int t = 0; t < g.triangle_count(); ++t) {
    for (int a = 0; a < 60; ++a)
      for (int b = 0; a + b < 60; ++b) {
        const Vector2d uv = g.uv(t, (a + 1.0 / 3) / 61, (b + 1.0 / 3) / 61);
        const Vector2d p = warp.map(uv) * 64;
        const int texel = int(std::floor(p.y())) * 64 + int(std::floor(p.x()));
        const auto [first, last] = cover.triangles_of(texel);
        EXPECT_NE(std::find(first, last, t), last) << "triangle " << t << " at " << p.transpose();
      }
  }
}

TEST(Rasterize, SamplePointIsTheTexelCentreInsideElseTheNearestPointOfTheTriangle) {
  const Geometry g = diagonal_triangle();
  const TexelCover cover = rasterize(g, 8, 8);
  int covered = 0;
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      const int texel = y * 8 + x;
      covered += cover.is_covered(texel);
      EXPECT_EQ(cover.is_covered(texel), x + y <= 7) << x << "," << y;  // the diagonal is x + y = 7.2 texels
      if (!cover.is_covered(texel)) continue;
      const Vector2d centre((x + 0.5) / 8, (y + 0.5) / 8);
      const SurfacePoint sp = surface_point(g, cover, texel, centre, /*inset=*/0.0);
      if (centre.sum() <= 0.9) {
        EXPECT_NEAR((sp.p.head<2>() - centre).norm(), 0.0, 1e-12);
      } else {  // the nearest point lies on the diagonal, straight across from the centre
        const Vector2d expected = centre - Vector2d(0.5, 0.5) * (centre.sum() - 0.9);
        EXPECT_NEAR((sp.p.head<2>() - expected).norm(), 0.0, 1e-12);
      }
    }
  }
  EXPECT_EQ(covered, 36);
}

TEST(Rasterize, SamplePointOutsideEveryTriangleMovesTheInsetTowardsTheCentroid) {
  const Geometry g = diagonal_triangle();
  const TexelCover cover = rasterize(g, 8, 8);
  const Vector2d centroid(0.3, 0.3);
  constexpr double kInset = 0.01;
  int outside = 0;
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8 - y; ++x) {
      const Vector2d centre((x + 0.5) / 8, (y + 0.5) / 8);
      if (centre.sum() <= 0.9) continue;
      ++outside;
      // The nearest point on the diagonal (as above), then kInset metres along the line to the centroid.
      const Vector2d nearest = centre - Vector2d(0.5, 0.5) * (centre.sum() - 0.9);
      const Vector2d expected = nearest + kInset * (centroid - nearest).normalized();
      const SurfacePoint sp = surface_point(g, cover, y * 8 + x, centre, kInset);
      EXPECT_NEAR((sp.p.head<2>() - expected).norm(), 0.0, 1e-12) << x << "," << y;
      EXPECT_LT(sp.p.x() + sp.p.y(), 0.9 - 1e-3) << x << "," << y;  // strictly inside, off the border
    }
  }
  EXPECT_EQ(outside, 8);  // the texels the diagonal x + y = 7.2 texels cuts short of their centre
}

}  // namespace
}  // namespace lm::bake
