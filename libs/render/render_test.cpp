#include "render/render.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/test_scratch.h"
#include "exr/png_io.h"
#include "render/layout_picture.h"

namespace lm::render {
namespace {

// A 2 m × 2 m floor at y = 0 facing up (+Y), TEXCOORD_1 = ((x + 1) / 2, (z + 1) / 2).
scene::Scene floor_scene(double albedo) {
  scene::Scene scene;
  scene::Mesh floor;
  floor.V.resize(4, 3);
  floor.V << -1, 0, -1, 1, 0, -1, 1, 0, 1, -1, 0, 1;
  floor.UV1.resize(4, 2);
  floor.UV1 << 0, 0, 1, 0, 1, 1, 0, 1;
  floor.F.resize(2, 3);
  floor.F << 0, 2, 1, 0, 3, 2;  // counter-clockwise seen from +Y
  floor.material = 0;
  scene::Material material;
  material.albedo = Eigen::Vector3d::Constant(albedo);
  scene.materials.push_back(material);
  scene.meshes.push_back(floor);
  return scene;
}

Camera top_down(int size) {
  Camera camera;
  camera.eye = {0, 3, 0};
  camera.target = {0, 0, 0};
  camera.up = {0, 0, -1};
  camera.fov_y_degrees = 30;
  camera.width = camera.height = size;
  return camera;
}

Image constant_lightmap(float lux) {
  Image lightmap(8, 8, {"R", "G", "B", "A"}, lux);
  return lightmap;
}

// The lightmap of a one-page atlas.
std::vector<LightmapPage> one_page(const Image& lightmap, const warp::WarpGrid* warp = nullptr) {
  return {{&lightmap, warp}};
}

TEST(Render, RadianceIsAlbedoTimesIrradianceOverPi) {
  const Image radiance = render_radiance(prepare_render(floor_scene(0.5)), one_page(constant_lightmap(100.0f)), top_down(32));
  // A Lambertian surface of albedo rho under irradiance E has radiance rho E / pi (docs/conventions.md).
  EXPECT_NEAR(radiance.at(0, 16, 16), 0.5 * 100.0 / M_PI, 1e-4);
}

TEST(Render, ThroughAnAffineWarpTheViewIsThatOfTheWarpedUvs) {
  // Bilinear cells reproduce an affine map exactly, so reading the lightmap
  // through the warp shows what a mesh whose UVs went through it shows.
  Image lightmap(16, 16, {"R", "G", "B", "A"}, 0.0f);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) lightmap.at(c, x, y) = float(10 * x + y);
  const warp::WarpGrid squeeze = warp::warp_from_function(
      8, 8, [](const Eigen::Vector2d& p) { return Eigen::Vector2d(0.1 + 0.7 * p.x() + 0.1 * p.y(), 0.05 + 0.9 * p.y()); });
  const Image warped = render_radiance(prepare_render(floor_scene(1.0)), one_page(lightmap, &squeeze), top_down(32));
  scene::Scene mapped = floor_scene(1.0);
  for (Eigen::Index v = 0; v < 4; ++v) mapped.meshes[0].UV1.row(v) = squeeze.map(mapped.meshes[0].UV1.row(v).transpose()).transpose();
  const Image direct = render_radiance(prepare_render(mapped), one_page(lightmap), top_down(32));
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) EXPECT_NEAR(warped.at(0, x, y), direct.at(0, x, y), 1e-3) << x << ", " << y;
  EXPECT_GT(warped.at(0, 24, 16), warped.at(0, 8, 16));  // not a constant picture
}

TEST(Render, LightmapUIncreasesWithWorldX) {
  Image lightmap = constant_lightmap(0.0f);
  for (int y = 0; y < 8; ++y)
    for (int x = 4; x < 8; ++x)
      for (int c = 0; c < 3; ++c) lightmap.at(c, x, y) = 200.0f;
  // Looking down with -Z up on screen, +X world is to the right of the picture.
  const Image radiance = render_radiance(prepare_render(floor_scene(1.0)), one_page(lightmap), top_down(32));
  EXPECT_LT(radiance.at(0, 4, 16), 1e-6);
  EXPECT_NEAR(radiance.at(0, 28, 16), 200.0 / M_PI, 1e-3);
}

TEST(Render, MissesAreBlack) {
  Camera camera = top_down(16);
  camera.target = {0, 3, -10};  // looking at the horizon, away from the floor
  camera.up = {0, 1, 0};
  const Image radiance = render_radiance(prepare_render(floor_scene(1.0)), one_page(constant_lightmap(1.0f)), camera);
  EXPECT_EQ(radiance.at(1, 8, 2), 0.0f);
}

TEST(Render, TexelGridDarkensTexelBorders) {
  RenderOptions options;
  options.texel_grid = true;
  options.samples_per_side = 1;
  const Image plain = render_radiance(prepare_render(floor_scene(1.0)), one_page(constant_lightmap(10.0f)), top_down(256));
  const Image grid = render_radiance(prepare_render(floor_scene(1.0)), one_page(constant_lightmap(10.0f)), top_down(256), options);
  int darker = 0;
  for (std::size_t i = 0; i < grid.texel_count(); ++i) darker += grid.channels[0].texels[i] < plain.channels[0].texels[i];
  EXPECT_GT(darker, 256 * 2);        // the lines of an 8×8 grid are visible ...
  EXPECT_LT(darker, 256 * 256 / 2);  // ... and do not cover the picture
}

TEST(Render, BackFacesOfSingleSidedMaterialsAreCulled) {
  // A second floor 1 m above the first, facing down: from above, the camera looks at its back.
  scene::Scene scene = floor_scene(1.0);
  scene.meshes[0].UV1.setConstant(0.1);  // the lower floor reads the lightmap's left half
  scene::Mesh upper = scene.meshes[0];
  upper.F.col(1).swap(upper.F.col(2));
  upper.to_world = Eigen::Translation3d(0, 1, 0) * Eigen::Affine3d::Identity();
  upper.UV1.setConstant(0.9);  // the upper one its right half
  scene.meshes.push_back(upper);
  Image lightmap = constant_lightmap(100.0f);
  for (int y = 0; y < 8; ++y)
    for (int x = 4; x < 8; ++x)
      for (int c = 0; c < 3; ++c) lightmap.at(c, x, y) = 300.0f;
  // Single-sided: the ray passes through the upper floor's back and shows the lower floor (E = 100).
  EXPECT_NEAR(render_radiance(prepare_render(scene), one_page(lightmap), top_down(32)).at(0, 16, 16), 100.0 / M_PI, 1e-3);
  // Double-sided: the upper floor's back is what the camera sees (E = 300).
  scene.materials[0].double_sided = true;
  EXPECT_NEAR(render_radiance(prepare_render(scene), one_page(lightmap), top_down(32)).at(0, 16, 16), 300.0 / M_PI, 1e-3);
}

TEST(Render, TexturedAlbedoShadesEachPixel) {
  // The floor's TEXCOORD_0 spans a 2 x 1 texture, red | blue: its left half red, its right half blue.
  scene::Scene scene = floor_scene(0.5);
  scene.meshes[0].UV0 = scene.meshes[0].UV1;
  scene.materials[0].base_color_texture.image = 0;
  scene.materials[0].base_color_texture.wrap_u = scene::Wrap::ClampToEdge;
  const lm::testing::ScratchDir dir;
  Image texture(2, 1, {"R", "G", "B"}, 0.0f);
  texture.at(0, 0, 0) = 1;
  texture.at(2, 1, 0) = 1;
  exr::write_png((dir / "rb.png").string(), texture);
  scene.images.push_back({"rb.png", read_file_bytes((dir / "rb.png").string())});
  const RenderScene prepared = prepare_render(scene);
  EXPECT_TRUE(prepared.albedo.warnings().empty());
  const Image radiance = render_radiance(prepared, one_page(constant_lightmap(100.0f)), top_down(32));
  EXPECT_NEAR(radiance.at(0, 2, 16), 0.5 * 100.0 / M_PI, 1e-4);  // x = -0.9: red, factor 0.5
  EXPECT_EQ(radiance.at(2, 2, 16), 0.0f);
  EXPECT_NEAR(radiance.at(2, 29, 16), 0.5 * 100.0 / M_PI, 1e-4);
  EXPECT_EQ(radiance.at(0, 29, 16), 0.0f);
}

// floor_scene's floor as two meshes on two lightmap pages: x < 0 on page 0, x > 0 on page 1, each
// laid out over the whole of its page.
scene::Scene two_page_floor() {
  scene::Scene scene = floor_scene(1.0);
  scene::Mesh& left = scene.meshes[0];
  left.V << -1, 0, -1, 0, 0, -1, 0, 0, 1, -1, 0, 1;
  scene::Mesh right = left;
  right.V.col(0).array() += 1.0;
  right.lightmap_page = 1;
  scene.meshes.push_back(right);
  scene.atlas.pages = 2;
  return scene;
}

TEST(Render, EachMeshIsLitByItsPagesLightmap) {
  const Image page0 = constant_lightmap(100.0f), page1 = constant_lightmap(300.0f);
  // Page 1 alone is read through a warp that sends all of it to the lightmap's right quarter.
  Image gradient = constant_lightmap(0.0f);
  for (int y = 0; y < 8; ++y)
    for (int x = 4; x < 8; ++x)
      for (int c = 0; c < 3; ++c) gradient.at(c, x, y) = 500.0f;
  const warp::WarpGrid right_quarter = warp::warp_from_function(
      4, 4, [](const Eigen::Vector2d& p) { return Eigen::Vector2d(0.75 + 0.25 * p.x(), p.y()); });
  const RenderScene prepared = prepare_render(two_page_floor());
  const Image radiance = render_radiance(prepared, {{&page0, nullptr}, {&page1, nullptr}}, top_down(32));
  // Looking down, world x < 0 is the picture's left half.
  EXPECT_NEAR(radiance.at(0, 8, 16), 100.0 / M_PI, 1e-3);
  EXPECT_NEAR(radiance.at(0, 24, 16), 300.0 / M_PI, 1e-3);
  const Image warped = render_radiance(prepared, {{&gradient, nullptr}, {&gradient, &right_quarter}}, top_down(32));
  EXPECT_LT(warped.at(0, 4, 16), 1e-6);  // page 0 reads the black left half at u < 1/2
  for (int x : {17, 20, 28}) EXPECT_NEAR(warped.at(0, x, 16), 500.0 / M_PI, 1e-3) << x;
}

TEST(Render, LightmapsOtherThanOnePerPageAreAnError) {
  const Image lightmap = constant_lightmap(1.0f);
  EXPECT_THROW(render_radiance(prepare_render(two_page_floor()), one_page(lightmap), top_down(8)), Error);
  EXPECT_THROW(render_radiance(prepare_render(floor_scene(1.0)), {{&lightmap}, {&lightmap}}, top_down(8)), Error);
}

TEST(Camera, GltfCameraLooksDownItsMinusZWithItsFieldOfView) {
  scene::Camera gltf;
  gltf.position = {0, 3, 0};
  gltf.forward = {0, -1, 0};
  gltf.up = {0, 0, -1};
  gltf.yfov = 30 * M_PI / 180;
  const Camera view = scene_camera(gltf, 32, 32);
  const Camera reference = top_down(32);
  for (int p = 0; p < 32; p += 7)
    EXPECT_LT((primary_direction(view, p, 31 - p) - primary_direction(reference, p, 31 - p)).norm(), 1e-12) << p;
  EXPECT_EQ(view.eye, reference.eye);
}

TEST(Render, AutoExposureMapsThe99thPercentileTo09) {
  Image radiance(10, 10, {"R", "G", "B"}, 2.0f);
  EXPECT_NEAR(auto_exposure_scale(radiance), 0.45, 1e-6);
  EXPECT_NEAR(auto_exposure_scale(radiance, 1.0), 0.9, 1e-6);
}

TEST(Render, SideBySidePutsTheSecondPictureRightOfTheGap) {
  const Image both = side_by_side(Image(3, 2, {"R", "G", "B"}, 0.2f), Image(4, 5, {"R", "G", "B"}, 0.7f), 2);
  EXPECT_EQ(both.width, 9);
  EXPECT_EQ(both.height, 5);
  EXPECT_FLOAT_EQ(both.at(0, 0, 0), 0.2f);
  EXPECT_FLOAT_EQ(both.at(0, 3, 0), 0.0f);
  EXPECT_FLOAT_EQ(both.at(0, 5, 4), 0.7f);
}

TEST(Camera, MalformedCameraIsAnError) {
  EXPECT_THROW(parse_camera("1,2,3", Camera{}), Error);
  EXPECT_THROW(parse_camera("1,2,x,0,0,0", Camera{}), Error);
  EXPECT_THROW(parse_camera("1,1,1,1,1,1", Camera{}), Error);
  EXPECT_EQ(parse_camera("1,2,3,0,0,0,60", Camera{}).fov_y_degrees, 60.0);
}

TEST(LayoutPicture, ChartsAreColouredAndUnusedSpaceIsBlack) {
  scene::Scene scene = floor_scene(1.0);
  scene.meshes[0].UV1 *= 0.5;  // the chart covers the top-left quarter
  LayoutPictureOptions options;
  options.size = 64;
  const Image picture = layout_picture(scene, nullptr, options);
  EXPECT_GT(picture.at(0, 10, 10), 0.3f);
  EXPECT_EQ(picture.at(0, 50, 50), 0.0f);
  EXPECT_EQ(picture.at(1, 10, 50), 0.0f);
}

TEST(LayoutPicture, ShowsTheChartsOfTheSelectedPageAlone) {
  scene::Scene scene = two_page_floor();
  scene.meshes[0].UV1 *= 0.5;                                        // page 0: the top-left quarter
  scene.meshes[1].UV1 = (scene.meshes[1].UV1.array() * 0.5 + 0.5).matrix();  // page 1: the bottom-right quarter
  LayoutPictureOptions options;
  options.size = 64;
  const Image first = layout_picture(scene, nullptr, options);
  EXPECT_GT(first.at(0, 10, 10), 0.3f);
  EXPECT_EQ(first.at(0, 50, 50), 0.0f);
  scene::select_page(scene, 1, "floor.gltf");
  const Image second = layout_picture(scene, nullptr, options);
  EXPECT_EQ(second.at(0, 10, 10), 0.0f);
  EXPECT_GT(second.at(0, 50, 50), 0.3f);
}

}  // namespace
}  // namespace lm::render
