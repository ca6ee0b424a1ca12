#include "bake/lights.h"

#include <cmath>

#include <gtest/gtest.h>

#include "bake/sampling.h"
#include "bake/test_scenes.h"

namespace lm::bake {
namespace {

using lm::scene::LightType;
using lm::scene::PunctualLight;

AreaLight triangle_light(const Vector3d& a, const Vector3d& b, const Vector3d& c, double L) {
  AreaLight light;
  light.p0 = a;
  light.p1 = b;
  light.p2 = c;
  const Vector3d cross = (b - a).cross(c - a);
  light.normal = cross.normalized();
  light.area = 0.5 * cross.norm();
  light.radiance = Vector3d(L, L, L);
  light.power = M_PI * L * light.area;
  return light;
}

// The square [x1, x2] × [y1, y2] at height h, facing down, as two triangles.
std::vector<AreaLight> square_light(double x1, double x2, double y1, double y2, double h, double L) {
  const Vector3d a(x1, y1, h), b(x2, y1, h), c(x2, y2, h), d(x1, y2, h);
  return {triangle_light(a, c, b, L), triangle_light(a, d, c, L)};
}

TEST(Lights, RangeAttenuationIsTheKhrWindowOverInverseSquare) {
  EXPECT_DOUBLE_EQ(range_attenuation(2.0, 0.0), 0.25);
  EXPECT_DOUBLE_EQ(range_attenuation(2.0, 4.0), (1.0 - 1.0 / 16.0) / 4.0);
  EXPECT_DOUBLE_EQ(range_attenuation(4.0, 4.0), 0.0);
  EXPECT_DOUBLE_EQ(range_attenuation(5.0, 4.0), 0.0);
}

TEST(Lights, SpotFalloffIsOneInsideZeroOutsideAndSmoothBetween) {
  const double inner = 0.2, outer = 0.5;
  EXPECT_DOUBLE_EQ(spot_attenuation(std::cos(0.1), inner, outer), 1.0);
  EXPECT_DOUBLE_EQ(spot_attenuation(std::cos(0.6), inner, outer), 0.0);
  // Hand evaluation of the spec's formula at 0.35 rad.
  const double t = (std::cos(0.35) - std::cos(outer)) / (std::cos(inner) - std::cos(outer));
  EXPECT_NEAR(spot_attenuation(std::cos(0.35), inner, outer), t * t, 1e-12);
}

TEST(Lights, PointLightGivesIntensityTimesCosineOverDistanceSquared) {
  PunctualLight light;
  light.position = {1, 0, 2};
  light.intensity = 50;
  const PunctualIncidence in = punctual_incidence(light, Vector3d::Zero(), Vector3d(0, 0, 1));
  const double d2 = 5.0, cos_theta = 2 / std::sqrt(5.0);
  EXPECT_NEAR(in.irradiance.x(), 50 * cos_theta / d2, 1e-12);
  EXPECT_NEAR(in.distance, std::sqrt(5.0), 1e-12);
  EXPECT_FALSE(punctual_incidence(light, Vector3d::Zero(), Vector3d(0, 0, -1)).reaches());
}

TEST(Lights, DirectionalLightGivesLuxTimesCosine) {
  PunctualLight light;
  light.type = LightType::Directional;
  light.intensity = 1000;
  light.direction = Vector3d(std::sin(0.5), 0, -std::cos(0.5));
  const PunctualIncidence in = punctual_incidence(light, Vector3d(7, 7, 7), Vector3d(0, 0, 1));
  EXPECT_NEAR(in.irradiance.y(), 1000 * std::cos(0.5), 1e-9);
  EXPECT_TRUE(std::isinf(in.distance));
}

TEST(Lights, SquareEmitterMatchesTheRectangleViewFactorFormula) {
  const auto lights = square_light(-0.5, 0.5, -0.25, 0.75, 1.5, 3.0);
  for (const Vector3d& p : {Vector3d(0, 0, 0), Vector3d(0.3, -0.2, 0), Vector3d(2, 1, 0), Vector3d(0.5, 0.75, 0)}) {
    double E = 0;
    for (const AreaLight& l : lights) E += area_irradiance(l, p, Vector3d(0, 0, 1)).x();
    const double expected = test::rectangle_irradiance(3.0, -0.5, 0.5, -0.25, 0.75, 1.5, p.x(), p.y());
    EXPECT_NEAR(E / expected, 1.0, 1e-9) << p.transpose();
  }
}

TEST(Lights, EmitterCloseAboveMatchesTheRectangleViewFactorFormula) {
  // 2 cm under the light the corners' directions are nearly horizontal: edges
  // subtend angles near 90° and, by a side, near 180°, so every branch of the
  // angle in Lambert's formula is taken.
  const auto lights = square_light(-0.5, 0.5, -0.25, 0.75, 0.02, 3.0);
  for (const Vector3d& p : {Vector3d(0, 0.25, 0), Vector3d(0.49, 0.25, 0), Vector3d(0.3, 0.74, 0),
                            Vector3d(-0.499, -0.249, 0), Vector3d(0.6, 0.8, 0)}) {
    double E = 0;
    for (const AreaLight& l : lights) E += area_irradiance(l, p, Vector3d(0, 0, 1)).x();
    const double expected = test::rectangle_irradiance(3.0, -0.5, 0.5, -0.25, 0.75, 0.02, p.x(), p.y());
    EXPECT_NEAR(E / expected, 1.0, 1e-9) << p.transpose();
  }
}

TEST(Lights, EmitterLightsOnlyItsFrontSide) {
  const auto lights = square_light(-0.5, 0.5, -0.5, 0.5, 1.0, 1.0);
  EXPECT_EQ(area_irradiance(lights[0], Vector3d(0, 0, 2), Vector3d(0, 0, -1)).x(), 0.0);
}

// A receiver tilted so that the emitter straddles its horizon: Lambert's
// formula on the clipped polygon against midpoint quadrature of
// ∫ L max(cosθ, 0) cosθ' / r² dA.
TEST(Lights, HorizonClippingMatchesQuadrature) {
  const auto lights = square_light(-1, 1, -1, 1, 1.0, 2.0);
  const Vector3d p(0.2, 0.1, 0), n = Vector3d(1, 0, 0.3).normalized();
  double analytic = 0;
  for (const AreaLight& l : lights) analytic += area_irradiance(l, p, n).x();
  const int steps = 1500;
  double quadrature = 0;
  const double cell = 2.0 / steps;
  for (int j = 0; j < steps; ++j) {
    for (int i = 0; i < steps; ++i) {
      const Vector3d y(-1 + (i + 0.5) * cell, -1 + (j + 0.5) * cell, 1.0);
      const Vector3d w = y - p;
      const double r2 = w.squaredNorm();
      const Vector3d d = w / std::sqrt(r2);
      quadrature += 2.0 * std::max(0.0, n.dot(d)) * d.z() / r2 * cell * cell;
    }
  }
  EXPECT_NEAR(analytic / quadrature, 1.0, 1e-4);
}

TEST(Lights, AreaSampleEstimatesAverageToTheExactIrradiance) {
  const AreaLight light = triangle_light({-1, -1, 1}, {1, 1, 1}, {1, -1, 1}, 1.0);
  const Vector3d p(0.3, 0.2, 0), n(0, 0, 1);
  const double exact = area_irradiance(light, p, n).x();
  const int count = 1 << 16;
  double sum = 0;
  for (int i = 0; i < count; ++i) sum += sample_area_light(light, sample_02(std::uint32_t(i), 0, 0), p, n).estimate.x();
  EXPECT_NEAR(sum / count / exact, 1.0, 1e-3);
}

TEST(Lights, PickerChoosesInProportionToPower) {
  LightSet set;
  set.area = {triangle_light({0, 0, 1}, {1, 0, 1}, {0, 1, 1}, 1.0), triangle_light({0, 0, 1}, {1, 0, 1}, {0, 1, 1}, 3.0)};
  const AreaLightPicker picker = make_picker(set, {0, 1});
  double u = 0.2, probability = 0;
  EXPECT_EQ(picker.pick(u, probability), 0);
  EXPECT_NEAR(probability, 0.25, 1e-12);
  EXPECT_NEAR(u, 0.8, 1e-12);
  u = 0.5;
  EXPECT_EQ(picker.pick(u, probability), 1);
  EXPECT_NEAR(probability, 0.75, 1e-12);
}

TEST(Lights, CullingDropsLightsThatCannotReachABox) {
  Bounds box;
  box.extend({-1, -1, 0});
  box.extend({1, 1, 0});
  PunctualLight spot;
  spot.type = LightType::Spot;
  spot.position = {0, 0, 3};
  spot.direction = {0, 0, 1};  // pointing away
  spot.outer_cone_angle = 0.4;
  EXPECT_FALSE(may_reach(spot, box));
  spot.direction = {0, 0, -1};
  EXPECT_TRUE(may_reach(spot, box));
  PunctualLight point;
  point.position = {10, 0, 0};
  point.range = 5;
  EXPECT_FALSE(may_reach(point, box));
  point.range = 9.5;
  EXPECT_TRUE(may_reach(point, box));
  EXPECT_FALSE(may_reach(square_light(-1, 1, -1, 1, -1.0, 1.0)[0], box));  // below the box, facing down
  EXPECT_TRUE(may_reach(square_light(-1, 1, -1, 1, 1.0, 1.0)[0], box));
}

}  // namespace
}  // namespace lm::bake
