#include "compose/engine_lightmap.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"

namespace lm::compose {
namespace {

// The sRGB decode (IEC 61966-2-1), written out here as an engine applies it.
double srgb_decode(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

TEST(EngineImage, DecodedTexelTimesIntensityIsTheIrradiance) {
  Image map(4, 1, lightmap_channels(), 0.0f);
  const float lux[4] = {0.0f, 0.05f, 3.0f, 120.0f};
  for (int x = 0; x < 4; ++x) map.at(0, x, 0) = map.at(1, x, 0) = lux[x];
  map.at(2, 3, 0) = 60.0f;
  const EngineImage out = engine_image(map);
  EXPECT_EQ(out.intensity, 120.0) << "the brightest channel maps to 1: nothing clips";
  for (int x = 0; x < 4; ++x) {
    // 8-bit storage: one level of the sRGB curve is at most 1/255 encoded, so
    // the decoded error is bounded by the curve's slope there.
    const double stored = std::round(out.picture.at(0, x, 0) * 255.0) / 255.0;
    const double slope = 2.4 / 1.055 * std::pow((stored + 0.055) / 1.055, 1.4) + 1 / 12.92;
    EXPECT_NEAR(out.intensity * srgb_decode(stored), lux[x], out.intensity * slope * 0.5 / 255.0) << x;
  }
  EXPECT_NEAR(out.intensity * srgb_decode(out.picture.at(2, 3, 0)), 60.0, 1e-3);
  EXPECT_FALSE(out.picture.has_channel("A"));
}

TEST(EngineImage, BlackLightmapHasIntensityOne) {
  const EngineImage out = engine_image(Image(2, 2, lightmap_channels(), 0.0f));
  EXPECT_EQ(out.intensity, 1.0);
  EXPECT_EQ(out.picture.at(1, 1, 1), 0.0f);
}

TEST(GiveReceiversMaterials, OnlyReceiversWithoutOneGetASharedWhiteMaterial) {
  scene::Scene scene;
  scene::Mesh receiver;
  receiver.V = scene::MatrixX3d::Zero(3, 3);
  receiver.UV1 = scene::MatrixX2d::Zero(3, 2);
  scene.meshes = {receiver, receiver, receiver};
  scene.meshes[2].material = 0;
  scene.meshes[1].UV1.resize(0, 2);  // not in the lightmap
  scene.materials.push_back(scene::Material{"stone", {0.3, 0.3, 0.3}, {0, 0, 0}, false, {}});
  EXPECT_EQ(give_receivers_materials(scene), 1);
  EXPECT_EQ(scene.meshes[0].material, 1);
  EXPECT_EQ(scene.meshes[1].material, -1);
  EXPECT_EQ(scene.meshes[2].material, 0);
  EXPECT_EQ(scene.materials[1].albedo, Eigen::Vector3d(1, 1, 1));
}

TEST(GivePagesOwnMaterials, AMaterialOnSeveralPagesGetsOneCopyPerFurtherPage) {
  scene::Scene scene;
  scene.atlas.pages = 3;
  scene::Mesh receiver;
  receiver.V = scene::MatrixX3d::Zero(3, 3);
  receiver.UV1 = scene::MatrixX2d::Zero(3, 2);
  receiver.material = 0;
  scene.meshes = {receiver, receiver, receiver, receiver, receiver};
  scene.meshes[0].lightmap_page = 2, scene.meshes[1].lightmap_page = 1, scene.meshes[2].lightmap_page = 2;
  scene.meshes[3].material = 1;  // only on page 0: keeps its material
  scene.meshes[4].UV1.resize(0, 2), scene.meshes[4].lightmap_page = 0;  // not in the lightmap
  scene.materials = {scene::Material{"stone", {0.3, 0.3, 0.3}, {0, 0, 0}, false, {}},
                     scene::Material{"wood", {0.5, 0.4, 0.3}, {0, 0, 0}, false, {}}};
  EXPECT_EQ(give_pages_own_materials(scene), 1);  // stone on pages 1 and 2: page 1 keeps it
  EXPECT_EQ(scene.meshes[1].material, 0);
  EXPECT_EQ(scene.meshes[0].material, 2);
  EXPECT_EQ(scene.meshes[2].material, 2);
  EXPECT_EQ(scene.meshes[3].material, 1);
  EXPECT_EQ(scene.meshes[4].material, 0);
  ASSERT_EQ(scene.materials.size(), 3u);
  EXPECT_EQ(scene.materials[2].name, "stone");
  EXPECT_EQ(scene.materials[2].albedo, scene.materials[0].albedo);
  EXPECT_EQ(scene.materials[2].copy_of, 0);
  EXPECT_EQ(give_pages_own_materials(scene), 0) << "every material is on one page now";
}

}  // namespace
}  // namespace lm::compose
