// End-to-end runs of `compose` on small real EXR layers in a scratch folder.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../room_pages.h"
#include "../tool_runner.h"
#include "exr/exr_io.h"
#include "compose/seams.h"
#include "compose/testing/unwrapped_cube.h"
#include "exr/png_io.h"
#include "scene/scene_io.h"

namespace lm {
namespace {

namespace fs = std::filesystem;
using test::expect_one_line_error;
using test::run;

constexpr int kSize = 12;
// The cube's seams are all 90° creases, which compose leaves alone by default.
const std::string kEverySeam = " --seam-max-angle 180";

// A 12×12 layer: a chart in columns and rows 3..8, `value` (+ x/10 in R) there, gutter black.
Image layer_image(float value, int size = kSize) {
  Image image(size, size, lightmap_channels(), 0.0f);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      if (x >= 3 && x <= 8 && y >= 3 && y <= 8) {
        image.at(0, x, y) = value + x / 10.0f;
        image.at(1, x, y) = value;
        image.at(2, x, y) = value;
        image.at(3, x, y) = 1.0f;
      }
  return image;
}

std::string write_layer(const fs::path& dir, const std::string& name, const Image& image) {
  const std::string path = (dir / (name + ".exr")).string();
  exr::write_exr(path, image);
  return path;
}

// The unwrapped cube with its atlas settings, written to DIR/cube.gltf, and
// its lightmap to DIR/direct.exr.
struct CubeFiles {
  compose::fixture::UnwrappedCube cube;
  std::string gltf, direct;
};

CubeFiles write_cube(const fs::path& dir, int padding) {
  CubeFiles files{compose::fixture::unwrapped_cube(), (dir / "cube.gltf").string(), ""};
  files.cube.scene.atlas.resolution = compose::fixture::kWidth;
  files.cube.scene.atlas.padding = padding;
  files.cube.scene.atlas.texels_per_unit = 12.0;
  scene::write_scene(files.gltf, files.cube.scene);
  files.direct = write_layer(dir, "direct", compose::fixture::cube_lightmap(files.cube));
  return files;
}

// Channel `name` at texel (x, y): EXR files list channels alphabetically, so look them up by name.
float texel(const Image& image, const char* name, int x, int y) {
  return image.channel(name).texels[image.offset(x, y)];
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(ComposeCli, DefaultFormulaHalfOutputWithProvenanceAndTwoTexelGutter) {
  const fs::path dir = test::scratch_dir();
  const std::string d = write_layer(dir, "direct", layer_image(100)), i = write_layer(dir, "indirect", layer_image(20)),
                    a = write_layer(dir, "ao", layer_image(0.5f));
  const fs::path out = dir / "final.exr";
  const test::ToolRun r = run("compose", "--direct " + d + " --indirect " + i + " --ao " + a + " -o " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const exr::ExrFile file = exr::read_exr(out.string());
  EXPECT_EQ(file.attributes.at("tool"), "compose");
  EXPECT_EQ(file.attributes.at("compose:expression"), "((direct + indirect) * ao)");
  EXPECT_EQ(file.attributes.at("compose:dilate"), "2");
  EXPECT_EQ(file.attributes.count("input:" + a), 1u);
  const Image& image = file.image;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const bool is_chart = x >= 3 && x <= 8 && y >= 3 && y <= 8;
      const int distance = std::max({3 - x, x - 8, 3 - y, y - 8, 0});
      EXPECT_EQ(texel(image, "A", x, y), is_chart ? 1.0f : 0.0f);
      if (is_chart) {
        const double expected = (100 + x / 10.0 + 20 + x / 10.0) * (0.5 + x / 10.0);
        EXPECT_NEAR(texel(image, "R", x, y), expected, expected * 1e-3) << x << "," << y;  // half: 11-bit mantissa
        EXPECT_NEAR(texel(image, "G", x, y), 60.0, 0.06);
      } else {
        EXPECT_EQ(texel(image, "G", x, y) != 0.0f, distance <= 2) << x << "," << y;
      }
    }
}

TEST(ComposeCli, ExpressionFloatOutputAndPngPreview) {
  const fs::path dir = test::scratch_dir();
  const std::string d = write_layer(dir, "direct", layer_image(0.125f));
  const fs::path out = dir / "final.exr", png = dir / "final.png";
  const test::ToolRun r = run("compose", "--direct " + d + " --expr '2 * direct' --dilate 0 --pixel-type float -o " +
                                             quoted(out) + " --png " + quoted(png) + " --exposure 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image image = exr::read_exr(out.string()).image;
  EXPECT_FLOAT_EQ(texel(image, "G", 4, 4), 0.25f);
  EXPECT_EQ(texel(image, "G", 2, 4), 0.0f);  // no dilation
  const Image preview = exr::read_png(png.string());
  // G = sRGB(0.25 × 2^1) = 0.7354 → 188 / 255.
  EXPECT_NEAR(texel(preview, "G", 4, 4) * 255.0, 1.055 * std::pow(0.5, 1 / 2.4) * 255.0 - 0.055 * 255.0, 0.51);
  EXPECT_EQ(texel(preview, "G", 0, 0), 0.0f);
}

TEST(ComposeCli, SeamsOfAnUnwrappedCubeVanishAndDilationDefaultsToTheScenePadding) {
  const fs::path dir = test::scratch_dir();
  const CubeFiles files = write_cube(dir, 4);
  const std::string& gltf = files.gltf;
  const std::string& d = files.direct;
  const fs::path plain = dir / "plain.exr", blended = dir / "blended.exr";
  ASSERT_EQ(run("compose", "--direct " + d + " -o " + quoted(plain)).exit_code, 0);
  const test::ToolRun r = run("compose", "--direct " + d + " --seams " + gltf + kEverySeam + " -o " + quoted(blended));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");

  const std::vector<compose::SeamEdge> seams = compose::find_seams(scene::read_scene(gltf), compose::fixture::every_seam());
  ASSERT_EQ(seams.size(), 12u);
  const exr::ExrFile file = exr::read_exr(blended.string());
  EXPECT_EQ(file.attributes.at("compose:dilate"), "4");
  EXPECT_EQ(file.attributes.at("compose:seam_edges"), "12");
  // Channels come back in EXR (alphabetical) order: put R, G, B first for the fixture's check.
  auto rgb = [](const Image& image) {
    Image out(image.width, image.height, {"R", "G", "B"});
    for (const char* c : {"R", "G", "B"}) out.channel(c).texels = image.channel(c).texels;
    return out;
  };
  EXPECT_GT(compose::fixture::surface_mismatch(rgb(exr::read_exr(plain.string()).image), seams, 97), 1.0);
  // 2e-3 from the blend (libs/compose seams_test) plus half rounding on both sides: 2^-11 relative on values up to 12.
  EXPECT_LT(compose::fixture::surface_mismatch(rgb(file.image), seams, 97), 2e-3 + 2 * 12.0 / 2048);
}

// The pipeline passes its layout as --seams on every run: on a boxy scene the
// default angle leaves every seam alone, which the header records and no
// warning repeats; only an angle asked for and matching nothing warns.
TEST(ComposeCli, CreasesLeftAloneWarnOnlyWhenTheAngleWasAskedFor) {
  const fs::path dir = test::scratch_dir();
  const CubeFiles files = write_cube(dir, 4);
  const fs::path by_default = dir / "default.exr", asked = dir / "asked.exr";
  const test::ToolRun quiet = run("compose", "--direct " + files.direct + " --seams " + files.gltf + " -o " + quoted(by_default));
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  const exr::ExrFile file = exr::read_exr(by_default.string());
  EXPECT_EQ(file.attributes.at("compose:seam_edges"), "0");
  EXPECT_EQ(file.attributes.at("compose:seam_creases"), "12");  // the cube's 12 edges, all 90°

  const test::ToolRun warned =
      run("compose", "--direct " + files.direct + " --seams " + files.gltf + " --seam-max-angle 45 -o " + quoted(asked));
  ASSERT_EQ(warned.exit_code, 0) << warned.err;
  EXPECT_EQ(warned.err, "compose: warning: " + files.gltf +
                            ": no UV seams between faces meeting at 45° or less (12 sharper ones left alone; "
                            "nothing to blend)\n");
  EXPECT_EQ(exr::read_exr(asked.string()).attributes.at("compose:seam_creases"), "12");
}

// A direct layer baked by hand on `scene`'s lightmap UVs: every texel whose
// centre lies in a triangle gets a smooth function of its world point plus a
// jump that depends on the side of the cube (its normal), so every cube edge
// shows as a discontinuity, and every seam among them as a visible one.
Image layer_on_layout(const scene::Scene& scene, int resolution) {
  Image image(resolution, resolution, lightmap_channels(), 0.0f);
  for (const scene::Mesh& mesh : scene.meshes) {
    const scene::MatrixX3d world = scene::world_positions(mesh);
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      const Eigen::Vector3d p0 = world.row(mesh.F(f, 0)), p1 = world.row(mesh.F(f, 1)), p2 = world.row(mesh.F(f, 2));
      const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0).normalized();
      const double jump = 2.0 * n.x() - 3.0 * n.y() + 1.0 * n.z();
      const Eigen::Vector2d t0 = mesh.UV1.row(mesh.F(f, 0)), t1 = mesh.UV1.row(mesh.F(f, 1)), t2 = mesh.UV1.row(mesh.F(f, 2));
      const double area = (t1 - t0).x() * (t2 - t0).y() - (t1 - t0).y() * (t2 - t0).x();
      for (int y = 0; y < resolution; ++y)
        for (int x = 0; x < resolution; ++x) {
          const Eigen::Vector2d c((x + 0.5) / resolution, (y + 0.5) / resolution);
          auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
          const double b1 = cross(c - t0, t2 - t0) / area, b2 = cross(t1 - t0, c - t0) / area, b0 = 1 - b1 - b2;
          if (b0 < 0 || b1 < 0 || b2 < 0) continue;
          const Eigen::Vector3d p = b0 * p0 + b1 * p1 + b2 * p2;
          image.at(3, x, y) = 1.0f;
          for (int ch = 0; ch < 3; ++ch) image.at(ch, x, y) = float(6.0 + (ch + 1) * p.x() - p.y() * p.z() + jump);
        }
    }
  }
  return image;
}

TEST(ComposeCli, SeamsOfTheShippedCubeUnwrappedByUnwrapVanish) {
  if (!fs::exists(test::tool_path("unwrap"))) GTEST_SKIP() << "unwrap is not built";
  const fs::path dir = test::scratch_dir();
  const std::string atlas = (dir / "atlas.gltf").string();
  const test::ToolRun u = run("unwrap", std::string(LM_SOURCE_DIR) + "/scenes/cube.gltf -o " + atlas +
                                            " --resolution 64 --padding 3");
  ASSERT_EQ(u.exit_code, 0) << u.err;
  const scene::Scene scene = scene::read_scene(atlas);
  const std::vector<compose::SeamEdge> seams = compose::find_seams(scene, compose::fixture::every_seam());
  // Six squares cannot unfold into one chart with fewer than 7 cut edges (12 edges − 5 of a face spanning tree).
  ASSERT_GE(seams.size(), 7u);
  const std::string d = write_layer(dir, "direct", layer_on_layout(scene, 64));
  const fs::path plain = dir / "plain.exr", blended = dir / "blended.exr";
  ASSERT_EQ(run("compose", "--direct " + d + " --pixel-type float -o " + quoted(plain)).exit_code, 0);
  const test::ToolRun r = run("compose", "--direct " + d + " --seams " + atlas + kEverySeam + " --pixel-type float -o " + quoted(blended));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const exr::ExrFile file = exr::read_exr(blended.string());
  EXPECT_EQ(file.attributes.at("compose:dilate"), "3");
  auto rgb = [](const Image& image) {
    Image out(image.width, image.height, {"R", "G", "B"});
    for (const char* c : {"R", "G", "B"}) out.channel(c).texels = image.channel(c).texels;
    return out;
  };
  const double before = compose::fixture::surface_mismatch(rgb(exr::read_exr(plain.string()).image), seams, 97);
  const double after = compose::fixture::surface_mismatch(rgb(file.image), seams, 97);
  EXPECT_GT(before, 1.0);  // side jumps differ by 1 to 5
  // Values run 1..14: 0.05 is under 0.4 % of the range (an 8-bit step of a preview exposed for the maximum).
  EXPECT_LT(after, 0.05) << "before " << before;
}

TEST(ComposeCli, SameBytesAtAnyThreadCount) {
  const fs::path dir = test::scratch_dir();
  const CubeFiles files = write_cube(dir, 2);
  const std::string& gltf = files.gltf;
  const std::string& d = files.direct;
  const std::string common = "--direct " + d + " --seams " + gltf + kEverySeam + " --filter bilinear --dilate 3 --pixel-type float";
  ASSERT_EQ(run("compose", common + " --threads 1 -o " + quoted(dir / "one.exr")).exit_code, 0);
  ASSERT_EQ(run("compose", common + " --threads 2 -o " + quoted(dir / "two.exr")).exit_code, 0);
  EXPECT_EQ(test::slurp(dir / "one.exr"), test::slurp(dir / "two.exr"));
}

TEST(ComposeCli, SceneOutReferencesTheFinalLightmapRelativeToTheScene) {
  const fs::path dir = test::scratch_dir();
  const CubeFiles files = write_cube(dir, 2);
  const compose::fixture::UnwrappedCube& cube = files.cube;
  const std::string& gltf = files.gltf;
  const std::string& d = files.direct;
  fs::create_directories(dir / "maps");
  const test::ToolRun result = run("compose", "--direct " + d + " --seams " + gltf + kEverySeam + " -o " + quoted(dir / "maps" / "final.exr") +
                                            " --png " + quoted(dir / "maps" / "final.png") + " --scene-out " +
                                            quoted(dir / "final.gltf"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const scene::Scene written = scene::read_scene((dir / "final.gltf").string());
  EXPECT_EQ(written.atlas.lightmap, "maps/final.exr");
  EXPECT_EQ(written.atlas.preview, "maps/final.png");
  EXPECT_EQ(written.atlas.resolution, compose::fixture::kWidth);
  ASSERT_EQ(written.meshes.size(), cube.scene.meshes.size());
  EXPECT_TRUE(written.meshes[0].UV1.isApprox(cube.scene.meshes[0].UV1, 1e-6));
}

// The sRGB decode (IEC 61966-2-1), as an engine applies it to the lightmap PNG.
double srgb_decode(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

// A warp EXR of (n+1)x(n+1) nodes, node (i, j) at (i/n, j/n) squeezed by `squeeze` toward the centre.
std::string write_warp(const fs::path& path, int n, double squeeze) {
  Image warp(n + 1, n + 1, {"u", "v"});
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      warp.at(0, i, j) = float(0.5 + (double(i) / n - 0.5) * (1 - squeeze));
      warp.at(1, i, j) = float(0.5 + (double(j) / n - 0.5) * (1 - squeeze));
    }
  exr::write_exr(path.string(), warp);
  return path.string();
}

TEST(ComposeCli, SceneOutGivesEnginesTheLightmapAsAnSrgbPngTimesItsIntensity) {
  const fs::path dir = test::scratch_dir();
  const CubeFiles files = write_cube(dir, 2);
  const test::ToolRun result =
      run("compose", "--direct " + files.direct + " --seams " + files.gltf + " -o " + quoted(dir / "final.exr") +
                         " --scene-out " + quoted(dir / "final.gltf") + " --glb " + quoted(dir / "final.glb"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string json = test::slurp(dir / "final.gltf");
  const std::size_t at = json.find("\"intensity\": ");
  ASSERT_NE(at, std::string::npos) << json;
  const double intensity = std::stod(json.substr(at + 13));
  const Image lightmap = exr::read_exr((dir / "final.exr").string()).image;
  const Image png = exr::read_png((dir / "final-lightmap.png").string());
  double largest_error = 0, largest_value = 0;
  for (int y = 0; y < lightmap.height; ++y)
    for (int x = 0; x < lightmap.width; ++x)
      for (const char* c : {"R", "G", "B"}) {
        // Half an 8-bit level of the encoded value, through the decode's slope at 1.
        largest_error = std::max(largest_error, std::abs(intensity * srgb_decode(texel(png, c, x, y)) - texel(lightmap, c, x, y)));
        largest_value = std::max(largest_value, double(texel(lightmap, c, x, y)));
      }
  EXPECT_NEAR(intensity, largest_value, 1e-3 * largest_value);
  EXPECT_LE(largest_error, intensity * 2.4 / 1.055 * 0.5 / 255);
  EXPECT_NE(json.find("\"uri\": \"final-lightmap.png\""), std::string::npos);
  EXPECT_NE(json.find("\"MOZ_lightmap\""), std::string::npos);
  EXPECT_NE(json.find("\"FB_materials_lightmap\""), std::string::npos);
  const std::string glb = test::slurp(dir / "final.glb");
  EXPECT_NE(glb.find(test::slurp(dir / "final-lightmap.png")), std::string::npos) << "the .glb holds the PNG itself";
}

TEST(ComposeCli, WarpLayoutWritesTheNodesAsASixteenBitPngBesideTheScene) {
  const fs::path dir = test::scratch_dir();
  const CubeFiles files = write_cube(dir, 2);
  fs::create_directories(dir / "elsewhere");
  const int cells = compose::fixture::kWidth / 4;
  const std::string warp = write_warp(dir / "elsewhere" / "warp.exr", cells, 0.1);
  const test::ToolRun result = run("compose", "--direct " + files.direct + " --seams " + files.gltf + " -o " +
                                                  quoted(dir / "final.exr") + " --scene-out " + quoted(dir / "final.gltf") +
                                                  " --warp " + quoted(fs::path(warp)));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // Not in the scene's folder: copied in under the scene's name, the PNG beside it.
  EXPECT_EQ(test::slurp(dir / "final-warp.exr"), test::slurp(warp));
  const Image nodes = exr::read_exr(warp).image, png = exr::read_png((dir / "final-warp.png").string());
  ASSERT_EQ(png.width, cells + 1);
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      EXPECT_EQ(texel(png, "R", i, j), float(std::lround(texel(nodes, "u", i, j) * 65535.0)) / 65535.0f);
      EXPECT_EQ(texel(png, "G", i, j), float(std::lround(texel(nodes, "v", i, j) * 65535.0)) / 65535.0f);
    }
  const std::string json = test::slurp(dir / "final.gltf");
  EXPECT_NE(json.find("\"extensionsRequired\": [\n    \"ADLM_lightmap_warp\""), std::string::npos) << json.substr(0, 400);
  EXPECT_NE(json.find("\"exr\": \"final-warp.exr\""), std::string::npos);
}

TEST(ComposeCli, AWarpThatDoesNotFitIsOneLineAndLeavesNoFileBehind) {
  const fs::path dir = test::scratch_dir();
  const CubeFiles files = write_cube(dir, 2);
  const std::string warp = write_warp(dir / "warp.exr", 5, 0.0);  // 5 cells do not cut 48 texels into whole ones
  const test::ToolRun r = run("compose", "--direct " + files.direct + " --seams " + files.gltf + " -o " +
                                             quoted(dir / "final.exr") + " --scene-out " + quoted(dir / "final.gltf") +
                                             " --glb " + quoted(dir / "final.glb") + " --warp " + quoted(fs::path(warp)));
  expect_one_line_error(r, warp);
  EXPECT_NE(r.err.find("nodes does not fit a 48 × 48 lightmap"), std::string::npos) << r.err;
  for (const char* name : {"final.exr", "final.gltf", "final.glb", "final-lightmap.png", "warp.png"})
    EXPECT_FALSE(fs::exists(dir / name)) << name;
  EXPECT_EQ(run("compose", "--direct " + files.direct + " --seams " + files.gltf + " -o " + quoted(dir / "final.exr") +
                               " --scene-out " + quoted(dir / "final.gltf") + " --glb " + quoted(dir / "final.gltf"))
                .exit_code,
            2);
}

// Pages: the shared multi-page room (room_pages.h: scenes/real/room.glb on
// four 256² pages at 16 texels/m, each page baked by the real bake), its
// layout copied to DIR as .gltf with its "Room" material given extras and an
// extension to carry over.
struct PagedRoom {
  std::string atlas;
  int pages = 0;
  std::vector<std::string> direct;  ///< the bake of each page
};

using Json = nlohmann::ordered_json;

PagedRoom paged_room(const fs::path& dir) {
  const test::RoomPages& baked = test::room_pages("compose-room-pages");
  PagedRoom room;
  room.atlas = (dir / "atlas.gltf").string();
  scene::write_scene(room.atlas, scene::read_scene(baked.atlas.string()));
  Json j = Json::parse(test::slurp(room.atlas));
  Json& material = j["materials"][0];
  material["extras"] = Json{{"kept", "yes"}};
  material["extensions"]["KHR_materials_specular"] = Json{{"specularFactor", 0.5}};
  j["extensionsUsed"].push_back("KHR_materials_specular");
  std::ofstream(room.atlas) << j.dump(2);
  room.pages = scene::read_scene(room.atlas).atlas.pages;
  for (const fs::path& lightmap : baked.lightmaps) room.direct.push_back(lightmap.string());
  return room;
}

// "--direct D0 -o F0 ... --direct DN -o FN" with F = DIR/<stem>-<page>.exr.
std::string page_arguments(const PagedRoom& room, const fs::path& dir, const std::string& stem) {
  std::string args;
  for (int page = 0; page < room.pages; ++page)
    args += " --direct " + room.direct[std::size_t(page)] + " -o " + quoted(dir / (stem + "-" + std::to_string(page) + ".exr"));
  return args;
}

// The meshes of `page` alone, as a one-page layout (no glTF behind it).
scene::Scene page_alone(const scene::Scene& layout, int page) {
  scene::Scene alone = layout;
  alone.gltf = nullptr;
  alone.atlas.pages = 1;
  alone.meshes.clear();
  for (const scene::Mesh& mesh : layout.meshes)
    if (layout.is_lightmapped(mesh) && mesh.lightmap_page == page) {
      alone.meshes.push_back(mesh);
      alone.meshes.back().lightmap_page = 0;
      alone.meshes.back().gltf_node = alone.meshes.back().gltf_mesh = alone.meshes.back().gltf_primitive = -1;
    }
  return alone;
}

TEST(ComposeCliPages, EachPageIsComposedAsThatPageAlone) {
  const fs::path dir = test::scratch_dir();
  const PagedRoom room = paged_room(dir);
  ASSERT_EQ(room.pages, 4);
  const std::string options = " --seams " + room.atlas + kEverySeam + " --pixel-type float";
  const test::ToolRun all = run("compose", page_arguments(room, dir, "final") + options);
  ASSERT_EQ(all.exit_code, 0) << all.err;
  const scene::Scene layout = scene::read_scene(room.atlas);
  std::size_t seams_blended = 0;
  for (int page = 0; page < room.pages; ++page) {
    const std::string alone = (dir / ("alone-" + std::to_string(page) + ".gltf")).string();
    scene::write_scene(alone, page_alone(layout, page));
    const fs::path out = dir / ("alone-" + std::to_string(page) + ".exr");
    const test::ToolRun one = run("compose", "--direct " + room.direct[std::size_t(page)] + " -o " + quoted(out) +
                                                 " --seams " + alone + kEverySeam + " --pixel-type float");
    ASSERT_EQ(one.exit_code, 0) << one.err;
    const exr::ExrFile paged = exr::read_exr((dir / ("final-" + std::to_string(page) + ".exr")).string());
    const exr::ExrFile single = exr::read_exr(out.string());
    EXPECT_EQ(paged.attributes.at("compose:page"), std::to_string(page));
    EXPECT_EQ(single.attributes.count("compose:page"), 0u);
    EXPECT_EQ(paged.attributes.count("input:" + room.direct[std::size_t(page)]), 1u);
    EXPECT_EQ(paged.attributes.at("compose:seam_edges"), single.attributes.at("compose:seam_edges")) << page;
    seams_blended += std::stoul(paged.attributes.at("compose:seam_edges"));
    for (const char* c : {"R", "G", "B", "A"})
      EXPECT_TRUE(paged.image.channel(c).texels == single.image.channel(c).texels) << "page " << page << " " << c;
  }
  EXPECT_GT(seams_blended, 0u) << "the test needs seams to blend";
}

// Without --seams there is no layout to say which page is which: output k
// is still composed of the k-th layers alone.
TEST(ComposeCliPages, WithoutSeamsEachOutputIsItsOwnPagesLayers) {
  const fs::path dir = test::scratch_dir();
  const PagedRoom room = paged_room(dir);
  const test::ToolRun all = run("compose", page_arguments(room, dir, "final") + " --pixel-type float");
  ASSERT_EQ(all.exit_code, 0) << all.err;
  for (int page = 0; page < room.pages; ++page) {
    const fs::path out = dir / ("alone-" + std::to_string(page) + ".exr");
    const test::ToolRun one =
        run("compose", "--direct " + room.direct[std::size_t(page)] + " -o " + quoted(out) + " --pixel-type float");
    ASSERT_EQ(one.exit_code, 0) << one.err;
    const exr::ExrFile paged = exr::read_exr((dir / ("final-" + std::to_string(page) + ".exr")).string());
    const exr::ExrFile single = exr::read_exr(out.string());
    for (const char* c : {"R", "G", "B", "A"})
      EXPECT_TRUE(paged.image.channel(c).texels == single.image.channel(c).texels) << "page " << page << " " << c;
  }
}

TEST(ComposeCliPages, ACountOtherThanOnePerPageIsAnError) {
  const fs::path dir = test::scratch_dir();
  const PagedRoom room = paged_room(dir);
  const std::string seams = " --seams " + room.atlas;
  // Counts that disagree on the command line: exit 2, naming the option and both counts.
  const test::ToolRun short_direct = run("compose", page_arguments(room, dir, "final") + " -o " + quoted(dir / "extra.exr") + seams);
  EXPECT_EQ(short_direct.exit_code, 2);
  EXPECT_NE(short_direct.err.find("--direct: 4 files for 5 outputs (-o)"), std::string::npos) << short_direct.err;
  const test::ToolRun one_png = run("compose", page_arguments(room, dir, "final") + " --png " + quoted(dir / "p.png") + seams);
  EXPECT_EQ(one_png.exit_code, 2);
  EXPECT_NE(one_png.err.find("--png: 1 file for 4 outputs (-o)"), std::string::npos) << one_png.err;
  const test::ToolRun two_warps = run("compose", page_arguments(room, dir, "final") + " --warp a.exr --warp b.exr" + seams);
  EXPECT_EQ(two_warps.exit_code, 2);
  EXPECT_NE(two_warps.err.find("--warp: 2 files for 4 outputs (-o)"), std::string::npos) << two_warps.err;
  std::string to_stdout = "-o -";
  for (std::size_t page = 1; page < room.direct.size(); ++page) to_stdout += " -o " + quoted(dir / "more.exr");
  std::string layers;
  for (const std::string& direct : room.direct) layers += " --direct " + direct;
  const test::ToolRun stdout_pages = run("compose", layers + " " + to_stdout + seams);
  EXPECT_EQ(stdout_pages.exit_code, 2);
  EXPECT_NE(stdout_pages.err.find("standard output) holds one lightmap page, not 4"), std::string::npos) << stdout_pages.err;
  // Agreeing with each other but not with the scene: exit 1, one line naming it.
  const test::ToolRun one_page = run("compose", "--direct " + room.direct[0] + " -o " + quoted(dir / "final-0.exr") + seams);
  expect_one_line_error(one_page, room.atlas);
  EXPECT_NE(one_page.err.find("4 lightmap pages but -o names 1 file"), std::string::npos) << one_page.err;
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().rfind("final", 0), std::string::npos) << entry.path();
}

// The material JSON without the lightmap references compose adds.
Json without_lightmap(Json material) {
  material["extensions"].erase("MOZ_lightmap");
  material["extensions"].erase("FB_materials_lightmap");
  if (material["extensions"].empty()) material.erase("extensions");
  return material;
}

TEST(ComposeCliPages, SceneOutGivesEveryPageItsLightmapAndEveryMaterialOnePage) {
  const fs::path dir = test::scratch_dir();
  const PagedRoom room = paged_room(dir);
  std::string pngs;
  for (int page = 0; page < room.pages; ++page) pngs += " --png " + quoted(dir / ("final-" + std::to_string(page) + ".png"));
  const test::ToolRun r = run("compose", page_arguments(room, dir, "final") + pngs + " --seams " + room.atlas +
                                             " --scene-out " + quoted(dir / "final.gltf") + " --glb " + quoted(dir / "final.glb"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json in = Json::parse(test::slurp(room.atlas));
  const Json j = Json::parse(test::slurp(dir / "final.gltf"));

  const Json& record = j["asset"]["extras"]["lightmap"];
  EXPECT_EQ(record["pages"], 4);
  EXPECT_FALSE(record.contains("image"));
  ASSERT_EQ(record["page_files"].size(), 4u);
  for (int page = 0; page < room.pages; ++page) {
    const std::string k = std::to_string(page);
    EXPECT_EQ(record["page_files"][std::size_t(page)], (Json{{"image", "final-" + k + ".exr"}, {"preview", "final-" + k + ".png"}}));
  }
  // Every receiving primitive's material references its page's texture, whose PNG times the intensity is that page's EXR.
  std::map<int, int> page_of_material;
  std::size_t receivers = 0;
  for (const Json& mesh : j["meshes"])
    for (const Json& primitive : mesh["primitives"]) {
      if (!primitive["attributes"].contains("TEXCOORD_1")) continue;
      ++receivers;
      const int page = primitive["extras"]["lightmap_page"].get<int>(), m = primitive["material"].get<int>();
      const auto [it, is_new] = page_of_material.emplace(m, page);
      EXPECT_EQ(it->second, page) << "material " << m << " is on two pages";
      const Json& moz = j["materials"][std::size_t(m)]["extensions"]["MOZ_lightmap"];
      const Json& texture = j["textures"][moz["index"].get<std::size_t>()];
      EXPECT_EQ(j["images"][texture["source"].get<std::size_t>()]["uri"], "final-lightmap-" + std::to_string(page) + ".png");
      EXPECT_EQ(j["materials"][std::size_t(m)]["extensions"]["FB_materials_lightmap"]["lightmapTexture"]["index"], moz["index"]);
      const Image lightmap = exr::read_exr((dir / ("final-" + std::to_string(page) + ".exr")).string()).image;
      float largest = 0;
      for (const char* c : {"R", "G", "B"})
        for (const float v : lightmap.channel(c).texels) largest = std::max(largest, v);
      // The intensity is the largest value before the EXR rounds it to half (11 bits).
      EXPECT_NEAR(moz["intensity"].get<double>(), double(largest), largest * 1e-3) << "page " << page;
    }
  EXPECT_GT(receivers, 4u);
  std::set<int> pages_seen;
  for (const auto& entry : page_of_material) pages_seen.insert(entry.second);
  EXPECT_EQ(pages_seen.size(), 4u);
  // The materials on several pages were copied whole: textures, extensions and extras, only the lightmap differs.
  ASSERT_GT(j["materials"].size(), in["materials"].size());
  std::size_t copies_of_room = 0;
  for (const Json& material : j["materials"])
    if (material["name"] == "Room") {
      EXPECT_EQ(without_lightmap(material), in["materials"][0]);
      ++copies_of_room;
    }
  EXPECT_GT(copies_of_room, 1u);
  for (int page = 0; page < room.pages; ++page)
    EXPECT_NE(test::slurp(dir / "final.glb").find(test::slurp(dir / ("final-lightmap-" + std::to_string(page) + ".png"))),
              std::string::npos) << "the .glb holds page " << page << "'s PNG";
}

TEST(ComposeCliPages, AFailureOnAnyPageLeavesNoFileBehind) {
  const fs::path dir = test::scratch_dir();
  const PagedRoom room = paged_room(dir);
  const std::string scene_out = " --seams " + room.atlas + " --scene-out " + quoted(dir / "final.gltf");
  const auto only_inputs_left = [&] {
    for (const auto& entry : fs::directory_iterator(dir))
      EXPECT_EQ(entry.path().filename().string().rfind("final", 0), std::string::npos) << entry.path();
  };
  // The last page's layer has no A: the pages before it were written, and are gone again.
  PagedRoom broken = room;
  Image rgb = layer_image(1.0f, 256);
  rgb.channels.pop_back();
  broken.direct.back() = write_layer(dir, "no-coverage", rgb);
  expect_one_line_error(run("compose", page_arguments(broken, dir, "final") + scene_out), broken.direct.back());
  only_inputs_left();
  // The .glb, the last file, cannot be written.
  const fs::path glb = dir / "no-such-folder" / "final.glb";
  expect_one_line_error(run("compose", page_arguments(room, dir, "final") + scene_out + " --glb " + quoted(glb)), glb.string());
  only_inputs_left();
}

TEST(ComposeCli, MismatchedSizeIsOneLineNamingTheFileAndLeavesNoOutput) {
  const fs::path dir = test::scratch_dir();
  const std::string d = write_layer(dir, "direct", layer_image(1)), a = write_layer(dir, "ao", layer_image(1, 16));
  const fs::path out = dir / "final.exr";
  const test::ToolRun r = run("compose", "--direct " + d + " --ao " + a + " -o " + quoted(out));
  expect_one_line_error(r, a);
  EXPECT_NE(r.err.find("16x16 texels"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ComposeCli, MismatchedCoverageIsOneLineNamingTheFileAndLeavesNoOutput) {
  const fs::path dir = test::scratch_dir();
  Image ao = layer_image(1);
  ao.at(3, 0, 0) = 1.0f;
  const std::string d = write_layer(dir, "direct", layer_image(1)), a = write_layer(dir, "ao", ao);
  const fs::path out = dir / "final.exr";
  const test::ToolRun r = run("compose", "--direct " + d + " --ao " + a + " -o " + quoted(out));
  expect_one_line_error(r, a);
  EXPECT_NE(r.err.find("coverage"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ComposeCli, MissingChannelMissingFileAndBadExpressionAreOneLineErrors) {
  const fs::path dir = test::scratch_dir();
  Image rgb = layer_image(1);
  rgb.channels.pop_back();  // no A
  const std::string d = write_layer(dir, "direct", rgb), ok = write_layer(dir, "ok", layer_image(1));
  const fs::path out = dir / "final.exr";
  expect_one_line_error(run("compose", "--direct " + d + " -o " + quoted(out)), d);
  const std::string missing = (dir / "missing.exr").string();
  expect_one_line_error(run("compose", "--direct " + missing + " -o " + quoted(out)), missing);
  expect_one_line_error(run("compose", "--direct " + ok + " --expr 'direct * (ao' -o " + quoted(out)), "--expr");
  expect_one_line_error(run("compose", "--direct " + ok + " --expr 'direct * ao' -o " + quoted(out)), "\"ao\"");
  EXPECT_FALSE(fs::exists(out));
}

TEST(ComposeCli, FailedPreviewLeavesNoOutputEither) {
  const fs::path dir = test::scratch_dir();
  const std::string d = write_layer(dir, "direct", layer_image(1));
  const fs::path out = dir / "final.exr", png = dir / "no-such-folder" / "final.png";
  expect_one_line_error(run("compose", "--direct " + d + " -o " + quoted(out) + " --png " + quoted(png)), png.string());
  EXPECT_FALSE(fs::exists(out));
}

TEST(ComposeCli, CommandLineMistakesExitTwo) {
  const fs::path dir = test::scratch_dir();
  const std::string d = write_layer(dir, "direct", layer_image(1));
  const fs::path out = dir / "final.exr";
  EXPECT_EQ(run("compose", "-o " + quoted(out)).exit_code, 2);  // no layer
  EXPECT_EQ(run("compose", "--direct " + d + " --filter blur -o " + quoted(out)).exit_code, 2);
  EXPECT_EQ(run("compose", "--direct " + d + " --exposure 2 -o " + quoted(out)).exit_code, 2);  // needs --png
  EXPECT_FALSE(fs::exists(out));
  const test::ToolRun help = run("compose", "--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--seams"), std::string::npos);
}

}  // namespace
}  // namespace lm
