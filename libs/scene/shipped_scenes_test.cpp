// The scenes in scenes/: they load, they are what scripts/make_scenes.py
// writes today, their windings agree with their normals, and the light
// parameters recorded in asset.extras.scene are the ones the reader finds.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/atomic_write.h"
#include "scene/scene_io.h"

namespace lm::scene {
namespace {

namespace fs = std::filesystem;
const fs::path kScenes = fs::path(LM_SOURCE_DIR) / "scenes";
const char* kNames[] = {"demo",       "hard_shadow",       "soft_shadow", "small_occluders", "plane_point",
                        "plane_spot", "plane_directional", "plane_area",  "closed_box",      "cube"};

std::string scene_path(const std::string& name) { return (kScenes / (name + ".gltf")).string(); }

nlohmann::json scene_extras(const std::string& name) {
  std::ifstream in(scene_path(name));
  return nlohmann::json::parse(in)["asset"]["extras"]["scene"];
}

Eigen::Vector3d vec3(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

TEST(ShippedScenes, GeneratorReproducesTheCommittedFiles) {
  const fs::path out = fs::temp_directory_path() / ("lm_scenes_" + std::to_string(::getpid()));
  const std::string command = "/usr/bin/python3 " + (fs::path(LM_SOURCE_DIR) / "scripts" / "make_scenes.py").string() +
                              " --out " + out.string() + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0);
  for (const char* name : kNames)
    EXPECT_EQ(read_file_bytes((out / (std::string(name) + ".gltf")).string()), read_file_bytes(scene_path(name))) << name;
  fs::remove_all(out);
}

TEST(ShippedScenes, WindingAgreesWithNormalsEverywhere) {
  for (const char* name : kNames) {
    const Scene scene = read_scene(scene_path(name));
    for (const Mesh& mesh : scene.meshes) {
      const MatrixX3d V = world_positions(mesh), N = world_normals(mesh);
      const MatrixX3i F = world_faces(mesh);
      for (Eigen::Index f = 0; f < F.rows(); ++f) {
        const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
        const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
        for (int k = 0; k < 3; ++k) ASSERT_GT(n.dot(N.row(F(f, k))), 0.999) << name << " " << mesh.name << " face " << f;
      }
    }
  }
}

TEST(ShippedScenes, RecordedLightsAreTheLightsRead) {
  for (const char* name : kNames) {
    const Scene scene = read_scene(scene_path(name));
    const nlohmann::json extras = scene_extras(name);
    ASSERT_EQ(scene.lights.size(), extras["lights"].size()) << name;
    for (size_t i = 0; i < scene.lights.size(); ++i) {
      const auto& recorded = extras["lights"][i];
      const PunctualLight& light = scene.lights[i];
      EXPECT_EQ(light.intensity, recorded["intensity"].get<double>()) << name;
      if (recorded.contains("position")) {
        EXPECT_LT((light.position - vec3(recorded["position"])).norm(), 1e-12) << name;
      }
      if (recorded.contains("direction")) {
        EXPECT_LT((light.direction - vec3(recorded["direction"])).norm(), 1e-12) << name;
      }
      if (recorded.contains("outer_cone_angle")) {
        EXPECT_EQ(light.inner_cone_angle, recorded["inner_cone_angle"].get<double>());
        EXPECT_EQ(light.outer_cone_angle, recorded["outer_cone_angle"].get<double>());
      }
    }
    // Every emitter faces down with the recorded radiance; every other mesh is a receiver.
    size_t emitters = 0;
    for (const Mesh& mesh : scene.meshes) {
      if (scene.is_receiver(mesh)) continue;
      const auto& recorded = extras["emitters"][emitters++];
      EXPECT_EQ(scene.material_of(mesh).emission, Eigen::Vector3d::Constant(recorded["radiance_nits"].get<double>())) << name;
      EXPECT_LT((world_normals(mesh).row(0).transpose() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12) << name;
    }
    EXPECT_EQ(emitters, extras["emitters"].size()) << name;
  }
}

TEST(ShippedScenes, ClosedBoxFacesInwardAndIsClosed) {
  const Scene scene = read_scene(scene_path("closed_box"));
  ASSERT_EQ(scene.meshes.size(), 1u);
  const Mesh& box = scene.meshes[0];
  const MatrixX3d V = world_positions(box);
  const Eigen::Vector3d centre = scene.lights[0].position;
  double area = 0;
  for (Eigen::Index f = 0; f < box.F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(box.F(f, 0)), b = V.row(box.F(f, 1)), c = V.row(box.F(f, 2));
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    EXPECT_GT(cross.dot(centre - a), 0.0) << "face " << f << " faces outward";
    area += 0.5 * cross.norm();
  }
  EXPECT_NEAR(area, 24.0, 1e-9);  // six 2 m × 2 m walls
  // Closed: the divergence theorem gives the volume 8 m³ (negative: the normals point in).
  double volume = 0;
  for (Eigen::Index f = 0; f < box.F.rows(); ++f)
    volume += Eigen::Vector3d(V.row(box.F(f, 0))).dot(Eigen::Vector3d(V.row(box.F(f, 1))).cross(Eigen::Vector3d(V.row(box.F(f, 2))))) / 6;
  EXPECT_NEAR(volume, -8.0, 1e-9);
}

TEST(ShippedScenes, DemoHasHardAndSoftShadowCasters) {
  const Scene scene = read_scene(scene_path("demo"));
  bool directional = false, point = false, emitter = false;
  for (const PunctualLight& light : scene.lights) {
    directional |= light.type == LightType::Directional;
    point |= light.type == LightType::Point;
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const Mesh& mesh : scene.meshes) {
    emitter |= !scene.is_receiver(mesh);
    const MatrixX3d V = world_positions(mesh);
    lo = lo.cwiseMin(V.colwise().minCoeff().transpose());
    hi = hi.cwiseMax(V.colwise().maxCoeff().transpose());
  }
  EXPECT_TRUE(directional && point && emitter);
  EXPECT_GE((hi - lo).maxCoeff(), 5.0);
  EXPECT_LE((hi - lo).maxCoeff(), 10.0);
}

}  // namespace
}  // namespace lm::scene
