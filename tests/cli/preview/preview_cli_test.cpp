// End-to-end runs of `preview` on a shipped scene given planar lightmap UVs.
#include <gtest/gtest.h>

#include "../tool_runner.h"
#include "exr/exr_io.h"
#include "exr/png_io.h"
#include "scene/scene_io.h"

namespace lm::test {
namespace {

namespace fs = std::filesystem;

// plane_directional.gltf (4 m plane, x, z in [-2, 2]) with TEXCOORD_1 = ((x + 2) / 4, (z + 2) / 4).
std::string plane_with_lightmap_uvs(const fs::path& dir) {
  scene::Scene scene = scene::read_scene(LM_SOURCE_DIR "/scenes/plane_directional.gltf");
  for (scene::Mesh& mesh : scene.meshes) {
    const scene::MatrixX3d P = scene::world_positions(mesh);
    mesh.UV1.resize(P.rows(), 2);
    for (Eigen::Index i = 0; i < P.rows(); ++i) mesh.UV1.row(i) << (P(i, 0) + 2) / 4, (P(i, 2) + 2) / 4;
  }
  const std::string path = (dir / "plane.gltf").string();
  scene::write_scene(path, scene);
  return path;
}

std::string constant_lightmap(const fs::path& dir, float lux) {
  const std::string path = (dir / "lightmap.exr").string();
  exr::write_exr(path, Image(16, 16, {"R", "G", "B", "A"}, lux));
  return path;
}

TEST(PreviewCli, ViewOfAnEvenlyLitPlaneIsEven) {
  const fs::path dir = scratch_dir();
  const std::string png = (dir / "view.png").string();
  const ToolRun result = run("preview", plane_with_lightmap_uvs(dir) + " " + constant_lightmap(dir, 8.0f) + " --size 64 -o " + png);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Image view = exr::read_png(png);
  EXPECT_EQ(view.width, 64);
  EXPECT_EQ(view.height, 48);
  // Looking down at the plane's centre: lit texels all show the same value.
  EXPECT_GT(view.at(1, 32, 24), 0.5f);
  EXPECT_NEAR(view.at(1, 32, 24), view.at(1, 34, 26), 1.0f / 255);
}

TEST(PreviewCli, SideBySideIsTwoViewsWide) {
  const fs::path dir = scratch_dir();
  const std::string scene = plane_with_lightmap_uvs(dir), lightmap = constant_lightmap(dir, 8.0f);
  const std::string png = (dir / "both.png").string();
  const ToolRun result = run("preview", scene + " " + lightmap + " --compare " + scene + " --compare-lightmap " + lightmap +
                                            " --size 64 -o " + png);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(exr::read_png(png).width, 64 + 8 + 64);
}

TEST(PreviewCli, LayoutPictureShowsTheChart) {
  const fs::path dir = scratch_dir();
  const std::string png = (dir / "layout.png").string();
  const ToolRun result = run("preview", "--layout " + plane_with_lightmap_uvs(dir) + " --size 32 -o " + png);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Image layout = exr::read_png(png);
  EXPECT_GT(layout.at(0, 16, 16) + layout.at(1, 16, 16) + layout.at(2, 16, 16), 0.5f);
}

TEST(PreviewCli, MissingLightmapIsAOneLineErrorAndNoPicture) {
  const fs::path dir = scratch_dir();
  const std::string png = (dir / "view.png").string();
  const ToolRun result = run("preview", plane_with_lightmap_uvs(dir) + " " + (dir / "absent.exr").string() + " -o " + png);
  expect_one_line_error(result, "absent.exr");
  EXPECT_FALSE(fs::exists(png));
}

}  // namespace
}  // namespace lm::test
