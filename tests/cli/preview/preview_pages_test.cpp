// preview over a real multi-page atlas (room.glb in four 256² pages, each
// baked by `bake --page K`): each mesh is shaded with its own page's
// lightmap, --layout --page K draws page K, and the page counts of the
// command line are checked.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "exr/png_io.h"
#include "room_pages.h"
#include "scene/scene_io.h"

namespace lm::test {
namespace {

namespace fs = std::filesystem;

const RoomPages& room() { return room_pages("preview-room-pages"); }

// From inside the room, near a wall, over the floor to the far wall and its spheres: every page in view.
const std::string kView = " --camera 0,3.2,4.6,0,1,-1,75 --size 160";

// Pixels of the right-hand picture of a side-by-side `picture` (two `width`-wide views, an 8-pixel gap).
std::vector<float> right_view(const Image& picture, int width) {
  std::vector<float> pixels;
  for (int y = 0; y < picture.height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) pixels.push_back(picture.at(c, width + 8 + x, y));
  return pixels;
}

std::vector<float> left_view(const Image& picture, int width) {
  std::vector<float> pixels;
  for (int y = 0; y < picture.height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) pixels.push_back(picture.at(c, x, y));
  return pixels;
}

// The right-hand view of the atlas lit by `lightmaps` (`atlas` on the right, if given), next to the
// atlas lit by its baked pages: one camera and one exposure (the left view's) for both.
std::vector<float> beside_baked(const fs::path& png, const std::vector<fs::path>& lightmaps,
                                const fs::path& right_atlas = {}) {
  const std::string right = right_atlas.empty() ? room().atlas.string() : right_atlas.string();
  const ToolRun r = run("preview", room().atlas.string() + listed(room().lightmaps) + " --compare " + right +
                                       listed(lightmaps, "--compare-lightmap") + kView + " -o " + png.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return right_view(exr::read_png(png.string()), 160);
}

// Pixel indices (of the view's 3 × size floats, by pixel) where `a` and `b` differ.
std::vector<char> differs(const std::vector<float>& a, const std::vector<float>& b) {
  std::vector<char> out(a.size() / 3, 0);
  for (std::size_t i = 0; i < a.size(); ++i) out[i / 3] |= a[i] != b[i];
  return out;
}

std::vector<char> is_lit(const std::vector<float>& view) {
  std::vector<char> out(view.size() / 3, 0);
  for (std::size_t i = 0; i < view.size(); ++i) out[i / 3] |= view[i] > 0;
  return out;
}

// The atlas with the lightmap UVs of every mesh off `page` removed: those meshes show black.
fs::path only_page(int page, const fs::path& dir) {
  scene::Scene scene = scene::read_scene(room().atlas.string());
  for (scene::Mesh& mesh : scene.meshes)
    if (mesh.lightmap_page != page) mesh.UV1.resize(0, 2);
  const fs::path path = dir / ("only" + std::to_string(page) + ".glb");
  scene::write_scene(path.string(), scene);
  return path;
}

TEST(PreviewPages, EachPagesLightmapShadesTheMeshesOnThatPage) {
  const fs::path dir = scratch_dir();
  const fs::path png = dir / "view.png";
  const std::vector<float> baked = beside_baked(png, room().lightmaps);
  std::vector<fs::path> all_black;
  for (int k = 0; k < room().pages; ++k) all_black.push_back(blackened(room().lightmaps[std::size_t(k)], dir / ("black" + std::to_string(k) + ".exr")));
  const std::vector<char> emitters = is_lit(beside_baked(png, all_black));
  for (int k = 0; k < room().pages; ++k) {
    std::vector<fs::path> maps = room().lightmaps;
    maps[std::size_t(k)] = all_black[std::size_t(k)];
    const std::vector<char> changed = differs(baked, beside_baked(png, maps));
    // Where page k's meshes are seen lit: the atlas with the other meshes' UVs taken away (they show black).
    const std::vector<char> seen = is_lit(beside_baked(png, room().lightmaps, only_page(k, dir)));
    int count = 0, mismatched = 0;
    for (std::size_t p = 0; p < changed.size(); ++p) {
      count += changed[p];
      mismatched += !emitters[p] && changed[p] != seen[p];
    }
    EXPECT_GT(count, 100) << "page " << k << " is not in view";
    // 8-bit rounding, the one cause of a mismatch: a pixel where page k's meshes take a sliver of the
    // samples shows a code or two of light alone, which rounds away beside the other meshes' light
    // (measured: 4 of 340 pixels on page 1, none on the others).
    EXPECT_LE(mismatched, count / 50) << "page " << k << ": " << mismatched << " of " << count;
  }
}

TEST(PreviewPages, LayoutOfPageKCoversWhatUnwrapReportsForIt) {
  const fs::path dir = scratch_dir();
  std::ifstream in(room().report);
  const nlohmann::json coverage = nlohmann::json::parse(in)["page_coverage"];
  ASSERT_EQ(coverage.size(), 4u);
  for (int k = 0; k < room().pages; ++k) {
    const fs::path png = dir / ("layout" + std::to_string(k) + ".png");
    const ToolRun r = run("preview", "--layout " + room().atlas.string() + " --page " + std::to_string(k) +
                                         " --size 256 -o " + png.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // One pixel a texel: the charts cover the texels whose centres they hold, as unwrap counts them.
    const std::vector<char> lit = is_lit(left_view(exr::read_png(png.string()), 256));
    const double covered = double(std::count(lit.begin(), lit.end(), 1)) / double(lit.size());
    EXPECT_NEAR(covered, coverage[std::size_t(k)].get<double>(), 1e-3) << "page " << k;
  }
}

TEST(PreviewPages, FileCountsOtherThanThePagesAreErrorsNamingOptionAndCounts) {
  const fs::path dir = scratch_dir();
  const fs::path png = dir / "view.png";
  std::vector<fs::path> three = room().lightmaps;
  three.pop_back();
  const std::string atlas = room().atlas.string();
  ToolRun r = run("preview", atlas + listed(three) + " -o " + png.string());
  expect_one_line_error(r, atlas);
  EXPECT_NE(r.err.find("4 lightmap pages but lightmap names 3 files"), std::string::npos) << r.err;
  r = run("preview", atlas + listed(room().lightmaps) + " --compare " + atlas + listed(three, "--compare-lightmap") +
                         " -o " + png.string());
  expect_one_line_error(r, atlas);
  EXPECT_NE(r.err.find("--compare-lightmap names 3 files"), std::string::npos) << r.err;
  r = run("preview", "--layout " + atlas + " --warp " + three[0].string() + " -o " + png.string());
  expect_one_line_error(r, atlas);
  EXPECT_NE(r.err.find("--warp names 1 file"), std::string::npos) << r.err;
  r = run("preview", "--layout " + atlas + " --page 4 -o " + png.string());
  expect_one_line_error(r, atlas);
  EXPECT_NE(r.err.find("no lightmap page 4 (the atlas has 4 pages)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(png));
  // Known from the command line alone: command-line mistakes.
  r = run("preview", atlas + listed(room().lightmaps) + " --warp " + three[0].string() + " -o " + png.string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--warp: 1 file for 4 lightmaps"), std::string::npos) << r.err;
  EXPECT_EQ(run("preview", atlas + listed(room().lightmaps) + " --page 1 -o " + png.string()).exit_code, 2);
}

}  // namespace
}  // namespace lm::test
