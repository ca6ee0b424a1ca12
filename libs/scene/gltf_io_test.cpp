// glTF reading and writing against files built here byte by byte, checked
// with tinygltf (an independent reader) and by comparing the JSON.
#include <tiny_gltf.h>

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include "core/atomic_write.h"
#include "core/error.h"
#include "scene/scene_io.h"
#include "scene/test_gltf.h"

namespace lm::scene {
namespace {

namespace fs = std::filesystem;
using namespace test;  // Builder, write_text, the base64 helpers

class GltfIo : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("lm_scene_test_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string file(const std::string& name) const { return (dir / name).string(); }
};

// Unit quad in z = 0 with normals, normalised-ushort TEXCOORD_0 and normalised-ubyte COLOR_0.
void add_quad_mesh(Builder& b) {
  const std::vector<float> positions{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const std::vector<float> normals{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const std::vector<uint16_t> uv0{0, 0, 65535, 0, 65535, 65535, 0, 32768};
  const std::vector<uint8_t> color{255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 128, 128, 128, 255};
  const std::vector<uint16_t> indices{0, 1, 2, 0, 2, 3};
  Json attributes{{"POSITION", b.accessor(positions, 5126, "VEC3", 4, false, Json{{"min", {0, 0, 0}}, {"max", {1, 1, 0}}})},
                  {"NORMAL", b.accessor(normals, 5126, "VEC3", 4)},
                  {"TEXCOORD_0", b.accessor(uv0, 5123, "VEC2", 4, true)},
                  {"COLOR_0", b.accessor(color, 5121, "VEC4", 4, true)}};
  b.j["meshes"].push_back(Json{{"name", "quad"},
                               {"extras", Json{{"tag", 7}}},
                               {"primitives", Json::array({Json{{"attributes", attributes},
                                                                {"indices", b.accessor(indices, 5123, "SCALAR", 6)},
                                                                {"material", 0},
                                                                {"extensions", Json{{"EXT_made_up", Json{{"x", 1}}}}}}})}});
}

// A non-indexed triangle plus a LINES primitive (which the reader skips and the writer keeps).
void add_triangle_and_lines_mesh(Builder& b) {
  const std::vector<float> positions{0, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<float> line{0, 0, 0, 5, 5, 5};
  b.j["meshes"].push_back(
      Json{{"name", "tri"},
           {"primitives", Json::array({Json{{"attributes", Json{{"POSITION", b.accessor(positions, 5126, "VEC3", 3, false,
                                                                                         Json{{"min", {0, 0, 0}}, {"max", {0, 1, 1}}})}}}},
                                       Json{{"attributes", Json{{"POSITION", b.accessor(line, 5126, "VEC3", 2, false,
                                                                                         Json{{"min", {0, 0, 0}}, {"max", {5, 5, 5}}})}}},
                                            {"mode", 1}}})}});
}

// The test scene: a scaled root with two children instancing the quad, a triangle, three lights.
Builder rich_scene() {
  Builder b;
  add_quad_mesh(b);
  add_triangle_and_lines_mesh(b);
  b.j["materials"] = Json::array(
      {Json{{"name", "glow"},
            {"pbrMetallicRoughness", Json{{"baseColorFactor", {0.5, 1.0, 1.0, 1.0}}, {"baseColorTexture", Json{{"index", 0}}}}},
            {"emissiveFactor", {1.0, 0.5, 0.0}},
            {"extensions", Json{{"KHR_materials_emissive_strength", Json{{"emissiveStrength", 4.0}}},
                                {"EXT_unknown_material", Json{{"keep", "me"}}}}},
            {"extras", Json{{"note", "hello"}}}}});
  b.j["textures"] = Json::array({Json{{"source", 0}}});
  b.j["images"] = Json::array({Json{{"uri", std::string("data:image/png;base64,") + kRedBluePng}}});
  const double s = std::sqrt(0.5);
  b.j["nodes"] = Json::array(
      {Json{{"name", "root"}, {"scale", {2, 2, 2}}, {"children", {1, 2, 3, 4, 5, 6}}, {"extras", Json{{"k", "v"}}}},
       Json{{"name", "a"}, {"mesh", 0}, {"translation", {10, 0, 0}}},
       Json{{"name", "b"}, {"mesh", 0}, {"rotation", {0, 0, s, s}}},  // 90° about +Z
       Json{{"name", "t"}, {"mesh", 1}},
       Json{{"name", "point"}, {"translation", {0, 0, 3}}, {"extensions", Json{{"KHR_lights_punctual", Json{{"light", 0}}}}}},
       Json{{"name", "spot"}, {"translation", {1, 2, 3}}, {"extensions", Json{{"KHR_lights_punctual", Json{{"light", 1}}}}}},
       // -90° about +X turns -Z (the light's travel) into -Y.
       Json{{"name", "sun"}, {"rotation", {-s, 0, 0, s}}, {"extensions", Json{{"KHR_lights_punctual", Json{{"light", 2}}}}}}});
  b.j["scenes"] = Json::array({Json{{"nodes", {0}}}});
  b.j["scene"] = 0;
  b.j["extensionsUsed"] = {"KHR_lights_punctual", "KHR_materials_emissive_strength", "EXT_made_up", "EXT_unknown_material"};
  b.j["extensions"]["KHR_lights_punctual"]["lights"] = Json::array(
      {Json{{"type", "point"}, {"intensity", 100.0}, {"color", {1, 0.5, 0.25}}, {"range", 20.0}},
       Json{{"type", "spot"}, {"intensity", 50.0}, {"spot", Json{{"innerConeAngle", 0.25}, {"outerConeAngle", 0.5}}}},
       Json{{"type", "directional"}, {"intensity", 3.0}, {"name", "sun"}}});
  b.j["extras"] = Json{{"top", Json::array({1, 2, 3})}};
  return b;
}

Json read_json(const std::string& path) {
  std::ifstream in(path);
  return Json::parse(in);
}

// The parts of a document that a writer must not change.
void expect_unchanged_parts(const Json& before, const Json& after) {
  for (const char* key : {"materials", "textures", "images", "extensions", "extras", "scenes", "scene", "extensionsUsed"})
    EXPECT_EQ(before.value(key, Json()), after.value(key, Json())) << key;
  Json asset = after["asset"];
  asset["extras"].erase("lightmap");
  EXPECT_EQ(before["asset"], asset);
  ASSERT_EQ(before["nodes"].size(), after["nodes"].size());
  for (size_t n = 0; n < before["nodes"].size(); ++n) {
    Json a = before["nodes"][n], b = after["nodes"][n];
    a.erase("mesh");
    b.erase("mesh");
    EXPECT_EQ(a, b) << "node " << n;
  }
}

void expect_same_meshes(const Scene& a, const Scene& b) {
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (size_t i = 0; i < a.meshes.size(); ++i) {
    const Mesh &x = a.meshes[i], &y = b.meshes[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.V, y.V);
    EXPECT_EQ(x.N, y.N);
    EXPECT_EQ(x.UV0, y.UV0);
    EXPECT_EQ(x.UV1, y.UV1);
    EXPECT_EQ(x.F, y.F);
    EXPECT_EQ(x.material, y.material);
    EXPECT_TRUE(x.to_world.isApprox(y.to_world, 0.0)) << i;
    ASSERT_EQ(x.other_attributes.size(), y.other_attributes.size());
    for (const auto& [name, values] : x.other_attributes) EXPECT_EQ(values, y.other_attributes.at(name)) << name;
  }
}

// The raw bytes of a primitive's attribute, read with tinygltf (not our reader).
std::string raw_attribute(const std::string& path, int mesh, const std::string& name, int* component_type) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool ok = path.size() > 4 && path.substr(path.size() - 4) == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                                                                          : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  EXPECT_TRUE(ok) << err;
  const auto& accessor = model.accessors[static_cast<size_t>(model.meshes[static_cast<size_t>(mesh)].primitives[0].attributes.at(name))];
  const auto& view = model.bufferViews[static_cast<size_t>(accessor.bufferView)];
  const auto& data = model.buffers[static_cast<size_t>(view.buffer)].data;
  *component_type = accessor.componentType;
  const size_t size = accessor.count * static_cast<size_t>(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(accessor.type)) *
                                                          tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(accessor.componentType)));
  return std::string(reinterpret_cast<const char*>(data.data() + view.byteOffset + accessor.byteOffset), size);
}

TEST_F(GltfIo, ReadsInstancesPrimitivesAndSkipsLines) {
  Builder b = rich_scene();
  write_text(dir / "in.gltf", b.text());
  const Scene scene = read_scene(file("in.gltf"));
  ASSERT_EQ(scene.meshes.size(), 3u);  // quad twice (two nodes), triangle once; LINES skipped
  EXPECT_EQ(scene.meshes[0].name, "quad");
  EXPECT_EQ(scene.meshes[0].gltf_node, 1);
  EXPECT_EQ(scene.meshes[1].gltf_node, 2);
  EXPECT_EQ(scene.meshes[2].triangle_count(), 1);  // non-indexed
  EXPECT_EQ(scene.meshes[2].F.row(0), Eigen::RowVector3i(0, 1, 2));
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_NE(scene.warnings[0].find("not TRIANGLES"), std::string::npos);
  // Normalised integers decode as glTF §3.11 defines them.
  EXPECT_EQ(scene.meshes[0].UV0(3, 1), 32768.0 / 65535.0);
  EXPECT_EQ(scene.meshes[0].other_attributes.at("COLOR_0")(3, 0), 128.0 / 255.0);
}

TEST_F(GltfIo, NodeHierarchyTransformsAreApplied) {
  Builder b = rich_scene();
  write_text(dir / "in.gltf", b.text());
  const Scene scene = read_scene(file("in.gltf"));
  // Node a: root scale 2 after translation (10, 0, 0): vertex (1, 1, 0) lands on (22, 2, 0).
  const MatrixX3d a = world_positions(scene.meshes[0]);
  EXPECT_NEAR(a(2, 0), 22.0, 1e-12);
  EXPECT_NEAR(a(2, 1), 2.0, 1e-12);
  // Node b: 90° about +Z then scale 2: (1, 0, 0) lands on (0, 2, 0).
  const MatrixX3d bw = world_positions(scene.meshes[1]);
  EXPECT_NEAR(bw(1, 0), 0.0, 1e-12);
  EXPECT_NEAR(bw(1, 1), 2.0, 1e-12);
}

TEST_F(GltfIo, LightsArePlacedAndConverted) {
  Builder b = rich_scene();
  write_text(dir / "in.gltf", b.text());
  const Scene scene = read_scene(file("in.gltf"));
  ASSERT_EQ(scene.lights.size(), 3u);
  const PunctualLight& point = scene.lights[0];
  EXPECT_EQ(point.type, LightType::Point);
  EXPECT_EQ(point.intensity, 100.0);
  EXPECT_EQ(point.range, 20.0);
  EXPECT_EQ(point.color, Eigen::Vector3d(1, 0.5, 0.25));
  EXPECT_NEAR(point.position.z(), 6.0, 1e-12);  // (0, 0, 3) under the root's scale 2
  const PunctualLight& spot = scene.lights[1];
  EXPECT_EQ(spot.type, LightType::Spot);
  EXPECT_EQ(spot.inner_cone_angle, 0.25);
  EXPECT_EQ(spot.outer_cone_angle, 0.5);
  EXPECT_NEAR((spot.position - Eigen::Vector3d(2, 4, 6)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((spot.direction - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);  // unrotated: -Z
  const PunctualLight& sun = scene.lights[2];
  EXPECT_EQ(sun.type, LightType::Directional);
  EXPECT_EQ(sun.name, "sun");
  EXPECT_NEAR((sun.direction - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(sun.range, 0.0);  // absent = infinite
}

TEST_F(GltfIo, MaterialFactorTextureAndEmissionTimesStrength) {
  Builder b = rich_scene();
  write_text(dir / "in.gltf", b.text());
  const Scene scene = read_scene(file("in.gltf"));
  ASSERT_EQ(scene.materials.size(), 1u);
  const Material& m = scene.materials[0];
  EXPECT_EQ(m.albedo, Eigen::Vector3d(0.5, 1.0, 1.0));  // the factor; the texture is looked up where shaded
  EXPECT_EQ(m.base_color_texture.image, 0);
  EXPECT_EQ(m.base_color_texture.texcoord, 0);
  EXPECT_EQ(m.base_color_texture.wrap_u, Wrap::Repeat);  // no sampler: glTF's default
  EXPECT_TRUE(m.base_color_texture.transform.isIdentity(0.0));
  ASSERT_EQ(scene.images.size(), 1u);
  EXPECT_EQ(scene.images[0].bytes, unbase64(kRedBluePng));  // from the data URI, still encoded
  EXPECT_EQ(scene.images[0].name, file("in.gltf") + ": image 0");
  EXPECT_EQ(m.emission, Eigen::Vector3d(4, 2, 0));
  EXPECT_TRUE(m.is_emitter());
}

TEST_F(GltfIo, RoundTripIsLosslessForEverythingUnchanged) {
  Builder b = rich_scene();
  write_text(dir / "in.gltf", b.text());
  const Scene scene = read_scene(file("in.gltf"));
  write_scene(file("out.gltf"), scene);
  const Json before = read_json(file("in.gltf")), after = read_json(file("out.gltf"));
  expect_unchanged_parts(before, after);
  // One quad mesh still shared by both nodes, the LINES primitive kept.
  EXPECT_EQ(after["meshes"].size(), 2u);
  EXPECT_EQ(after["nodes"][1]["mesh"], after["nodes"][2]["mesh"]);
  EXPECT_EQ(after["meshes"][1]["primitives"].size(), 2u);
  EXPECT_EQ(after["meshes"][1]["primitives"][1]["mode"], 1);
  EXPECT_EQ(after["meshes"][0]["extras"], before["meshes"][0]["extras"]);
  EXPECT_EQ(after["meshes"][0]["primitives"][0]["extensions"], before["meshes"][0]["primitives"][0]["extensions"]);
  // Every attribute bit-exactly, in its original component type.
  for (const char* name : {"POSITION", "NORMAL", "TEXCOORD_0", "COLOR_0"}) {
    int type_before = 0, type_after = 0;
    EXPECT_EQ(raw_attribute(file("in.gltf"), 0, name, &type_before), raw_attribute(file("out.gltf"), 0, name, &type_after)) << name;
    EXPECT_EQ(type_before, type_after) << name;
  }
  const Scene again = read_scene(file("out.gltf"));
  expect_same_meshes(scene, again);
  EXPECT_EQ(again.lights.size(), 3u);
  EXPECT_EQ(again.warnings.size(), 1u);
  // Nothing unused left behind: 5 quad accessors + 1 triangle + 2 for the kept line.
  EXPECT_EQ(after["accessors"].size(), 8u);
  EXPECT_EQ(after["buffers"].size(), 1u);
}

TEST_F(GltfIo, LightmapUvsPerInstanceSplitTheSharedMeshAndSurvive) {
  Builder b = rich_scene();
  write_text(dir / "in.gltf", b.text());
  Scene scene = read_scene(file("in.gltf"));
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    Mesh& mesh = scene.meshes[i];
    mesh.UV1 = MatrixX2d::Constant(mesh.vertex_count(), 2, 0.125 * static_cast<double>(i + 1));
    mesh.UV1(0, 0) = 0.1 + 1e-9;  // not a float: must be written as float and read back as that float
  }
  scene.atlas.resolution = 512;
  scene.atlas.padding = 3;
  scene.atlas.texels_per_unit = 40.5;
  write_scene(file("out.gltf"), scene);
  const Json before = read_json(file("in.gltf")), after = read_json(file("out.gltf"));
  expect_unchanged_parts(before, after);
  EXPECT_EQ(after["meshes"].size(), 3u);  // the quad's second instance got its own copy
  EXPECT_NE(after["nodes"][1]["mesh"], after["nodes"][2]["mesh"]);
  EXPECT_EQ(after["asset"]["extras"]["lightmap"], (Json{{"resolution", 512}, {"padding", 3}, {"texels_per_unit", 40.5}}));
  const Scene again = read_scene(file("out.gltf"));
  ASSERT_EQ(again.meshes.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(again.meshes[i].UV1(1, 1), 0.125 * static_cast<double>(i + 1));
    EXPECT_EQ(again.meshes[i].UV1(0, 0), static_cast<double>(static_cast<float>(0.1 + 1e-9)));
    EXPECT_EQ(again.meshes[i].V, scene.meshes[i].V);
    EXPECT_EQ(again.meshes[i].UV0, scene.meshes[i].UV0);
  }
  EXPECT_EQ(again.atlas.resolution, 512);
  EXPECT_EQ(again.atlas.padding, 3);
  EXPECT_EQ(again.atlas.texels_per_unit, 40.5);
}

// Pages: every primitive's extras.lightmap_page beside its own extras, the
// count in asset.extras.lightmap; none of it on a one-page atlas.
TEST_F(GltfIo, LightmapPagesAreRecordedPerPrimitiveAndReadBack) {
  Builder b = rich_scene();
  write_text(dir / "in.gltf", b.text());
  Scene scene = read_scene(file("in.gltf"));
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    scene.meshes[i].UV1 = MatrixX2d::Constant(scene.meshes[i].vertex_count(), 2, 0.5);
    scene.meshes[i].lightmap_page = int(i % 2);
  }
  scene.atlas.resolution = 64;
  scene.atlas.pages = 2;
  write_scene(file("out.gltf"), scene);
  const Json after = read_json(file("out.gltf"));
  EXPECT_EQ(after["asset"]["extras"]["lightmap"]["pages"], 2);
  EXPECT_EQ(after["meshes"][0]["extras"], (Json{{"tag", 7}}));  // the mesh's own extras untouched
  Scene again = read_scene(file("out.gltf"));
  ASSERT_EQ(again.meshes.size(), scene.meshes.size());
  EXPECT_EQ(again.atlas.pages, 2);
  for (size_t i = 0; i < again.meshes.size(); ++i) EXPECT_EQ(again.meshes[i].lightmap_page, int(i % 2)) << i;
  select_page(again, 1, file("out.gltf"));
  for (size_t i = 0; i < again.meshes.size(); ++i)
    EXPECT_EQ(again.is_in_lightmap(again.meshes[i]), again.is_receiver(again.meshes[i]) && i % 2 == 1) << i;

  for (Mesh& mesh : again.meshes) mesh.lightmap_page = 0;
  again.atlas.pages = 1;
  write_scene(file("one.gltf"), again);
  const Json one = read_json(file("one.gltf"));
  EXPECT_FALSE(one["asset"]["extras"]["lightmap"].contains("pages"));
  for (const Json& mesh : one["meshes"])
    for (const Json& primitive : mesh["primitives"])
      EXPECT_FALSE(primitive.value("extras", Json::object()).contains("lightmap_page")) << primitive.dump();
}

TEST_F(GltfIo, ChangedVertexCountRewritesAccessorsAndDropsOldOnes) {
  Builder b = rich_scene();
  write_text(dir / "in.gltf", b.text());
  Scene scene = read_scene(file("in.gltf"));
  for (Mesh& mesh : scene.meshes) {  // split every vertex: one per corner
    Mesh split;
    std::vector<int> corners;
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) corners.push_back(mesh.F(f, k));
    MatrixX3i F(mesh.F.rows(), 3);
    for (Eigen::Index i = 0; i < F.size(); ++i) F(i / 3, i % 3) = static_cast<int>(i);
    MatrixX3d V(static_cast<Eigen::Index>(corners.size()), 3);
    for (size_t c = 0; c < corners.size(); ++c) V.row(static_cast<Eigen::Index>(c)) = mesh.V.row(corners[c]);
    mesh.V = V;
    mesh.N.resize(0, 3);
    mesh.UV0.resize(0, 2);
    mesh.other_attributes.clear();
    mesh.F = F;
  }
  write_scene(file("out.glb"), scene);
  const Scene again = read_scene(file("out.glb"));
  ASSERT_EQ(again.meshes.size(), 3u);
  EXPECT_EQ(again.meshes[0].vertex_count(), 6);
  EXPECT_EQ(again.meshes[0].V, scene.meshes[0].V);
  EXPECT_EQ(again.meshes[0].N.rows(), 0);
}

TEST_F(GltfIo, GlbRoundTripMatchesGltf) {
  Builder b = rich_scene();
  write_text(dir / "in.gltf", b.text());
  const Scene scene = read_scene(file("in.gltf"));
  write_scene(file("out.glb"), scene);
  std::ifstream in(file("out.glb"), std::ios::binary);
  char magic[4];
  in.read(magic, 4);
  EXPECT_EQ(std::string(magic, 4), "glTF");
  const Scene again = read_scene(file("out.glb"));
  expect_same_meshes(scene, again);
  EXPECT_EQ(again.materials[0].emission, scene.materials[0].emission);
  EXPECT_EQ(again.lights.size(), 3u);
  // And from .glb back to .gltf, still the same.
  write_scene(file("again.gltf"), again);
  expect_unchanged_parts(read_json(file("in.gltf")), read_json(file("again.gltf")));
  int t0 = 0, t1 = 0;
  EXPECT_EQ(raw_attribute(file("in.gltf"), 0, "TEXCOORD_0", &t0), raw_attribute(file("out.glb"), 0, "TEXCOORD_0", &t1));
}

TEST_F(GltfIo, SceneWithoutGltfSourceIsWrittenFromScratch) {
  Scene scene;
  Mesh mesh;
  mesh.name = "tri";
  mesh.V.resize(3, 3);
  mesh.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  mesh.F.resize(1, 3);
  mesh.F << 0, 1, 2;
  mesh.material = 0;
  mesh.to_world = Eigen::Translation3d(0, 0, 2) * Eigen::Affine3d::Identity();
  scene.meshes.push_back(mesh);
  scene.materials.push_back(Material{"lamp", {0.5, 0.5, 0.5}, {10, 5, 0}, false, {}});
  PunctualLight spot;
  spot.type = LightType::Spot;
  spot.position = {1, 2, 3};
  spot.direction = Eigen::Vector3d(1, 0, -1).normalized();
  spot.inner_cone_angle = 0.1;
  spot.outer_cone_angle = 0.3;
  spot.intensity = 42;
  scene.lights.push_back(spot);
  write_scene(file("new.gltf"), scene);
  const Scene again = read_scene(file("new.gltf"));
  ASSERT_EQ(again.meshes.size(), 1u);
  EXPECT_EQ(again.meshes[0].V, mesh.V);
  EXPECT_NEAR(world_positions(again.meshes[0])(0, 2), 2.0, 1e-15);
  EXPECT_NEAR((again.materials[0].emission - Eigen::Vector3d(10, 5, 0)).norm(), 0.0, 1e-12);
  ASSERT_EQ(again.lights.size(), 1u);
  EXPECT_NEAR((again.lights[0].direction - spot.direction).norm(), 0.0, 1e-12);
  EXPECT_NEAR((again.lights[0].position - spot.position).norm(), 0.0, 1e-12);
  EXPECT_EQ(again.lights[0].outer_cone_angle, 0.3);
}

void expect_error_naming(const std::string& path, const std::string& problem) {
  try {
    (void)read_scene(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const lm::Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(problem), std::string::npos) << message;
  }
}

TEST_F(GltfIo, BadInputsThrowNamingTheFile) {
  expect_error_naming(file("missing.gltf"), "cannot open");
  write_text(dir / "garbage.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [");
  expect_error_naming(file("garbage.gltf"), "malformed");

  Builder good = rich_scene();
  const std::string text = good.text();
  write_text(dir / "truncated.gltf", text.substr(0, text.size() / 2));
  expect_error_naming(file("truncated.gltf"), "malformed");

  // A .glb cut short: its buffer runs past the end.
  write_text(dir / "in.gltf", text);
  write_scene(file("whole.glb"), read_scene(file("in.gltf")));
  const std::string glb = read_file_bytes(file("whole.glb"));
  write_text(dir / "truncated.glb", glb.substr(0, glb.size() - 40));
  expect_error_naming(file("truncated.glb"), "");

  Builder nan = rich_scene();
  const float q = std::numeric_limits<float>::quiet_NaN();
  nan.j["meshes"][1]["primitives"][0]["attributes"]["POSITION"] =
      nan.accessor(std::vector<float>{0, 0, 0, q, 0, 0, 0, 0, 1}, 5126, "VEC3", 3);
  write_text(dir / "nan.gltf", nan.text());
  expect_error_naming(file("nan.gltf"), "mesh \"tri\": 1 vertices have NaN positions");

  Builder inf = rich_scene();
  const float big = std::numeric_limits<float>::infinity();
  inf.j["meshes"][1]["primitives"][0]["attributes"]["POSITION"] =
      inf.accessor(std::vector<float>{0, 0, 0, big, 0, 0, 0, 0, 1}, 5126, "VEC3", 3);
  write_text(dir / "inf.gltf", inf.text());
  expect_error_naming(file("inf.gltf"), "infinite positions");

  Builder bad_index = rich_scene();
  bad_index.j["meshes"][0]["primitives"][0]["indices"] = bad_index.accessor(std::vector<uint32_t>{0, 1, 9}, 5125, "SCALAR", 3);
  write_text(dir / "index.gltf", bad_index.text());
  expect_error_naming(file("index.gltf"), "out of range");

  Builder wrong_type = rich_scene();
  wrong_type.j["extensions"]["KHR_lights_punctual"]["lights"][0]["intensity"] = "bright";
  write_text(dir / "type.gltf", wrong_type.text());
  expect_error_naming(file("type.gltf"), "malformed");

  Builder bad_view = rich_scene();
  bad_view.j["accessors"][0]["bufferView"] = 99;
  write_text(dir / "view.gltf", bad_view.text());
  expect_error_naming(file("view.gltf"), "");

  Builder draco = rich_scene();
  draco.j["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  write_text(dir / "draco.gltf", draco.text());
  expect_error_naming(file("draco.gltf"), "KHR_draco_mesh_compression");

  Builder empty;
  empty.j["nodes"] = Json::array({Json{{"name", "nothing"}}});
  empty.j["scenes"] = Json::array({Json{{"nodes", {0}}}});
  write_text(dir / "empty.gltf", empty.text());
  expect_error_naming(file("empty.gltf"), "empty scene");
}

TEST_F(GltfIo, ImpossiblePagesAreErrorsNamingTheFile) {
  Builder beyond = rich_scene();
  beyond.j["meshes"][1]["primitives"][0]["extras"] = Json{{"lightmap_page", 3}};
  write_text(dir / "beyond.gltf", beyond.text());
  expect_error_naming(file("beyond.gltf"), "is on lightmap page 3 but the atlas has 1 page");
  Builder negative = rich_scene();
  negative.j["meshes"][1]["primitives"][0]["extras"] = Json{{"lightmap_page", -1}};
  write_text(dir / "negative.gltf", negative.text());
  expect_error_naming(file("negative.gltf"), "extras.lightmap_page -1 is not a page number");
  Builder count = rich_scene();
  count.j["asset"]["extras"]["lightmap"] = Json{{"resolution", 64}, {"pages", "two"}};
  write_text(dir / "count.gltf", count.text());
  expect_error_naming(file("count.gltf"), "asset.extras.lightmap.pages \"two\" is not a page count");
}

TEST_F(GltfIo, HostileReferencesAndSizesAreRefusedOrIgnored) {
  // A buffer naming a FIFO (tinygltf's own reader would block on it forever) or a device.
  ASSERT_EQ(::mkfifo((dir / "pipe.bin").c_str(), 0600), 0);
  for (const std::string uri : {"pipe.bin", "../../../../../../../../../dev/zero"}) {
    Builder b = rich_scene();
    const std::string text = b.text();
    Json j = Json::parse(text);
    j["buffers"].push_back(Json{{"byteLength", 4}, {"uri", uri}});
    write_text(dir / "reference.gltf", j.dump());
    expect_error_naming(file("reference.gltf"), "not a regular file");
  }
  // An accessor of a billion zeros (no bufferView) in a file of a few kilobytes.
  Builder zeros = rich_scene();
  zeros.j["accessors"].push_back(Json{{"componentType", 5126}, {"count", 1000000000}, {"type", "MAT4"}});
  zeros.j["meshes"][1]["primitives"][0]["attributes"]["COLOR_0"] = zeros.j["accessors"].size() - 1;
  write_text(dir / "zeros.gltf", zeros.text());
  expect_error_naming(file("zeros.gltf"), "is too large");
  // A 33-byte PNG whose header claims 20000 x 20000 texels: not decoded, so the
  // material keeps its factor alone (stb_image would first allocate 1.6 GB).
  std::string png = std::string("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16) + std::string("\0\0\x4e\x20\0\0\x4e\x20\x08\x06\0\0\0", 13);
  png += std::string(4, '\0');
  Builder huge = rich_scene();
  huge.j["images"][0]["uri"] = "data:image/png;base64," + base64(png);
  write_text(dir / "huge.gltf", huge.text());
  const Scene scene = read_scene(file("huge.gltf"));
  EXPECT_EQ(scene.materials[0].albedo, Eigen::Vector3d(0.5, 1.0, 1.0));
  // A hierarchy deeper than the walk's stack allows.
  Builder deep = rich_scene();
  deep.j["nodes"] = Json::array();
  for (int n = 0; n < 1100; ++n) deep.j["nodes"].push_back(n + 1 < 1100 ? Json{{"children", {n + 1}}} : Json{{"mesh", 0}});
  write_text(dir / "deep.gltf", deep.text());
  expect_error_naming(file("deep.gltf"), "deeper than 1024 levels");
}

TEST_F(GltfIo, SidecarBufferAndExternalImageFollowTheFileToAnotherFolder) {
  Builder b = rich_scene();
  // The buffer as a sidecar .bin and the texture as a PNG file beside the .gltf.
  std::ofstream(dir / "data.bin", std::ios::binary) << b.bin;
  const std::string png = unbase64(kRedBluePng);
  std::ofstream(dir / "tex.png", std::ios::binary) << png;
  Json j = b.j;
  j["buffers"] = Json::array({Json{{"byteLength", b.bin.size()}, {"uri", "data.bin"}}});
  j["images"] = Json::array({Json{{"uri", "tex.png"}}});
  write_text(dir / "in.gltf", j.dump());
  const Scene scene = read_scene(file("in.gltf"));
  ASSERT_EQ(scene.images.size(), 1u);
  EXPECT_EQ(scene.images[0].bytes, png);  // the file beside the .gltf was found
  EXPECT_EQ(scene.images[0].name, (dir / "tex.png").generic_string());
  fs::create_directories(dir / "sub");
  write_scene(file("sub/out.gltf"), scene);
  const Json after = read_json(file("sub/out.gltf"));
  EXPECT_EQ(after["images"][0]["uri"], "../tex.png");
  EXPECT_EQ(after["buffers"][0]["uri"].get<std::string>().rfind("data:", 0), 0u);  // embedded
  const Scene again = read_scene(file("sub/out.gltf"));
  EXPECT_EQ(again.images[0].bytes, png);
  expect_same_meshes(scene, again);
}

// Runs `body` with file descriptor `fd` (0 or 1) redirected to `path`.
template <class Body>
void with_redirected(int fd, const std::string& path, Body body) {
  std::fflush(nullptr);
  const int saved = ::dup(fd);
  FILE* file = std::fopen(path.c_str(), fd == 0 ? "rb" : "wb");
  ASSERT_NE(file, nullptr);
  ::dup2(::fileno(file), fd);
  body();
  std::cout.flush();
  std::fflush(nullptr);
  ::dup2(saved, fd);
  ::close(saved);
  std::fclose(file);
  if (fd == 0) std::cin.clear();
}

TEST_F(GltfIo, DashReadsAndWritesGlbOnStandardStreams) {
  Builder b = rich_scene();
  write_text(dir / "in.gltf", b.text());
  const Scene scene = read_scene(file("in.gltf"));
  with_redirected(1, file("stdout.glb"), [&] { write_scene("-", scene); });
  EXPECT_EQ(read_file_bytes(file("stdout.glb")).substr(0, 4), "glTF");
  Scene from_stdin;
  with_redirected(0, file("stdout.glb"), [&] { from_stdin = read_scene("-"); });
  expect_same_meshes(scene, from_stdin);
  EXPECT_EQ(from_stdin.source_path, "-");
}

TEST_F(GltfIo, FailedWriteLeavesNoFile) {
  Scene scene;
  EXPECT_THROW(write_scene(file("out.xyz"), scene), lm::Error);
  EXPECT_FALSE(fs::exists(file("out.xyz")));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 0);
}

}  // namespace
}  // namespace lm::scene
