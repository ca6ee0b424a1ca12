// `bake` on the shipped closed-form scenes (scenes/, written by
// scripts/make_scenes.py, Y up): lightmap UVs are added here from the
// plane's world (x, z), the scene is written back with lm::scene, baked by
// the tool, and every texel is checked against the closed form built from
// the parameters the scene records in asset.extras.scene.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../tool_runner.h"
#include "exr/exr_io.h"
#include "scene/scene_io.h"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const fs::path kScenes = fs::path(LM_SOURCE_DIR) / "scenes";

Json scene_extras(const fs::path& path) {
  std::ifstream in(path);
  return Json::parse(in)["asset"]["extras"]["scene"];
}

// Gives every receiver the UVs u = (x + 2)/4, v = (z + 2)/4 of its world
// position (the planes span x, z ∈ [−2, 2]) and writes the scene to `out`.
void add_plane_uvs(const fs::path& in, const fs::path& out) {
  lm::scene::Scene scene = lm::scene::read_scene(in.string());
  for (lm::scene::Mesh& mesh : scene.meshes) {
    if (!scene.is_receiver(mesh)) continue;
    const lm::scene::MatrixX3d W = lm::scene::world_positions(mesh);
    mesh.UV1.resize(W.rows(), 2);
    for (Eigen::Index i = 0; i < W.rows(); ++i) mesh.UV1.row(i) << (W(i, 0) + 2) / 4, (W(i, 2) + 2) / 4;
  }
  lm::scene::write_scene(out.string(), scene);
}

// Bakes `name` at 16² and checks E(x, z) at every texel centre.
void check_scene(const std::string& name, const std::function<double(const Json&, double, double)>& expected) {
  const fs::path source = kScenes / (name + ".gltf");
  if (!fs::exists(source)) GTEST_SKIP() << source << " is missing";
  const fs::path dir = lm::test::scratch_dir();
  const fs::path scene = dir / (name + ".gltf"), out = dir / "lm.exr";
  add_plane_uvs(source, scene);
  const auto run = lm::test::run("bake", "'" + scene.string() + "' -o '" + out.string() + "' --resolution 16 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const lm::Image image = lm::exr::read_exr(out.string()).image;
  const Json extras = scene_extras(source);
  const auto& R = image.channel("R").texels;
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      const double wx = 4 * (x + 0.5) / 16 - 2, wz = 4 * (y + 0.5) / 16 - 2;
      const double e = expected(extras, wx, wz);
      EXPECT_NEAR(R[image.offset(x, y)], e, 1e-3 * std::max(e, 1e-3)) << name << " texel " << x << "," << y;
    }
  }
}

double point_irradiance(const Json& light, double x, double z) {
  const double I = light["intensity"], lx = light["position"][0], h = light["position"][1], lz = light["position"][2];
  const double d2 = (x - lx) * (x - lx) + (z - lz) * (z - lz) + h * h;
  return I * h / (d2 * std::sqrt(d2));
}

TEST(BakeShippedScenes, PlanePointMatchesTheInverseSquareLaw) {
  check_scene("plane_point", [](const Json& s, double x, double z) { return point_irradiance(s["lights"][0], x, z); });
}

TEST(BakeShippedScenes, PlaneSpotMatchesTheConeFalloff) {
  check_scene("plane_spot", [](const Json& s, double x, double z) {
    const Json& light = s["lights"][0];
    const double h = light["position"][1];
    const double theta = std::atan(std::hypot(x, z) / h);
    const double inner = light["inner_cone_angle"], outer = light["outer_cone_angle"];
    double t = std::clamp((std::cos(theta) - std::cos(outer)) / (std::cos(inner) - std::cos(outer)), 0.0, 1.0);
    return point_irradiance(light, x, z) * t * t;
  });
}

TEST(BakeShippedScenes, PlaneDirectionalIsUniform) {
  check_scene("plane_directional", [](const Json& s, double, double) {
    const Json& light = s["lights"][0];
    return double(light["intensity"]) * -double(light["direction"][1]);
  });
}

// The rectangle view-factor formula summed over the four corner rectangles.
double rectangle_irradiance(double L, double a, double h, double x, double z) {
  auto corner = [h](double p, double q) {
    const double A = p / h, B = q / h, sa = std::sqrt(1 + A * A), sb = std::sqrt(1 + B * B);
    return 0.5 * (A / sa * std::atan(B / sa) + B / sb * std::atan(A / sb));
  };
  return L * (corner(a - x, a - z) - corner(-a - x, a - z) - corner(a - x, -a - z) + corner(-a - x, -a - z));
}

TEST(BakeShippedScenes, PlaneAreaMatchesTheRectangleFormula) {
  check_scene("plane_area", [](const Json& s, double x, double z) {
    const Json& e = s["emitters"][0];
    EXPECT_NEAR(rectangle_irradiance(e["radiance_nits"], 0.5, e["height"], 0, 0),
                double(s["expected_irradiance_below_centre_lux"]), 1e-9);
    return rectangle_irradiance(e["radiance_nits"], double(e["size"]) / 2, e["height"], x - double(e["center"][0]),
                                z - double(e["center"][2]));
  });
}

}  // namespace
