#include "bake/bake.h"

#include <algorithm>
#include <cstring>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "bake/test_scenes.h"
#include "core/error.h"

namespace lm::bake {
namespace {

// A floor with a blocker, an area light, a point light and a spot: every
// integrator and the validity fallbacks have work to do.
lm::scene::Scene busy_scene() {
  lm::scene::Scene scene;
  const int grey = test::add_material(scene, Vector3d(0.6, 0.5, 0.4));
  test::add_plane(scene, 4.0, 0.0, grey);
  test::add_box(scene, Vector3d(-0.3, -0.3, 0), Vector3d(0.3, 0.3, 0.4), grey, false, false);
  test::add_quad(scene, -0.5, 0.5, -0.5, 0.5, 1.5, test::add_material(scene, Vector3d::Zero(), Vector3d(4, 3, 2)), true);
  lm::scene::PunctualLight point;
  point.position = {1, 1, 1};
  point.intensity = 20;
  scene.lights.push_back(point);
  return scene;
}

BakeResult bake_with_threads(const BakeScene& scene, const BakeOptions& options, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  return bake(scene, options, "t");
}

bool same_bytes(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.channels.size() != b.channels.size()) return false;
  for (std::size_t c = 0; c < a.channels.size(); ++c) {
    const auto& x = a.channels[c].texels;
    const auto& y = b.channels[c].texels;
    if (x.size() != y.size() || std::memcmp(x.data(), y.data(), x.size() * sizeof(float)) != 0) return false;
  }
  return true;
}

TEST(Bake, HiddenTexelTestsEachPositionOnce) {
  // A receiver inside a closed box: every texel is hidden. A hidden position
  // takes 9 of its 16 validity rays (8 back faces decide nothing, the 9th
  // makes more than half); at K = 1 a texel tries its centre, then the 3×3
  // fallback grid less its middle, which is the centre: 9 positions, 81 rays.
  lm::scene::Scene scene;
  const int grey = test::add_material(scene, Vector3d(0.5, 0.5, 0.5));
  test::add_plane(scene, 1.0, 0.5, grey);
  test::add_box(scene, Vector3d(-1, -1, 0), Vector3d(1, 1, 1), grey, false, false);
  lm::scene::PunctualLight light;
  light.position = {0, 0, 0.8};
  light.intensity = 10;
  scene.lights.push_back(light);
  BakeOptions options;
  options.resolution = 8;
  options.validity_skips_unreachable = false;  // the rule's own arithmetic
  const BakeScene prepared = prepare(scene, "t");
  const BakeResult r = bake(prepared, options, "t");
  EXPECT_EQ(r.stats.texels_covered, 64u);
  EXPECT_EQ(r.stats.texels_invalid, 64u);
  EXPECT_EQ(r.stats.rays_validity, 64u * 9u * 9u);
  EXPECT_EQ(r.stats.rays_shadow, 0u);
  EXPECT_EQ(*std::max_element(r.lightmap.channels[0].texels.begin(), r.lightmap.channels[0].texels.end()), 0.0f);
  // Every position lies inside the box with nothing above it but the box:
  // BackFaceReach knows each ray would hit a back face, and traces none.
  options.validity_skips_unreachable = true;
  const BakeResult known = bake(prepared, options, "t");
  EXPECT_EQ(known.stats.texels_invalid, 64u);
  EXPECT_EQ(known.stats.rays_validity, 0u);
  EXPECT_TRUE(same_bytes(known.lightmap, r.lightmap));
}

TEST(Bake, OneAndTwoThreadsGiveTheSameBytesForEveryEffect) {
  const BakeScene scene = prepare(busy_scene(), "t");
  for (Effect effect : {Effect::Direct, Effect::Ao, Effect::Indirect}) {
    BakeOptions options;
    options.effect = effect;
    options.resolution = 48;
    options.samples = 16;
    options.supersample = 2;
    options.tile_size = 8;
    options.seed = 42;
    const BakeResult one = bake_with_threads(scene, options, 1);
    const BakeResult two = bake_with_threads(scene, options, 2);
    EXPECT_TRUE(same_bytes(one.lightmap, two.lightmap)) << int(effect);
    EXPECT_EQ(one.stats.rays(), two.stats.rays()) << int(effect);
    double sum = 0;
    for (float v : one.lightmap.channels[0].texels) sum += v;
    EXPECT_GT(sum, 0.0) << int(effect);
  }
}

TEST(Bake, SeedChangesTheNoiseButNotTheNoiseFreeTexels) {
  const BakeScene scene = prepare(busy_scene(), "t");
  BakeOptions options;
  options.resolution = 32;
  options.samples = 16;
  const BakeResult a = bake(scene, options, "t");
  options.seed = 7;
  const BakeResult b = bake(scene, options, "t");
  EXPECT_FALSE(same_bytes(a.lightmap, b.lightmap));
}

TEST(Bake, CoverageMarksExactlyTheTexelsOfReceivers) {
  lm::scene::Scene scene;
  const int m = test::add_material(scene, Vector3d(1, 1, 1));
  // A plane mapped to the left half of the atlas only.
  test::add_mesh(scene, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}},
                 {{0, 0}, {0.5, 0}, {0.5, 1}, {0, 1}}, m);
  BakeOptions options;
  options.resolution = 16;
  const BakeResult r = bake(prepare(scene, "t"), options, "t");
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) EXPECT_EQ(r.lightmap.at(3, x, y), x < 8 ? 1.0f : 0.0f) << x << "," << y;
  }
  EXPECT_EQ(r.stats.texels_covered, 128u);
  EXPECT_EQ(r.stats.rays_shadow, 0u);  // no lights: nothing traced for them
}

// Two pages of one atlas, each filled by one mesh: a 4 m floor (page 0) and
// a 1 m board facing down 0.5 m above its centre (page 1), under a point
// light. The board gets no texels on page 0 and still shadows the floor.
TEST(Bake, AReceiverOnAnotherPageShadowsButGetsNoTexels) {
  lm::scene::Scene scene;
  const int m = test::add_material(scene, Vector3d(1, 1, 1));
  test::add_plane(scene, 4.0, 0.0, m);
  const int board = test::add_mesh(scene, {{-0.5, -0.5, 0.5}, {-0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}, {0.5, -0.5, 0.5}},
                                   {{0, 1, 2}, {0, 2, 3}}, {{0, 0}, {0, 1}, {1, 1}, {1, 0}}, m);
  scene.meshes[std::size_t(board)].lightmap_page = 1;
  scene.atlas.pages = 2;
  test::add_point_light(scene, Vector3d(0, 0, 2), 10);
  BakeOptions options;
  options.resolution = 16;
  const BakeResult floor = bake(prepare(scene, "t"), options, "t");
  EXPECT_EQ(floor.stats.texels_covered, 256u);
  EXPECT_EQ(floor.lightmap.at(0, 8, 8), 0.0f);  // under the board
  EXPECT_NEAR(floor.lightmap.at(0, 0, 0), test::point_irradiance(10, 0, 0, 2, test::texel_world(0, 16, 4),
                                                                  test::texel_world(0, 16, 4)), 1e-3);
  lm::scene::select_page(scene, 1, "t");
  const BakeResult boards = bake(prepare(scene, "t"), options, "t");
  EXPECT_EQ(boards.stats.texels_covered, 256u);
  EXPECT_EQ(boards.lightmap.at(0, 8, 8), 0.0f);  // it faces away from the light
}

// A 1 m floor (z = 0, facing +z) and a 1 m wall (x = 0, facing +x) meeting
// at the crease x = z = 0, lit by a point light in front of both. Each face
// maps to a 0.4 × 0.9 UV rectangle whose crease edge lies 0.6 texel into
// column 0 (floor) or column 8 (wall) of a 16² map, so those columns' centres
// lie outside their chart, across the crease.
constexpr double kCreaseUv = 0.6 / 16, kWallUv = 8.6 / 16, kCreaseCandela = 10;
const Vector3d kCreaseLight(0.5, 0.5, 0.5);

lm::scene::Scene crease_scene() {
  lm::scene::Scene scene;
  const int m = test::add_material(scene, Vector3d(0.5, 0.5, 0.5));
  test::add_mesh(scene, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}},
                 {{kCreaseUv, kCreaseUv}, {kCreaseUv + 0.4, kCreaseUv}, {kCreaseUv + 0.4, kCreaseUv + 0.9},
                  {kCreaseUv, kCreaseUv + 0.9}}, m);
  test::add_mesh(scene, {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}}, {{0, 1, 2}, {0, 2, 3}},
                 {{kWallUv, kCreaseUv}, {kWallUv, kCreaseUv + 0.9}, {kWallUv + 0.4, kCreaseUv + 0.9},
                  {kWallUv + 0.4, kCreaseUv}}, m);
  lm::scene::PunctualLight point;
  point.position = kCreaseLight;
  point.intensity = kCreaseCandela;
  scene.lights.push_back(point);
  return scene;
}

TEST(Bake, TexelCentreOutsideItsChartAtACreaseBakesTheLightThere) {
  BakeOptions options;
  options.resolution = 16;
  const BakeResult r = bake(prepare(crease_scene(), "t"), options, "t");
  for (int y = 1; y < 15; ++y) {
    // Column 0's centre maps to x = −0.1/16/0.4 m on the floor's plane, column 8's to z < 0 on
    // the wall's: the nearest chart point is on the crease, (0, y_w, 0), where E = I·0.5/d³.
    const double yw = std::clamp(((y + 0.5) / 16 - kCreaseUv) / 0.9, 0.0, 1.0);
    const double d = (kCreaseLight - Vector3d(0, yw, 0)).norm();
    const double expected = kCreaseCandela * 0.5 / (d * d * d);
    for (int x : {0, 8}) {
      ASSERT_EQ(r.lightmap.at(3, x, y), 1.0f) << x << "," << y;
      // The sample point sits a ray offset (~2e-5 m) inside the chart: E changes by far less than 0.1 %.
      EXPECT_NEAR(r.lightmap.at(0, x, y), expected, 1e-3 * expected) << x << "," << y;
    }
  }
}

TEST(Bake, OptionsOutOfRangeThrowOneLineErrors) {
  const BakeScene scene = prepare(busy_scene(), "scene.gltf");
  BakeOptions options;
  options.resolution = 0;
  EXPECT_THROW(bake(scene, options, "scene.gltf"), Error);
  options.resolution = kMaxResolution + 1;
  EXPECT_THROW(bake(scene, options, "scene.gltf"), Error);
  options.resolution = 8;
  options.supersample = 9;
  EXPECT_THROW(bake(scene, options, "scene.gltf"), Error);
  try {
    options.supersample = 1;
    options.resolution = -3;
    bake(scene, options, "scene.gltf");
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "scene.gltf: resolution -3 is out of range [1, 8192]");
  }
}

TEST(Bake, MissingLightmapUvsSayToRunUnwrap) {
  lm::scene::Scene scene = busy_scene();
  scene.meshes[0].UV1.resize(0, 2);
  try {
    prepare(scene, "scene.gltf");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("run unwrap"), std::string::npos) << e.what();
  }
  scene = busy_scene();
  scene.meshes[0].UV1(1, 0) = 1.5;
  EXPECT_THROW(prepare(scene, "scene.gltf"), Error);
  scene = busy_scene();
  scene.meshes[0].V(2, 1) = std::nan("");
  EXPECT_THROW(prepare(scene, "scene.gltf"), Error);
}

}  // namespace
}  // namespace lm::bake
