// What the glTF writer adds for engines: TEXCOORD_0 where a mesh has only
// lightmap UVs, and the finished lightmap (MOZ_lightmap, FB_materials_lightmap,
// ADLM_lightmap_warp) as a file beside a .gltf or inside a .glb. Checked
// on the JSON written and with tinygltf, an independent reader.
#include <tiny_gltf.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/atomic_write.h"
#include "core/test_scratch.h"
#include "exr/png_io.h"
#include "scene/gltf_buffer.h"
#include "scene/scene_io.h"

namespace lm::scene {
namespace {

using Json = nlohmann::ordered_json;

// Two receivers (materials 0 and 1, one of them used twice) and an emitter (material 2).
Scene lightmapped_scene() {
  Scene scene;
  for (int k = 0; k < 3; ++k) {
    Mesh mesh;
    mesh.name = "quad" + std::to_string(k);
    mesh.V.resize(4, 3);
    mesh.V << 0, 0, k, 1, 0, k, 1, 1, k, 0, 1, k;
    mesh.F.resize(2, 3);
    mesh.F << 0, 1, 2, 0, 2, 3;
    mesh.UV1.resize(4, 2);
    mesh.UV1 << 0.125, 0.25, 0.5, 0.25, 0.5, 0.75, 0.125, 0.75;
    mesh.material = k;
    scene.meshes.push_back(mesh);
  }
  scene.meshes.push_back(scene.meshes[1]);
  scene.materials = {Material{"wall", {0.8, 0.8, 0.8}, {0, 0, 0}, false, {}}, Material{"floor", {0.5, 0.4, 0.3}, {0, 0, 0}, false, {}},
                     Material{"lamp", {1, 1, 1}, {5, 5, 5}, false, {}}};
  Image texels(4, 2, {"R", "G", "B"});
  texels.channel("G").texels[3] = 1.0f;
  EngineLightmap lightmap;
  lightmap.png = {"out lightmap.png", exr::png_bytes("lightmap", texels)};
  lightmap.intensity = 40.0;
  scene.engine_lightmaps = {lightmap};
  return scene;
}

WarpMap identity_warp_map() {
  Image nodes(3, 3, {"R", "G", "B"});
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      nodes.at(0, i, j) = float(i) / 2.0f;
      nodes.at(1, i, j) = float(j) / 2.0f;
    }
  return WarpMap{{"warp.png", exr::png_bytes("warp", nodes, exr::PngDepth::Sixteen)}, "warp.exr", 3, 3};
}

Json gltf_json(const std::string& path) { return Json::parse(read_file_bytes(path)); }

// The JSON and BIN chunks of a .glb (glTF 2.0 §4.4), read by hand.
std::pair<Json, std::string> glb_chunks(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  std::uint32_t json_length = 0;
  std::memcpy(&json_length, bytes.data() + 12, 4);
  const std::string bin_chunk = bytes.substr(20 + json_length);
  std::uint32_t bin_length = 0;
  std::memcpy(&bin_length, bin_chunk.data(), 4);
  return {Json::parse(bytes.substr(20, json_length)), bin_chunk.substr(8, bin_length)};
}

// The header's lengths are uint32: a .glb past 4 GiB cannot be written
// (sizes only; the container itself is never built that large).
TEST(GltfWrite, GlbSizeCountsPaddedChunksAndItsLimitIsTheHeadersUint32) {
  EXPECT_EQ(glb_bytes(5, 0), 12u + 8u + 8u);
  EXPECT_EQ(glb_bytes(8, 1), 12u + 8u + 8u + 8u + 4u);
  EXPECT_LE(glb_bytes(kMaxGlbBytes - 64, 0), kMaxGlbBytes);
  EXPECT_GT(glb_bytes(kMaxGlbBytes - 64, 64), kMaxGlbBytes);
}

TEST(GltfWrite, MeshWithOnlyLightmapUvsGetsThemAsTexcoord0Too) {
  const lm::testing::ScratchDir dir;
  const std::string path = (dir / "atlas.gltf").string();
  Scene scene = lightmapped_scene();
  scene.engine_lightmaps.clear();
  scene.meshes[0].UV0 = MatrixX2d::Constant(4, 2, 0.5);  // has its own material UVs: kept
  write_scene(path, scene);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error, warning;
  ASSERT_TRUE(loader.LoadASCIIFromFile(&model, &error, &warning, path)) << error;
  for (const auto& mesh : model.meshes) {
    const auto& attributes = mesh.primitives[0].attributes;
    EXPECT_EQ(attributes.count("TEXCOORD_0"), 1u) << mesh.name;
    EXPECT_EQ(attributes.count("TEXCOORD_1"), 1u) << mesh.name;
  }
  const Scene again = read_scene(path);
  EXPECT_EQ(again.meshes[0].UV0, scene.meshes[0].UV0);
  for (std::size_t m = 1; m < again.meshes.size(); ++m) {
    EXPECT_EQ(again.meshes[m].UV0, scene.meshes[m].UV1) << m;
    EXPECT_EQ(again.meshes[m].UV1, scene.meshes[m].UV1) << m;
  }
}

TEST(GltfWrite, LightmapIsReferencedFromEveryReceivingMaterialBesideTheGltf) {
  const lm::testing::ScratchDir dir;
  const std::string path = (dir / "final.gltf").string();
  write_scene(path, lightmapped_scene());
  const Json j = gltf_json(path);
  ASSERT_EQ(j["images"].size(), 1u);
  EXPECT_EQ(j["images"][0]["uri"], "out%20lightmap.png");
  const Json& sampler = j["samplers"][j["textures"][0]["sampler"].get<std::size_t>()];
  EXPECT_EQ(sampler["magFilter"], 9729);
  EXPECT_EQ(sampler["minFilter"], 9729);
  EXPECT_EQ(sampler["wrapS"], 33071);
  EXPECT_EQ(sampler["wrapT"], 33071);
  for (const int m : {0, 1}) {
    const Json& extensions = j["materials"][m]["extensions"];
    EXPECT_EQ(extensions["MOZ_lightmap"], (Json{{"index", 0}, {"texCoord", 1}, {"intensity", 40.0}}));
    EXPECT_EQ(extensions["FB_materials_lightmap"]["lightmapTexture"], (Json{{"index", 0}, {"texCoord", 1}}));
    // FB multiplies the base colour by factor * texel: E / pi, the Lambertian radiance.
    EXPECT_DOUBLE_EQ(extensions["FB_materials_lightmap"]["lightmapFactor"][1].get<double>(), 40.0 / M_PI);
  }
  EXPECT_FALSE(j["materials"][2].contains("extensions") && j["materials"][2]["extensions"].contains("MOZ_lightmap"))
      << "an emitter gets no lightmap";
  const Json& used = j["extensionsUsed"];
  for (const char* name : {"MOZ_lightmap", "FB_materials_lightmap"})
    EXPECT_NE(std::find(used.begin(), used.end(), name), used.end()) << name;
  EXPECT_FALSE(j.contains("extensionsRequired")) << "a stock loader may ignore the lightmap and still draw the scene";
}

TEST(GltfWrite, GlbCarriesTheLightmapImageInItsBinChunk) {
  const lm::testing::ScratchDir dir;
  const std::string path = (dir / "final.glb").string();
  const Scene scene = lightmapped_scene();
  write_scene(path, scene);
  const auto [j, bin] = glb_chunks(path);
  const Json& image = j["images"][0];
  EXPECT_FALSE(image.contains("uri"));
  EXPECT_EQ(image["mimeType"], "image/png");
  const Json& view = j["bufferViews"][image["bufferView"].get<std::size_t>()];
  EXPECT_EQ(bin.substr(view["byteOffset"].get<std::size_t>(), view["byteLength"].get<std::size_t>()),
            scene.engine_lightmaps[0].png.bytes);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error, warning;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &error, &warning, path)) << error;
  EXPECT_EQ(model.images[0].width, 4);
  EXPECT_EQ(model.images[0].height, 2);
}

TEST(GltfWrite, WarpLayoutIsRequiredAndRecordedInTheExtras) {
  const lm::testing::ScratchDir dir;
  const std::string path = (dir / "final.gltf").string();
  Scene scene = lightmapped_scene();
  scene.engine_lightmaps[0].warp = identity_warp_map();
  write_scene(path, scene);
  const Json j = gltf_json(path);
  EXPECT_EQ(j["extensionsRequired"], Json{"ADLM_lightmap_warp"});
  EXPECT_NE(std::find(j["extensionsUsed"].begin(), j["extensionsUsed"].end(), "ADLM_lightmap_warp"), j["extensionsUsed"].end());
  EXPECT_EQ(j["asset"]["extras"]["lightmap"]["warp"],
            (Json{{"exr", "warp.exr"}, {"png", "warp.png"}, {"width", 3}, {"height", 3}}));
  const Json& warp = j["materials"][0]["extensions"]["MOZ_lightmap"]["extensions"]["ADLM_lightmap_warp"];
  EXPECT_EQ(warp["width"], 3);
  EXPECT_EQ(warp["height"], 3);
  EXPECT_EQ(j["materials"][1]["extensions"]["FB_materials_lightmap"]["lightmapTexture"]["extensions"]["ADLM_lightmap_warp"],
            warp);
  const Json& texture = j["textures"][warp["warpTexture"]["index"].get<std::size_t>()];
  EXPECT_EQ(j["images"][texture["source"].get<std::size_t>()]["uri"], "warp.png");
  EXPECT_EQ(j["samplers"][texture["sampler"].get<std::size_t>()]["magFilter"], 9728) << "nodes are fetched, never blended";
}

}  // namespace
}  // namespace lm::scene
