#include "bake/direct.h"

#include <cmath>

#include <gtest/gtest.h>

#include "bake/bake.h"
#include "bake/test_scenes.h"

namespace lm::bake {
namespace {

using lm::scene::LightType;
using lm::scene::PunctualLight;
using test::texel_world;

constexpr double kSize = 4.0;  // receiver plane side, metres
constexpr int kRes = 32;

lm::scene::Scene plane_scene() {
  lm::scene::Scene scene;
  test::add_plane(scene, kSize, 0.0, test::add_material(scene, Vector3d(0.8, 0.8, 0.8)));
  return scene;
}

BakeResult bake_scene(const lm::scene::Scene& scene, BakeOptions options) {
  const BakeScene prepared = prepare(scene, "test.gltf");
  if (options.resolution == 0) options.resolution = kRes;
  return bake(prepared, options, "test.gltf");
}

double texel(const BakeResult& r, int x, int y) { return r.lightmap.at(0, x, y); }

TEST(Direct, PointLightAbovePlaneFollowsInverseSquareCosine) {
  lm::scene::Scene scene = plane_scene();
  PunctualLight light;
  light.position = {0.3, -0.2, 2.0};
  light.intensity = 100;
  scene.lights.push_back(light);
  const BakeResult r = bake_scene(scene, {});
  for (int y = 0; y < kRes; ++y) {
    for (int x = 0; x < kRes; ++x) {
      const Vector3d p(texel_world(x, kRes, kSize), texel_world(y, kRes, kSize), 0);
      const double d = (light.position - p).norm();
      const double expected = 100 * 2.0 / (d * d * d);  // I cosθ / d², cosθ = h / d
      EXPECT_NEAR(texel(r, x, y) / expected, 1.0, 1e-5) << x << "," << y;
    }
  }
  EXPECT_EQ(r.stats.texels_covered, std::uint64_t(kRes * kRes));
}

TEST(Direct, SpotLightFollowsTheKhrConeFalloff) {
  lm::scene::Scene scene = plane_scene();
  PunctualLight spot;
  spot.type = LightType::Spot;
  spot.position = {0, 0, 1.5};
  spot.direction = {0, 0, -1};
  spot.intensity = 80;
  spot.inner_cone_angle = 0.3;
  spot.outer_cone_angle = 0.7;
  scene.lights.push_back(spot);
  const BakeResult r = bake_scene(scene, {});
  int inside = 0, between = 0, outside = 0;
  for (int y = 0; y < kRes; ++y) {
    for (int x = 0; x < kRes; ++x) {
      const Vector3d p(texel_world(x, kRes, kSize), texel_world(y, kRes, kSize), 0);
      const double d = (spot.position - p).norm();
      const double angle = std::acos(1.5 / d);
      // KHR_lights_punctual's reference: saturate(cd·scale + offset)², by hand.
      const double scale = 1 / (std::cos(0.3) - std::cos(0.7));
      double a = std::clamp((std::cos(angle) - std::cos(0.7)) * scale, 0.0, 1.0);
      a *= a;
      const double expected = 80 * a * (1.5 / d) / (d * d);
      if (expected == 0) {
        EXPECT_EQ(texel(r, x, y), 0.0f);
        ++outside;
      } else {
        EXPECT_NEAR(texel(r, x, y) / expected, 1.0, 1e-5) << x << "," << y;
        if (a == 1) {
          ++inside;
        } else {
          ++between;
        }
      }
    }
  }
  EXPECT_GT(inside, 10);
  EXPECT_GT(between, 10);
  EXPECT_GT(outside, 10);
}

TEST(Direct, DirectionalLightAtAnAngleGivesLuxTimesCosine) {
  lm::scene::Scene scene = plane_scene();
  PunctualLight sun;
  sun.type = LightType::Directional;
  sun.direction = Vector3d(std::sin(M_PI / 6), 0.0, -std::cos(M_PI / 6));
  sun.intensity = 1000;
  scene.lights.push_back(sun);
  const BakeResult r = bake_scene(scene, {});
  for (int y = 0; y < kRes; ++y) {
    for (int x = 0; x < kRes; ++x) EXPECT_NEAR(texel(r, x, y) / (1000 * std::cos(M_PI / 6)), 1.0, 1e-6);
  }
}

TEST(Direct, RangeCutsThePointLightOff) {
  lm::scene::Scene scene = plane_scene();
  PunctualLight light;
  light.position = {0, 0, 1};
  light.intensity = 10;
  light.range = 2.0;
  scene.lights.push_back(light);
  const BakeResult r = bake_scene(scene, {});
  for (int y = 0; y < kRes; ++y) {
    for (int x = 0; x < kRes; ++x) {
      const Vector3d p(texel_world(x, kRes, kSize), texel_world(y, kRes, kSize), 0);
      const double d = (light.position - p).norm();
      const double window = std::clamp(1 - std::pow(d / 2.0, 4), 0.0, 1.0);
      EXPECT_NEAR(texel(r, x, y), 10 * window * (1 / d) / (d * d), 1e-5) << x << "," << y;
    }
  }
}

// A square emitter of side 1 at height 1, facing down: every texel against the
// closed-form irradiance of a parallel rectangle (no shadows: noise-free).
TEST(Direct, SquareAreaLightMatchesTheClosedForm) {
  lm::scene::Scene scene = plane_scene();
  test::add_quad(scene, -0.5, 0.5, -0.5, 0.5, 1.0, test::add_material(scene, Vector3d::Zero(), Vector3d(5, 5, 5)), true);
  const BakeResult r = bake_scene(scene, {});
  for (int y = 0; y < kRes; ++y) {
    for (int x = 0; x < kRes; ++x) {
      const double px = texel_world(x, kRes, kSize), py = texel_world(y, kRes, kSize);
      const double expected = test::rectangle_irradiance(5, -0.5, 0.5, -0.5, 0.5, 1.0, px, py);
      EXPECT_NEAR(texel(r, x, y) / expected, 1.0, 1e-5) << x << "," << y;
    }
  }
  EXPECT_EQ(r.stats.penumbra_points, 0u);  // nothing blocks: every texel exits after its first samples
}

// A red and a blue emitter side by side, nothing in the way, one sample per
// point: the sample picks one of the four emitter triangles, yet a point that
// every sample sees gets the exact irradiance of both colours (the ratio
// estimator's visibility is 1 whatever the picked light emits).
TEST(Direct, UnblockedPointsGetEveryEmitterColourExactlyFromOneSample) {
  lm::scene::Scene scene = plane_scene();
  test::add_quad(scene, -0.5, 0.0, -0.5, 0.5, 1.0, test::add_material(scene, Vector3d::Zero(), Vector3d(5, 0, 0)), true);
  test::add_quad(scene, 0.0, 0.5, -0.5, 0.5, 1.0, test::add_material(scene, Vector3d::Zero(), Vector3d(0, 0, 5)), true);
  BakeOptions options;
  options.samples = 1;
  const BakeResult r = bake_scene(scene, options);
  for (int y = 0; y < kRes; ++y) {
    for (int x = 0; x < kRes; ++x) {
      const double px = texel_world(x, kRes, kSize), py = texel_world(y, kRes, kSize);
      const double red = test::rectangle_irradiance(5, -0.5, 0.0, -0.5, 0.5, 1.0, px, py);
      const double blue = test::rectangle_irradiance(5, 0.0, 0.5, -0.5, 0.5, 1.0, px, py);
      EXPECT_NEAR(r.lightmap.at(0, x, y) / red, 1.0, 1e-5) << x << "," << y;
      EXPECT_EQ(r.lightmap.at(1, x, y), 0.0f) << x << "," << y;
      EXPECT_NEAR(r.lightmap.at(2, x, y) / blue, 1.0, 1e-5) << x << "," << y;
    }
  }
}

// A point light at height 4 and a blocker x < 0.3 at height 2 (facing the
// floor): the shadow edge falls at x = 0.6. Every texel is lit or dark by
// where its centre lies, so the edge is placed to within half a texel.
TEST(Direct, HardShadowEdgeLiesWithinHalfATexel) {
  lm::scene::Scene scene = plane_scene();
  test::add_quad(scene, -10, 0.3, -10, 10, 2.0, test::add_material(scene, Vector3d(0.5, 0.5, 0.5)), true);
  PunctualLight light;
  light.position = {0, 0, 4};
  light.intensity = 100;
  scene.lights.push_back(light);
  const int res = 64;
  BakeOptions options;
  options.resolution = res;
  const BakeResult r = bake_scene(scene, options);
  const double half_texel = 0.5 * kSize / res;
  for (int y = 0; y < res; ++y) {
    for (int x = 0; x < res; ++x) {
      const double px = texel_world(x, res, kSize);
      const bool lit = texel(r, x, y) > 0;
      if (px < 0.6 - half_texel) {
        EXPECT_FALSE(lit) << x << "," << y;
      } else if (px > 0.6 + half_texel) {
        EXPECT_TRUE(lit) << x << "," << y;
      }
    }
  }
}

// Square light [-0.5, 0.5]² at height 2, blocker x < 0 at height 1: the point
// (x, y, 0) sees the part lx > −x of the light, so its irradiance is the
// rectangle formula on [clamp(−x), 0.5] × [−0.5, 0.5].
struct Penumbra {
  lm::scene::Scene scene;
  double expected(double x, double y) const {
    const double cut = std::clamp(-x, -0.5, 0.5);
    return test::rectangle_irradiance(10, cut, 0.5, -0.5, 0.5, 2.0, x, y);
  }
  Penumbra() {
    scene = plane_scene();
    test::add_quad(scene, -0.5, 0.5, -0.5, 0.5, 2.0, test::add_material(scene, Vector3d::Zero(), Vector3d(10, 10, 10)), true);
    test::add_quad(scene, -10, 0.0, -10, 10, 1.0, test::add_material(scene, Vector3d(0.5, 0.5, 0.5)), true);
  }
};

// RMS error over penumbra texels (|x| < 0.45, |y| ≤ 1) of the baked value
// baked(x, y) against expected(px, py), relative to the unshadowed
// irradiance open(px, py) of each texel (the penumbra's dark end would
// otherwise divide by ~0).
template <class Baked, class Expected, class Open>
double penumbra_rms(int res, Baked&& baked, Expected&& expected, Open&& open) {
  double sum = 0;
  int count = 0;
  for (int y = 0; y < res; ++y) {
    for (int x = 0; x < res; ++x) {
      const double px = texel_world(x, res, kSize), py = texel_world(y, res, kSize);
      if (std::abs(px) >= 0.45 || std::abs(py) > 1.0) continue;
      const double e = (baked(x, y) - expected(px, py)) / open(px, py);
      sum += e * e;
      ++count;
    }
  }
  return std::sqrt(sum / count);
}

double penumbra_error(const Penumbra& setup, const BakeResult& r, int res) {
  return penumbra_rms(
      res, [&](int x, int y) { return texel(r, x, y); }, [&](double px, double py) { return setup.expected(px, py); },
      [](double px, double py) { return test::rectangle_irradiance(10, -0.5, 0.5, -0.5, 0.5, 2.0, px, py); });
}

TEST(Direct, SoftShadowConvergesToTheClosedFormAtLeastAsFastAsOneOverRootN) {
  const Penumbra setup;
  const BakeScene prepared = prepare(setup.scene, "test.gltf");
  const int res = 64;
  std::vector<double> errors;
  for (int samples : {16, 64, 256}) {
    BakeOptions options;
    options.resolution = res;
    options.samples = samples;
    options.early_exit_samples = 0;
    errors.push_back(penumbra_error(setup, bake(prepared, options, "t"), res));
  }
  // Quadrupling the samples halves the error of plain Monte Carlo; the
  // stratified samples may do better, never worse (10% statistical slack).
  EXPECT_LT(errors[1] / errors[0], 0.55) << errors[0] << " " << errors[1];
  EXPECT_LT(errors[2] / errors[1], 0.55) << errors[1] << " " << errors[2];
  EXPECT_GT(errors[2] / errors[1], 0.1);  // still Monte Carlo: not exact
  EXPECT_LT(errors[2], 0.02);
}

// A red emitter [-0.5, 0] and a blue one [0, 0.5] (× [-0.5, 0.5], height 2)
// behind the blocker x < 0 at height 1: the point (x, y, 0) sees the part
// lx > −x of each, so each channel has its own rectangle formula. Four
// emitter triangles share the power pick (the four-light case of the
// sample lanes, whose lights are told apart per lane): a lane given another
// light's edges or offset would bias a channel far beyond the tolerance.
TEST(Direct, TwoColouredEmittersEachCastTheirOwnPenumbra) {
  lm::scene::Scene scene = plane_scene();
  test::add_quad(scene, -0.5, 0.0, -0.5, 0.5, 2.0, test::add_material(scene, Vector3d::Zero(), Vector3d(10, 0, 0)), true);
  test::add_quad(scene, 0.0, 0.5, -0.5, 0.5, 2.0, test::add_material(scene, Vector3d::Zero(), Vector3d(0, 0, 10)), true);
  test::add_quad(scene, -10, 0.0, -10, 10, 1.0, test::add_material(scene, Vector3d(0.5, 0.5, 0.5)), true);
  const int res = 64;
  BakeOptions options;
  options.resolution = res;
  options.samples = 256;
  options.early_exit_samples = 0;
  const BakeResult r = bake_scene(scene, options);
  const double lows[2] = {-0.5, 0.0};  // red, blue
  for (int light = 0; light < 2; ++light) {
    const double lo = lows[light], hi = lo + 0.5;
    const double error = penumbra_rms(
        res, [&](int x, int y) { return double(r.lightmap.at(light == 0 ? 0 : 2, x, y)); },
        [&](double px, double py) { return test::rectangle_irradiance(10, std::clamp(-px, lo, hi), hi, -0.5, 0.5, 2.0, px, py); },
        [&](double px, double py) { return test::rectangle_irradiance(10, lo, hi, -0.5, 0.5, 2.0, px, py); });
    EXPECT_LT(error, 0.02) << (light == 0 ? "red" : "blue");
  }
}

TEST(Direct, EarlyExitKeepsLitAndShadowedTexelsExactAndSkipsTheirRays) {
  const Penumbra setup;
  const BakeScene prepared = prepare(setup.scene, "test.gltf");
  const int res = 64;
  BakeOptions options;
  options.resolution = res;
  options.samples = 64;
  const BakeResult fast = bake(prepared, options, "t");
  options.early_exit_samples = 0;
  const BakeResult full = bake(prepared, options, "t");
  EXPECT_LT(fast.stats.rays_shadow, full.stats.rays_shadow * 3 / 4);
  EXPECT_GT(fast.stats.early_exits, 0u);
  for (int y = 0; y < res; ++y) {
    for (int x = 0; x < res; ++x) {
      const double px = texel_world(x, res, kSize), py = texel_world(y, res, kSize);
      if (std::abs(px) < 0.55) continue;  // penumbra and its margin
      EXPECT_NEAR(texel(fast, x, y), setup.expected(px, py), 1e-5 * (1 + setup.expected(px, py))) << x << "," << y;
    }
  }
  // The early exit misses penumbra texels whose first 32 samples all agree,
  // mostly at the dark end: bounded, not free.
  EXPECT_LT(penumbra_error(setup, fast, res), 2 * penumbra_error(setup, full, res) + 0.01);
}

TEST(Direct, PointwiseIrradianceMatchesTheBakedTexel) {
  lm::scene::Scene scene = plane_scene();
  PunctualLight light;
  light.position = {0, 0, 2};
  light.intensity = 40;
  scene.lights.push_back(light);
  const BakeScene prepared = prepare(scene, "t");
  SurfacePoint p;
  p.p = {0.5, 0.25, 0};
  DirectStats stats;
  const auto E = direct_irradiance(prepared.lights, *prepared.trace, {p}, {0}, 0, {}, stats);
  const double d2 = 0.25 + 0.0625 + 4;
  EXPECT_NEAR(E[0].x(), 40 * (2 / std::sqrt(d2)) / d2, 1e-9);
  EXPECT_EQ(stats.rays, 1u);
}

}  // namespace
}  // namespace lm::bake
