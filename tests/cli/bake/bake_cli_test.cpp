// End-to-end runs of `bake` on small glTF files written here byte by byte
// (an independent writer, so the reader is exercised too): a lit plane
// against the closed form, and the bad inputs of issue 3 — each a one-line
// error, exit 1 and no output file.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../tool_runner.h"
#include "exr/exr_io.h"
#include "scene/gltf_buffer.h"

namespace {

namespace fs = std::filesystem;

template <typename T>
void append(std::vector<std::uint8_t>& buffer, const std::vector<T>& values) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(values.data());
  buffer.insert(buffer.end(), p, p + values.size() * sizeof(T));
}

struct PlaneGltf {
  double size = 4.0;      ///< metres, centred, in z = 0 facing +z
  bool uv1 = true;
  double uv_scale = 1.0;  ///< > 1 puts UVs outside [0, 1]
  bool nan_position = false;
  bool light = true;      ///< a 100 cd point light at (0, 0, 2)
  int atlas_resolution = 0;

  std::string json() const {
    const float h = float(size / 2);
    std::vector<float> P{-h, -h, 0, h, -h, 0, h, h, 0, -h, h, 0};
    if (nan_position) P[4] = std::numeric_limits<float>::quiet_NaN();
    const float s = float(uv_scale);
    std::vector<float> UV{0, 0, s, 0, s, s, 0, s};
    std::vector<std::uint32_t> I{0, 1, 2, 0, 2, 3};
    std::vector<std::uint8_t> buffer;
    append(buffer, P);
    append(buffer, UV);
    append(buffer, I);
    std::string j = "{\"asset\":{\"version\":\"2.0\"";
    if (atlas_resolution > 0) {
      j += ",\"extras\":{\"lightmap\":{\"resolution\":" + std::to_string(atlas_resolution) + "}}";
    }
    j += "},\"scene\":0,\"scenes\":[{\"nodes\":[0" + std::string(light ? ",1" : "") + "]}],";
    j += "\"nodes\":[{\"mesh\":0}";
    if (light) j += ",{\"translation\":[0,0,2],\"extensions\":{\"KHR_lights_punctual\":{\"light\":0}}}";
    j += "],";
    if (light) {
      j += "\"extensionsUsed\":[\"KHR_lights_punctual\"],\"extensions\":{\"KHR_lights_punctual\":{\"lights\":"
           "[{\"type\":\"point\",\"intensity\":100,\"color\":[1,1,1]}]}},";
    }
    j += "\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.8,0.8,0.8,1]}}],";
    j += "\"meshes\":[{\"name\":\"floor\",\"primitives\":[{\"attributes\":{\"POSITION\":0";
    if (uv1) j += ",\"TEXCOORD_1\":1";
    j += "},\"indices\":2,\"material\":0}]}],";
    j += "\"buffers\":[{\"byteLength\":" + std::to_string(buffer.size()) +
         ",\"uri\":\"data:application/octet-stream;base64," + lm::scene::base64(std::string(buffer.begin(), buffer.end())) + "\"}],";
    j += "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":48},"
         "{\"buffer\":0,\"byteOffset\":48,\"byteLength\":32},{\"buffer\":0,\"byteOffset\":80,\"byteLength\":24}],";
    const std::string hs = std::to_string(h);
    j += "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\",\"min\":[-" + hs +
         ",-" + hs + ",0],\"max\":[" + hs + "," + hs + ",0]},"
         "{\"bufferView\":1,\"componentType\":5126,\"count\":4,\"type\":\"VEC2\"},"
         "{\"bufferView\":2,\"componentType\":5125,\"count\":6,\"type\":\"SCALAR\"}]}";
    return j;
  }
  std::string write(const fs::path& dir, const std::string& name = "scene.gltf") const {
    const fs::path path = dir / name;
    std::ofstream(path) << json();
    return path.string();
  }
};

std::string quote(const fs::path& p) { return "'" + p.string() + "'"; }

void expect_failure_without_output(const lm::test::ToolRun& run, const std::string& file, const fs::path& out) {
  lm::test::expect_one_line_error(run, file);
  EXPECT_FALSE(fs::exists(out)) << out;
}

TEST(BakeCli, PointLightOverAPlaneMatchesTheInverseSquareLaw) {
  const fs::path dir = lm::test::scratch_dir();
  const std::string scene = PlaneGltf{}.write(dir);
  const fs::path out = dir / "lm.exr";
  const auto run = lm::test::run("bake", quote(scene) + " -o " + quote(out) + " --resolution 16 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const lm::exr::ExrFile file = lm::exr::read_exr(out.string());
  ASSERT_EQ(file.image.width, 16);
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      const double px = ((x + 0.5) / 16 - 0.5) * 4, py = ((y + 0.5) / 16 - 0.5) * 4;
      const double d = std::sqrt(px * px + py * py + 4);
      const std::size_t o = file.image.offset(x, y);
      EXPECT_NEAR(file.image.channel("R").texels[o] / (100 * 2 / (d * d * d)), 1.0, 1e-5) << x << "," << y;
      EXPECT_EQ(file.image.channel("A").texels[o], 1.0f);
    }
  }
  for (const char* key : {"tool", "version", "command", "bake:rays", "bake:samples",
                          "bake:effect", "bake:resolution"}) {
    EXPECT_TRUE(file.attributes.count(key)) << key;
  }
  EXPECT_EQ(file.attributes.at("bake:rays_shadow"), "256");
  EXPECT_TRUE(file.attributes.count("input:" + scene));
}

TEST(BakeCli, ResolutionDefaultsToTheAtlasOfTheScene) {
  const fs::path dir = lm::test::scratch_dir();
  PlaneGltf gltf;
  gltf.atlas_resolution = 8;
  const std::string scene = gltf.write(dir);
  const fs::path out = dir / "lm.exr";
  const auto run = lm::test::run("bake", quote(scene) + " -o " + quote(out) + " --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(lm::exr::read_exr(out.string()).image.width, 8);
}

TEST(BakeCli, OneAndTwoThreadsWriteTheSameBytes) {
  const fs::path dir = lm::test::scratch_dir();
  const std::string scene = PlaneGltf{}.write(dir);
  for (const char* effect : {"direct", "ao", "indirect"}) {
    const fs::path a = dir / "a.exr", b = dir / "b.exr";
    const std::string common = quote(scene) + " --resolution 24 --samples 8 --supersample 2 --quiet --effect " + effect;
    ASSERT_EQ(lm::test::run("bake", common + " -o " + quote(a) + " --threads 1").exit_code, 0);
    ASSERT_EQ(lm::test::run("bake", common + " -o " + quote(b) + " --threads 2").exit_code, 0);
    EXPECT_EQ(lm::test::slurp(a), lm::test::slurp(b)) << effect;
  }
}

// --margin fills the gutter in the bake's process: the same texels as the
// pipeline's fill by compose (--dilate), and the gutter really is filled.
TEST(BakeCli, MarginFillsTheGutterAsComposeDoes) {
  const fs::path dir = lm::test::scratch_dir();
  PlaneGltf gltf;
  gltf.uv_scale = 0.5;  // the plane covers the lower left quarter: the rest is gutter
  const std::string scene = gltf.write(dir);
  const fs::path raw = dir / "raw.exr", filled = dir / "filled.exr", composed = dir / "composed.exr";
  const std::string common = quote(scene) + " --resolution 16 --quiet -o ";
  ASSERT_EQ(lm::test::run("bake", common + quote(raw)).exit_code, 0);
  const auto run = lm::test::run("bake", common + quote(filled) + " --margin 2");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ASSERT_EQ(lm::test::run("compose", "--direct " + quote(raw) + " --dilate 2 --pixel-type float --quiet -o " +
                                         quote(composed)).exit_code, 0);
  const lm::exr::ExrFile ours = lm::exr::read_exr(filled.string());
  const lm::Image theirs = lm::exr::read_exr(composed.string()).image;
  EXPECT_EQ(ours.attributes.at("bake:margin"), "2");
  for (const char* c : {"R", "G", "B", "A"}) EXPECT_EQ(ours.image.channel(c).texels, theirs.channel(c).texels) << c;
  const auto& R = ours.image.channel("R").texels;
  const auto& A = ours.image.channel("A").texels;
  EXPECT_EQ(A[ours.image.offset(9, 3)], 0.0f);  // two texels right of the chart: gutter
  EXPECT_GT(R[ours.image.offset(9, 3)], 0.0f);
  EXPECT_EQ(R[ours.image.offset(10, 3)], 0.0f);  // three texels right: beyond the margin
}

TEST(BakeCli, MeshWithoutLightmapUvsSaysToRunUnwrap) {
  const fs::path dir = lm::test::scratch_dir();
  PlaneGltf gltf;
  gltf.uv1 = false;
  const std::string scene = gltf.write(dir);
  const fs::path out = dir / "lm.exr";
  const auto run = lm::test::run("bake", quote(scene) + " -o " + quote(out) + " --resolution 16");
  expect_failure_without_output(run, scene, out);
  EXPECT_NE(run.err.find("has no lightmap UVs (TEXCOORD_1); run unwrap first"), std::string::npos) << run.err;
}

TEST(BakeCli, APageTheAtlasDoesNotHaveIsRejected) {
  const fs::path dir = lm::test::scratch_dir();
  const std::string scene = PlaneGltf{}.write(dir);
  const fs::path out = dir / "lm.exr";
  const auto run = lm::test::run("bake", quote(scene) + " -o " + quote(out) + " --resolution 16 --page 1");
  expect_failure_without_output(run, scene, out);
  EXPECT_NE(run.err.find("no lightmap page 1 (the atlas has 1 page)"), std::string::npos) << run.err;
  EXPECT_EQ(lm::test::run("bake", quote(scene) + " -o " + quote(out) + " --page -1").exit_code, 2);
}

TEST(BakeCli, ObjWithoutTextureCoordinatesNamesThemAsTheObjDoes) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path scene = dir / "quad.obj", out = dir / "lm.exr";
  std::ofstream(scene) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n";
  const auto run = lm::test::run("bake", quote(scene) + " -o " + quote(out) + " --resolution 16");
  expect_failure_without_output(run, scene.string(), out);
  EXPECT_NE(run.err.find("mesh \"quad\" has no lightmap UVs (texture coordinates); run unwrap first"),
            std::string::npos) << run.err;
}

TEST(BakeCli, UvsOutsideTheUnitSquareAreRejected) {
  const fs::path dir = lm::test::scratch_dir();
  PlaneGltf gltf;
  gltf.uv_scale = 1.5;
  const std::string scene = gltf.write(dir);
  const fs::path out = dir / "lm.exr";
  const auto run = lm::test::run("bake", quote(scene) + " -o " + quote(out) + " --resolution 16");
  expect_failure_without_output(run, scene, out);
  EXPECT_NE(run.err.find("outside [0, 1]"), std::string::npos) << run.err;
}

TEST(BakeCli, NanPositionsAreRejected) {
  const fs::path dir = lm::test::scratch_dir();
  PlaneGltf gltf;
  gltf.nan_position = true;
  const std::string scene = gltf.write(dir);
  const fs::path out = dir / "lm.exr";
  const auto run = lm::test::run("bake", quote(scene) + " -o " + quote(out) + " --resolution 16");
  expect_failure_without_output(run, scene, out);
  EXPECT_NE(run.err.find("NaN"), std::string::npos) << run.err;
}

TEST(BakeCli, AbsurdResolutionsAreRejected) {
  const fs::path dir = lm::test::scratch_dir();
  const std::string scene = PlaneGltf{}.write(dir);
  const fs::path out = dir / "lm.exr";
  for (const char* resolution : {"0", "-4", "100000"}) {
    const auto run = lm::test::run("bake", quote(scene) + " -o " + quote(out) + " --resolution " + resolution);
    expect_failure_without_output(run, scene, out);
    EXPECT_NE(run.err.find("resolution"), std::string::npos) << run.err;
  }
}

TEST(BakeCli, NoLightsWarnsAndWritesABlackMap) {
  const fs::path dir = lm::test::scratch_dir();
  PlaneGltf gltf;
  gltf.light = false;
  const std::string scene = gltf.write(dir);
  const fs::path out = dir / "lm.exr";
  const auto run = lm::test::run("bake", quote(scene) + " -o " + quote(out) + " --resolution 8 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_NE(run.err.find("warning"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("no lights"), std::string::npos) << run.err;
  const auto image = lm::exr::read_exr(out.string()).image;
  for (const char* c : {"R", "G", "B"}) {
    for (float v : image.channel(c).texels) EXPECT_EQ(v, 0.0f);
  }
  for (float a : image.channel("A").texels) EXPECT_EQ(a, 1.0f);
}

TEST(BakeCli, MissingInputIsOneLineError) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path out = dir / "lm.exr";
  const auto run = lm::test::run("bake", quote(dir / "absent.gltf") + " -o " + quote(out) + " --resolution 8");
  expect_failure_without_output(run, "absent.gltf", out);
}

}  // namespace
