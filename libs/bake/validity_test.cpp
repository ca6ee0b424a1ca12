#include "bake/validity.h"

#include <cmath>

#include <gtest/gtest.h>

#include "bake/bake.h"
#include "bake/test_scenes.h"

namespace lm::bake {
namespace {

using test::texel_world;

// A floor of side 4·s with a closed box [-s/2, s/2]² × [0, s/2] standing
// on it, lit by a sun at 45° travelling towards +x. With texel size s/16:
// the box hides |x|, |y| < s/2; its shadow covers x ∈ [s/2, s], |y| < s/2.
struct BoxOnFloor {
  lm::scene::Scene scene;
  double s;
  static constexpr int kRes = 64;
  explicit BoxOnFloor(double scale) : s(scale) {
    const int m = test::add_material(scene, Vector3d(0.7, 0.7, 0.7));
    test::add_plane(scene, 4 * s, 0.0, m);
    test::add_box(scene, Vector3d(-s / 2, -s / 2, 0), Vector3d(s / 2, s / 2, s / 2), m, false, false);
    lm::scene::PunctualLight sun;
    sun.type = lm::scene::LightType::Directional;
    sun.intensity = 1000;
    sun.direction = Vector3d(1, 0, -1).normalized();
    scene.lights.push_back(sun);
  }
  // Distance (in texels) by which the texel footprint lies clear of the
  // rectangle [x0, x1] × [y0, y1], negative when it lies inside by that much.
  double clearance(int x, int y, double x0, double x1, double y0, double y1) const {
    const double texel = 4 * s / kRes;
    const double cx = texel_world(x, kRes, 4 * s), cy = texel_world(y, kRes, 4 * s);
    const double dx = std::max(x0 - cx, cx - x1), dy = std::max(y0 - cy, cy - y1);
    const double outside = std::max(dx, dy);
    return (outside - 0.5 * texel) / texel;  // from the footprint's edge, not its centre
  }
};

void expect_no_acne_and_no_leaks(double scale) {
  const BoxOnFloor setup(scale);
  BakeOptions options;
  options.resolution = BoxOnFloor::kRes;
  const BakeResult r = bake(prepare(setup.scene, "t"), options, "t");
  const double lit = 1000 * std::cos(M_PI / 4), s = setup.s;
  int checked_lit = 0, checked_dark = 0;
  for (int y = 0; y < BoxOnFloor::kRes; ++y) {
    for (int x = 0; x < BoxOnFloor::kRes; ++x) {
      const double E = r.lightmap.at(0, x, y);
      const double under_box = setup.clearance(x, y, -s / 2, s / 2, -s / 2, s / 2);
      const double shadow = setup.clearance(x, y, -s / 2, s, -s / 2, s / 2);
      if (shadow > 0.0) {  // clear of box and shadow: fully lit, no acne
        EXPECT_NEAR(E / lit, 1.0, 1e-5) << "scale " << scale << " texel " << x << "," << y;
        ++checked_lit;
      } else if (under_box < -1.5 || (shadow < 0.0 && under_box > 0.0)) {
        // Past the one filled ring under the box, or in its shadow: no light leaks in.
        EXPECT_EQ(E, 0.0f) << "scale " << scale << " texel " << x << "," << y;
        ++checked_dark;
      }
    }
  }
  EXPECT_GT(checked_lit, 3000);
  EXPECT_GT(checked_dark, 150);
  EXPECT_GT(r.stats.texels_invalid, 100u);  // the floor under the box sees the box's inside
}

TEST(Validity, BoxOnAFloorLeaksNoLightUnderItAndCastsNoAcne) { expect_no_acne_and_no_leaks(1.0); }
TEST(Validity, MillimetreSceneBakesWithoutAcneOrLeaks) { expect_no_acne_and_no_leaks(1e-3); }
TEST(Validity, TenKilometreSceneBakesWithoutAcneOrLeaks) { expect_no_acne_and_no_leaks(1e4); }

TEST(Validity, PointUnderABoxIsInvalidAndPointBesideItValid) {
  const BoxOnFloor setup(1.0);
  const BakeScene prepared = prepare(setup.scene, "t");
  std::uint64_t rays = 0;
  SurfacePoint under, beside;
  under.p = {0.1, 0.2, 0};
  beside.p = {0.6, 0.2, 0};
  EXPECT_FALSE(is_valid_point(*prepared.trace, prepared.geometry, under, {}, 0, 1, rays));
  EXPECT_TRUE(is_valid_point(*prepared.trace, prepared.geometry, beside, {}, 0, 2, rays));
  EXPECT_GT(rays, 0u);
}

TEST(Validity, FillTakesTheMeanOfValidNeighboursOneRingDeep) {
  Image map(5, 1, lightmap_channels(), 0.0f);
  for (int x = 0; x < 5; ++x) map.at(3, x, 0) = 1.0f;
  map.at(0, 0, 0) = 2.0f;
  map.at(0, 4, 0) = 4.0f;
  std::vector<char> invalid{0, 1, 1, 1, 0};
  EXPECT_EQ(fill_invalid(map, invalid, 1), 2);
  EXPECT_EQ(map.at(0, 1, 0), 2.0f);
  EXPECT_EQ(map.at(0, 3, 0), 4.0f);
  EXPECT_EQ(map.at(0, 2, 0), 0.0f);  // two texels from any valid one
  EXPECT_EQ(invalid[2], 1);
}

}  // namespace
}  // namespace lm::bake
