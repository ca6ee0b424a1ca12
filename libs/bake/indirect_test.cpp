#include "bake/indirect.h"

#include <cmath>

#include <gtest/gtest.h>

#include "bake/bake.h"
#include "bake/test_scenes.h"

namespace lm::bake {
namespace {

// Floor z = 0 (albedo ρ, 4 m square) and ceiling z = 1 facing down, a
// point light of I cd at height 0.5 between them. One bounce onto the
// ceiling point c: E(c) = ∫ ρ/π · E_floor(x) · cosθ_c cosθ_x / r² dA, with
// E_floor(x) = I·0.5/d³ — integrated here by the midpoint rule.
double one_bounce_reference(double rho, double I, const Vector3d& c) {
  const int steps = 800;
  const double cell = 4.0 / steps;
  double sum = 0;
  for (int j = 0; j < steps; ++j) {
    for (int i = 0; i < steps; ++i) {
      const Vector3d x(-2 + (i + 0.5) * cell, -2 + (j + 0.5) * cell, 0);
      const double d = (Vector3d(0, 0, 0.5) - x).norm();
      const double floor_E = I * 0.5 / (d * d * d);
      const Vector3d w = c - x;
      const double r2 = w.squaredNorm();
      sum += rho / M_PI * floor_E * (w.z() * w.z() / r2) / r2 * cell * cell;
    }
  }
  return sum;
}

TEST(Indirect, OneBounceMatchesQuadratureOfTheLitFloor) {
  lm::scene::Scene scene;
  const double rho = 0.6;
  test::add_plane(scene, 4.0, 0.0, test::add_material(scene, Vector3d(rho, rho, rho)), false, false);
  test::add_plane(scene, 4.0, 1.0, test::add_material(scene, Vector3d(0.5, 0.5, 0.5)), true, true);
  lm::scene::PunctualLight light;
  light.position = {0, 0, 0.5};
  light.intensity = 10;
  scene.lights.push_back(light);
  const BakeScene prepared = prepare(scene, "t");
  std::vector<SurfacePoint> points;
  std::vector<std::uint64_t> keys;
  for (const Vector3d& c : {Vector3d(0, 0, 1), Vector3d(0.7, -0.4, 1)}) {
    SurfacePoint p;
    p.p = c;
    p.n = p.ng = Vector3d(0, 0, -1);
    for (int k = 0; k < 8; ++k) {
      points.push_back(p);
      keys.push_back(keys.size());
    }
  }
  std::uint64_t rays = 0;
  const auto E = indirect_irradiance(prepared.geometry, prepared.lights, *prepared.trace, points, keys, 3,
                                     {1024, 1}, rays);
  for (std::size_t group = 0; group < 2; ++group) {
    double mean = 0;
    for (std::size_t k = 0; k < 8; ++k) mean += E[group * 8 + k].x() / 8;
    const double expected = one_bounce_reference(rho, 10, points[group * 8].p);
    // 8192 stratified cosine paths with exact next-event estimation: ~0.3% noise.
    EXPECT_NEAR(mean / expected, 1.0, 0.015) << group;
  }
  EXPECT_GT(rays, 2u * 8 * 1024);
}

// Russian roulette after the first bounce keeps the estimate unbiased: at
// the centre (the brightest point, where spreading paths can only find less
// light) bounces 2 and 3 add at most ρ_c and ρ_c·ρ_f times the first.
TEST(Indirect, MoreBouncesAddAtMostTheAlbedoSeries) {
  lm::scene::Scene scene;
  test::add_plane(scene, 4.0, 0.0, test::add_material(scene, Vector3d(0.6, 0.6, 0.6)), false, false);
  test::add_plane(scene, 4.0, 1.0, test::add_material(scene, Vector3d(0.5, 0.5, 0.5)), true, true);
  lm::scene::PunctualLight light;
  light.position = {0, 0, 0.5};
  light.intensity = 10;
  scene.lights.push_back(light);
  BakeOptions options;
  options.effect = Effect::Indirect;
  options.resolution = 3;  // odd: the centre texel sits on the axis
  options.samples = 4096;
  options.bounces = 1;
  const BakeScene prepared = prepare(scene, "t");
  const double e1 = bake(prepared, options, "t").lightmap.at(0, 1, 1);
  options.bounces = 3;
  const double e3 = bake(prepared, options, "t").lightmap.at(0, 1, 1);
  EXPECT_GT(e1, 0.0);
  EXPECT_GT(e3, e1 * 1.2);
  EXPECT_LT(e3, e1 * (1 + 0.5 + 0.5 * 0.6) * 1.03);  // 3% for noise
}

}  // namespace
}  // namespace lm::bake
