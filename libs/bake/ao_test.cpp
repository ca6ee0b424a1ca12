#include "bake/ao.h"

#include <cmath>

#include <gtest/gtest.h>

#include "bake/bake.h"
#include "bake/test_scenes.h"

namespace lm::bake {
namespace {

BakeOptions ao_options(int resolution, int samples) {
  BakeOptions options;
  options.effect = Effect::Ao;
  options.resolution = resolution;
  options.samples = samples;
  return options;
}

TEST(Ao, OpenPlaneIsFullyUnoccluded) {
  lm::scene::Scene scene;
  test::add_plane(scene, 2.0, 0.0, test::add_material(scene, Vector3d(1, 1, 1)));
  const BakeResult r = bake(prepare(scene, "t"), ao_options(16, 32), "t");
  for (int c = 0; c < 3; ++c) {
    for (float v : r.lightmap.channels[std::size_t(c)].texels) EXPECT_EQ(v, 1.0f);
  }
}

TEST(Ao, InsideAClosedBoxIsFullyOccluded) {
  lm::scene::Scene scene;
  test::add_box(scene, Vector3d(-1, -1, 0), Vector3d(1, 1, 2), test::add_material(scene, Vector3d(1, 1, 1)), true, true);
  const BakeResult r = bake(prepare(scene, "t"), ao_options(48, 32), "t");
  EXPECT_GT(r.stats.texels_covered, 1000u);
  EXPECT_EQ(r.stats.texels_invalid, 0u);  // inward faces: no back faces seen
  for (std::size_t i = 0; i < r.lightmap.texel_count(); ++i) {
    if (r.lightmap.channels[3].texels[i] > 0) {
      EXPECT_EQ(r.lightmap.channels[0].texels[i], 0.0f) << i;
    }
  }
}

// Under a square ceiling of half-side a at height 1, the cosine-weighted
// fraction of directions that escape is 1 − F, F the view factor of the
// square (π·F = the rectangle formula at unit radiance); a distance shorter
// than the gap sees nothing.
TEST(Ao, CeilingOccludesItsViewFactorWithinTheDistance) {
  lm::scene::Scene scene;
  const int m = test::add_material(scene, Vector3d(1, 1, 1));
  test::add_plane(scene, 0.2, 0.0, m);
  test::add_quad(scene, -2, 2, -2, 2, 1.0, m, true);
  const BakeScene prepared = prepare(scene, "t");
  SurfacePoint p;  // the centre of the floor
  std::uint64_t rays = 0;
  double mean = 0;
  const int points = 64;
  std::vector<SurfacePoint> centre(points, p);
  std::vector<std::uint64_t> keys(points);
  for (int i = 0; i < points; ++i) keys[std::size_t(i)] = std::uint64_t(i);
  for (double a : ambient_occlusion(*prepared.trace, centre, keys, 1, {256, 0.0}, rays)) mean += a / points;
  const double F = test::rectangle_irradiance(1.0, -2, 2, -2, 2, 1.0, 0, 0) / M_PI;
  // 64 × 256 stratified binary samples: the standard error is below 0.002.
  EXPECT_NEAR(mean, 1 - F, 0.006);
  const auto short_reach = ambient_occlusion(*prepared.trace, centre, keys, 1, {256, 0.9}, rays);
  for (double a : short_reach) EXPECT_EQ(a, 1.0);
}

}  // namespace
}  // namespace lm::bake
