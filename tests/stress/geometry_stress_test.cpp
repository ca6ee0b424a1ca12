// Grazing lights and coincident or intersecting geometry, through the built
// tools. Scenes are built in memory and written as glTF; the expected
// irradiance comes from the closed form E = I·cos θ (directional) and from
// the bound E ≤ I/d² (point light at distance ≥ d from every surface).
#include <algorithm>
#include <cmath>
#include <tuple>

#include <gtest/gtest.h>

#include "scene/scene_io.h"
#include "stress_support.h"

namespace {

using namespace lm::stress;
using lm::scene::Mesh;
using lm::scene::PunctualLight;

constexpr double kPi = 3.14159265358979323846;

// An n×n grid of cells spanning origin + s·a + t·b (s, t in [0, 1]), two
// triangles per cell, front (counter-clockwise) side along a × b.
Mesh grid_quad(const std::string& name, const Eigen::Vector3d& origin, const Eigen::Vector3d& a,
               const Eigen::Vector3d& b, int n) {
  Mesh m;
  m.name = name;
  m.V.resize((n + 1) * (n + 1), 3);
  m.N.resize((n + 1) * (n + 1), 3);
  const Eigen::Vector3d normal = a.cross(b).normalized();
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      m.V.row(j * (n + 1) + i) = (origin + a * (double(i) / n) + b * (double(j) / n)).transpose();
      m.N.row(j * (n + 1) + i) = normal.transpose();
    }
  m.F.resize(2 * n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int p = j * (n + 1) + i, q = p + 1, r = p + n + 1, s = r + 1;
      m.F.row(2 * (j * n + i)) << p, q, s;
      m.F.row(2 * (j * n + i) + 1) << p, s, r;
    }
  return m;
}

// The 4 m floor of the shipped plane scenes: x, z in [-2, 2], y = 0, facing +y.
Mesh floor_plane() { return grid_quad("floor", {-2, 0, -2}, {0, 0, 4}, {4, 0, 0}, 8); }

PunctualLight directional(double degrees_from_normal, double lux) {
  PunctualLight light;
  light.name = "sun";
  light.type = lm::scene::LightType::Directional;
  light.intensity = lux;
  const double theta = degrees_from_normal * kPi / 180.0;
  light.direction = Eigen::Vector3d(std::sin(theta), -std::cos(theta), 0.0);
  return light;
}

PunctualLight point(const Eigen::Vector3d& position, double candela) {
  PunctualLight light;
  light.name = "point";
  light.intensity = candela;
  light.position = position;
  return light;
}

fs::path write_scene(const fs::path& path, std::vector<Mesh> meshes, std::vector<PunctualLight> lights) {
  lm::scene::Scene scene;
  scene.source_path = path.string();
  scene.meshes = std::move(meshes);
  scene.lights = std::move(lights);
  lm::scene::write_scene(path.string(), scene);
  return path;
}

// Every covered texel of a lightmap lies in [lo, hi] lux (R, G and B alike:
// the lights are white).
void expect_covered_irradiance_within(const fs::path& map_path, double lo, double hi) {
  const lm::Image map = read_finite_exr(map_path);
  ASSERT_GT(map.width, 0);
  const auto& a = map.channel("A").texels;
  long outside = 0;
  for (const char* name : {"R", "G", "B"}) {
    const auto& c = map.channel(name).texels;
    for (std::size_t t = 0; t < c.size(); ++t)
      if (a[t] == 1.0f && !(c[t] >= lo && c[t] <= hi)) ++outside;
  }
  EXPECT_EQ(outside, 0) << map_path << ": texel values outside [" << lo << ", " << hi << "] lux";
}

class GrazingSun : public ::testing::TestWithParam<double> {};

// A 10 lux sun at 89° to 90.01° from the floor's normal: every texel gets
// exactly 10·max(cos θ, 0) — no texel lost to self-shadowing, none lit from
// behind. 1e-6 of the intensity is float rounding with room to spare.
TEST_P(GrazingSun, EveryTexelGetsTheCosineLaw) {
  const double degrees = GetParam();
  const fs::path dir = lm::test::scratch_dir();
  const fs::path scene = write_scene(dir / "scene.gltf", {floor_plane()}, {directional(degrees, 10.0)});
  const PipelineFiles f = pipeline_files(dir);
  ASSERT_TRUE(stage("unwrap", quoted(scene) + " --resolution 32", f.atlas, expect_valid_layout));
  ASSERT_TRUE(stage("bake", quoted(f.atlas), f.pass0, expect_valid_lightmap));
  const double expected = 10.0 * std::max(std::cos(degrees * kPi / 180.0), 0.0);
  expect_covered_irradiance_within(f.pass0, expected - 1e-5, expected + 1e-5);
  ASSERT_TRUE(stage("wavelet", quoted(f.pass0), f.gradient, expect_valid_gradient));
  ASSERT_TRUE(stage("compose", "--direct " + quoted(f.pass0), f.final_map, expect_finite_exr));
}

INSTANTIATE_TEST_SUITE_P(Stress, GrazingSun, ::testing::Values(89.0, 89.9, 89.99, 90.0, 90.01), [](const auto& test) {
  std::string name = "Degrees" + std::to_string(test.param);
  name.erase(name.find_last_not_of('0') + 1);
  std::replace(name.begin(), name.end(), '.', '_');
  return name;
});

// A point light in the floor's own plane lights nothing (exactly 0 lux); one
// 1 µm above the floor's centre gives finite values up to I/h² = 1e14 lux.
TEST(GrazingPointLight, LightInThePlaneGivesZeroAndLightOneMicrometreAboveStaysFinite) {
  const fs::path dir = lm::test::scratch_dir();
  for (const auto& [name, height, hi] : {std::tuple<const char*, double, double>{"in_plane", 0.0, 0.0},
                                         std::tuple<const char*, double, double>{"micrometre", 1e-6, 1e14}}) {
    SCOPED_TRACE(name);
    const fs::path scene = write_scene(dir / (std::string(name) + ".gltf"), {floor_plane()},
                                       {point({height == 0.0 ? 3.0 : 0.0, height, 0.0}, 100.0)});
    const fs::path atlas = dir / (std::string(name) + "-atlas.gltf"), map = dir / (std::string(name) + ".exr");
    ASSERT_TRUE(stage("unwrap", quoted(scene) + " --resolution 32", atlas, expect_valid_layout));
    ASSERT_TRUE(stage("bake", quoted(atlas), map, expect_valid_lightmap));
    expect_covered_irradiance_within(map, 0.0, hi);
    const fs::path gradient = dir / (std::string(name) + "-gradient.exr");
    ASSERT_TRUE(stage("wavelet", quoted(map), gradient, expect_valid_gradient));
  }
}

// 100 cd, 2 m above the floor's centre: no surface point is nearer than 2 m
// (the twins and crossings below stay under it), so E ≤ 25 lux everywhere.
PunctualLight light_two_metres_up() { return point({0, 2, 0}, 100.0); }

// Scenes whose surfaces touch, overlap or cross; each must go through every
// stage with valid output, and the bakes must respect E ≤ I/d².
void expect_pipeline_within_bound(const fs::path& scene, double bound) {
  const fs::path dir = scene.parent_path();
  const PipelineFiles f = pipeline_files(dir);
  ASSERT_EQ(run_pipeline(scene, f, 64), 7);
  expect_covered_irradiance_within(f.pass0, 0.0, bound);
  expect_covered_irradiance_within(f.pass1, 0.0, bound);
}

TEST(CoincidentGeometry, TwinFloorsFacingTheSameWayRunThroughThePipeline) {
  const fs::path dir = lm::test::scratch_dir();
  Mesh twin = floor_plane();
  twin.name = "twin";
  expect_pipeline_within_bound(write_scene(dir / "scene.gltf", {floor_plane(), twin}, {light_two_metres_up()}), 25.0);
}

TEST(CoincidentGeometry, BackToBackFloorsRunThroughThePipeline) {
  const fs::path dir = lm::test::scratch_dir();
  Mesh back = grid_quad("back", {-2, 0, -2}, {4, 0, 0}, {0, 0, 4}, 8);  // same square, facing −y
  expect_pipeline_within_bound(write_scene(dir / "scene.gltf", {floor_plane(), back}, {light_two_metres_up()}), 25.0);
}

TEST(IntersectingGeometry, WallsCrossingEachOtherAndTheFloorRunThroughThePipeline) {
  const fs::path dir = lm::test::scratch_dir();
  // Two walls from 0.5 m below the floor to 1 m above it, crossing at x = z = 1
  // and facing the light at (0, 2, 0), 1 m from both wall planes: E ≤ 100 lux.
  const Mesh across_x = grid_quad("wall_x", {1, -0.5, -1.5}, {0, 0, 3}, {0, 1.5, 0}, 6);
  const Mesh across_z = grid_quad("wall_z", {-0.5, -0.5, 1}, {0, 1.5, 0}, {3, 0, 0}, 6);
  expect_pipeline_within_bound(
      write_scene(dir / "scene.gltf", {floor_plane(), across_x, across_z}, {light_two_metres_up()}), 100.0);
}

TEST(IntersectingGeometry, SliverTrianglesThroughTheFloorRunThroughThePipeline) {
  const fs::path dir = lm::test::scratch_dir();
  // Two triangles 1 mm wide and 1.5 m long standing through the floor, facing
  // the light; its top is 1 m below the light: E ≤ 100 lux.
  const Mesh blade = grid_quad("blade", {0.5, -0.5, 0}, {1e-3, 0, 0}, {0, 1.5, 0}, 1);
  expect_pipeline_within_bound(write_scene(dir / "scene.gltf", {floor_plane(), blade}, {light_two_metres_up()}),
                               100.0);
}

}  // namespace
