// End-to-end runs of the unwrap tool: success on shipped and real scenes
// (the layout as read back from the file passes the layout check), and
// one-line errors with no output left behind for bad input.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../tool_runner.h"
#include "check/scene_layout.h"
#include "core/error.h"
#include "scene/gltf_buffer.h"
#include "scene/scene_io.h"

namespace {

namespace fs = std::filesystem;
using lm::test::run;

fs::path write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// A unit cube as OBJ (8 shared vertices, 12 triangles).
std::string cube_obj(const std::string& first_vertex = "v 0 0 0") {
  return first_vertex +
         "\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
         "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
         "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
}

// A glTF of one triangle mesh with the given float32 positions and uint16
// indices in an embedded buffer; `emissive` gives it an emitting material.
std::string gltf_mesh(const std::vector<float>& positions, const std::vector<std::uint16_t>& indices,
                      bool emissive = false) {
  std::string bytes(reinterpret_cast<const char*>(positions.data()), positions.size() * sizeof(float));
  const size_t index_offset = bytes.size();
  bytes.append(reinterpret_cast<const char*>(indices.data()), indices.size() * sizeof(std::uint16_t));
  nlohmann::json j;
  j["asset"] = {{"version", "2.0"}};
  j["buffers"] = {{{"byteLength", bytes.size()}, {"uri", "data:application/octet-stream;base64," + lm::scene::base64(bytes)}}};
  j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", index_offset}},
                      {{"buffer", 0}, {"byteOffset", index_offset}, {"byteLength", bytes.size() - index_offset}}};
  j["accessors"] = {{{"bufferView", 0}, {"componentType", 5126}, {"count", positions.size() / 3}, {"type", "VEC3"}},
                    {{"bufferView", 1}, {"componentType", 5123}, {"count", indices.size()}, {"type", "SCALAR"}}};
  j["materials"] = {{{"name", "m"}, {"emissiveFactor", emissive ? std::vector<double>{1, 1, 1} : std::vector<double>{0, 0, 0}}}};
  j["meshes"] = {{{"name", "tri"}, {"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"material", 0}}}}}};
  j["nodes"] = {{{"mesh", 0}}};
  j["scenes"] = {{{"nodes", {0}}}};
  j["scene"] = 0;
  return j.dump();
}

void expect_failure_without_output(const std::string& args, const fs::path& input, const fs::path& output) {
  const auto r = run("unwrap", args);
  lm::test::expect_one_line_error(r, input.string());
  EXPECT_FALSE(fs::exists(output)) << "partial output left behind";
}

TEST(UnwrapCli, ShippedSceneUnwrapsWithReport) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path scene = fs::path(LM_SOURCE_DIR) / "scenes" / "cube.gltf";
  if (!fs::exists(scene)) GTEST_SKIP() << "no " << scene;
  const auto r = run("unwrap", scene.string() + " -o " + (dir / "out.gltf").string() + " --resolution 128 --report " +
                                   (dir / "report.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out.gltf"));
  const auto report = nlohmann::json::parse(lm::test::slurp(dir / "report.json"));
  EXPECT_EQ(report["atlas"]["resolution"], 128);
  EXPECT_EQ(report["atlas"]["padding"], 2);
  EXPECT_GT(report["charts"].get<int>(), 0);
  EXPECT_GT(report["coverage"].get<double>(), 0.3);
  EXPECT_NEAR(report["stretch"]["l2"].get<double>(), 1.0, 1e-6);  // a box's sides map isometrically
  for (const char* key : {"charts", "parameterize", "pack", "total"}) EXPECT_TRUE(report["seconds"].contains(key));
}

// The third-party scenes (scenes/real, committed with the repository) at
// three resolutions: the file unwrap writes, read back (float32 UVs), passes
// the layout check with unwrap's own padding, and the report's triangle
// counts add up to the triangles written.
class RealScene : public ::testing::TestWithParam<std::tuple<const char*, int>> {};

TEST_P(RealScene, PassesTheLayoutCheckAsWritten) {
  const auto [name, resolution] = GetParam();
  const fs::path dir = lm::test::scratch_dir();
  const fs::path scene = fs::path(LM_SOURCE_DIR) / "scenes" / "real" / (std::string(name) + ".glb");
  ASSERT_TRUE(fs::exists(scene)) << scene;
  const fs::path out = dir / "out.gltf", report = dir / "report.json";
  const auto r = run("unwrap", scene.string() + " -o " + out.string() + " --resolution " + std::to_string(resolution) +
                                   " --report " + report.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const lm::scene::Scene written = lm::scene::read_scene(out.string());
  const lm::check::CheckReport check =
      lm::check::check_layout(lm::check::lightmap_layout(written), lm::check::atlas_check_options(written.atlas));
  EXPECT_TRUE(check.is_valid()) << check.describe();
  EXPECT_EQ(written.atlas.padding, 2);
  const auto json = nlohmann::json::parse(lm::test::slurp(report));
  long long triangles = 0;
  for (const auto& mesh : written.meshes)
    if (written.is_receiver(mesh)) triangles += mesh.triangle_count();
  EXPECT_EQ(json["triangles"]["charted"].get<long long>(), triangles);
  long long left_out = 0;
  for (const auto& [kind, count] : json["triangles"]["left_out"].items()) left_out += count.get<long long>();
  EXPECT_EQ(json["triangles"]["receivers"].get<long long>(), triangles + left_out);
  // One warning line per kind, never one per triangle.
  EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 5) << r.err;
}

INSTANTIATE_TEST_SUITE_P(UnwrapCli, RealScene,
                         ::testing::Combine(::testing::Values("living_room", "room"), ::testing::Values(256, 512, 1024)),
                         [](const auto& test) {
                           return std::string(std::get<0>(test.param)) + "_" + std::to_string(std::get<1>(test.param));
                         });

// room.glb at 30 texels per metre needs about three 512² atlases: unwrap
// writes pages, every one a valid layout, every receiver triangle on one
// of them, and the glTF records each primitive's page.
TEST(UnwrapCli, ASceneLargerThanOneAtlasGetsPagesEachAValidLayout) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path scene = fs::path(LM_SOURCE_DIR) / "scenes" / "real" / "room.glb";
  const fs::path out = dir / "out.gltf", report = dir / "report.json";
  const auto r = run("unwrap", scene.string() + " -o " + out.string() +
                                   " --resolution 512 --texels-per-unit 30 --report " + report.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("lightmap pages of 512"), std::string::npos) << r.err;
  lm::scene::Scene written = lm::scene::read_scene(out.string());
  const auto json = nlohmann::json::parse(lm::test::slurp(report));
  ASSERT_GE(written.atlas.pages, 3);
  EXPECT_EQ(json["atlas"]["pages"].get<int>(), written.atlas.pages);
  EXPECT_DOUBLE_EQ(written.atlas.texels_per_unit, 30);
  long long on_pages = 0;
  for (int page = 0; page < written.atlas.pages; ++page) {
    lm::scene::select_page(written, page, out.string());
    long long on_page = 0;
    for (const auto& mesh : written.meshes)
      if (written.is_in_lightmap(mesh)) on_page += mesh.triangle_count();
    EXPECT_GT(on_page, 0) << "page " << page;
    on_pages += on_page;
    const lm::check::CheckReport check =
        lm::check::check_layout(lm::check::lightmap_layout(written), lm::check::atlas_check_options(written.atlas));
    EXPECT_TRUE(check.is_valid()) << "page " << page << ": " << check.describe();
  }
  EXPECT_EQ(json["triangles"]["charted"].get<long long>(), on_pages);
  // room.glb's largest primitive spans pages: its pieces after the first are named after their page.
  int named_pieces = 0;
  for (const auto& mesh : written.meshes)
    if (mesh.name.find(" (lightmap page " + std::to_string(mesh.lightmap_page) + ")") != std::string::npos) ++named_pieces;
  EXPECT_GE(named_pieces, 1);
  EXPECT_THROW(lm::scene::select_page(written, written.atlas.pages, out.string()), lm::Error);
}

TEST(UnwrapCli, HelpListsEveryOption) {
  const auto r = run("unwrap", "--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* option : {"--resolution", "--texels-per-unit", "--padding", "--max-chart-angle", "--keep-uv",
                             "--report", "--threads", "--quiet"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

TEST(UnwrapCli, MissingFile) {
  const fs::path dir = lm::test::scratch_dir();
  expect_failure_without_output((dir / "nope.gltf").string() + " -o " + (dir / "out.gltf").string(), dir / "nope.gltf",
                                dir / "out.gltf");
}

TEST(UnwrapCli, MalformedGltf) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path in = write(dir / "bad.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [");
  expect_failure_without_output(in.string() + " -o " + (dir / "out.gltf").string(), in, dir / "out.gltf");
}

TEST(UnwrapCli, MalformedObj) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path in = write(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n");
  expect_failure_without_output(in.string() + " -o " + (dir / "out.gltf").string(), in, dir / "out.gltf");
}

TEST(UnwrapCli, NanPositions) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path in = write(dir / "nan.obj", cube_obj("v nan 0 0"));
  expect_failure_without_output(in.string() + " -o " + (dir / "out.gltf").string(), in, dir / "out.gltf");
}

TEST(UnwrapCli, GltfWithNanPositions) {
  const fs::path dir = lm::test::scratch_dir();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const fs::path in = write(dir / "nan.gltf", gltf_mesh({0, 0, 0, 1, 0, 0, nan, 1, 0}, {0, 1, 2}));
  expect_failure_without_output(in.string() + " -o " + (dir / "out.gltf").string(), in, dir / "out.gltf");
  EXPECT_NE(run("unwrap", in.string() + " -o " + (dir / "out.gltf").string()).err.find("NaN"), std::string::npos);
}

TEST(UnwrapCli, GltfWithIndicesOutOfRange) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path in = write(dir / "index.gltf", gltf_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 7}));
  expect_failure_without_output(in.string() + " -o " + (dir / "out.gltf").string(), in, dir / "out.gltf");
  EXPECT_NE(run("unwrap", in.string() + " -o " + (dir / "out.gltf").string()).err.find("out of range"),
            std::string::npos);
}

TEST(UnwrapCli, OnlyDegenerateTriangles) {
  const fs::path dir = lm::test::scratch_dir();
  // Two triangles with collinear corners, and a sliver: its apex one float
  // step (at 12 m) off its base.
  const fs::path in = write(dir / "flat.obj",
                            "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 12 0 0\nv 12 1 0\nv 12.000001 0.5 0\n"
                            "f 1 2 3\nf 3 2 1\nf 4 5 6\n");
  const fs::path out = dir / "out.gltf";
  const auto r = run("unwrap", in.string() + " -o " + out.string());
  lm::test::expect_one_line_error(r, in.string());
  EXPECT_NE(r.err.find("all 3 receiver triangles are degenerate (zero-area: 2, slivers: 1)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(UnwrapCli, NoReceivers) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path in = write(dir / "lamp.gltf", gltf_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2}, /*emissive=*/true));
  const fs::path out = dir / "out.gltf";
  const auto r = run("unwrap", in.string() + " -o " + out.string() + " --report " + (dir / "r.json").string());
  lm::test::expect_one_line_error(r, in.string());
  EXPECT_NE(r.err.find("no receiver triangles to unwrap"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir / "r.json"));
}

TEST(UnwrapCli, EmptyScene) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path in = write(dir / "empty.obj", "# nothing\n");
  expect_failure_without_output(in.string() + " -o " + (dir / "out.gltf").string(), in, dir / "out.gltf");
}

TEST(UnwrapCli, ResolutionTooSmallForTheCharts) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path in = write(dir / "cube.obj", cube_obj());
  expect_failure_without_output(in.string() + " -o " + (dir / "out.gltf").string() + " --resolution 4", in,
                                dir / "out.gltf");
  expect_failure_without_output(in.string() + " -o " + (dir / "out.gltf").string() + " --texels-per-unit 1000 --max-pages 1",
                                in, dir / "out.gltf");
  expect_failure_without_output(in.string() + " -o " + (dir / "out.gltf").string() + " --texels-per-unit 1e6 --max-pages 4", in,
                                dir / "out.gltf");
}

TEST(UnwrapCli, DegenerateTrianglesAreAWarning) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path in = write(dir / "cube.obj", cube_obj() + "v 2 0 0\nf 1 2 9\n");  // collinear corners
  const auto r = run("unwrap", in.string() + " -o " + (dir / "out.gltf").string() + " --resolution 64");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("unwrap: warning: 1 zero-area triangles left out"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out.gltf"));
}

// A triangle whose material samples a 1×1 PNG through TEXCOORD_`set`.
std::string gltf_textured_on(int set) {
  nlohmann::json j = nlohmann::json::parse(gltf_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2}));
  j["images"] = {{{"uri", "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg=="}}};
  j["textures"] = {{{"source", 0}}};
  j["materials"][0]["pbrMetallicRoughness"] = {{"baseColorTexture", {{"index", 0}, {"texCoord", set}}}};
  return j.dump();
}

// unwrap writes TEXCOORD_1: a texture looked up there would be drawn through the lightmap UVs.
TEST(UnwrapCli, ATextureOnTexcoord1IsAWarningNamingTheMaterial) {
  const fs::path dir = lm::test::scratch_dir();
  for (const int set : {0, 1}) {
    const fs::path in = write(dir / ("textured" + std::to_string(set) + ".gltf"), gltf_textured_on(set));
    const auto r = run("unwrap", in.string() + " -o " + (dir / "out.gltf").string() + " --resolution 64");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string warning = "unwrap: warning: " + in.string() + ": material \"m\" samples its base colour texture on TEXCOORD_1";
    EXPECT_EQ(r.err.find(warning) != std::string::npos, set == 1) << r.err;
  }
}

TEST(UnwrapCli, KeepUvRejectsAFoldedChartNamingTheTriangle) {
  const fs::path dir = lm::test::scratch_dir();
  // A unit square in two triangles sharing the edge 1-3 in position and UV;
  // the second's UVs wind the other way: the chart folds over that edge.
  const fs::path in = write(dir / "folded.obj",
                            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 2 0.5\n"
                            "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n");
  expect_failure_without_output(in.string() + " -o " + (dir / "out.gltf").string() + " --keep-uv", in,
                                dir / "out.gltf");
  const auto r = run("unwrap", in.string() + " -o " + (dir / "out.gltf").string() + " --keep-uv");
  // An OBJ's vt are its lightmap UVs, named as the OBJ names them.
  EXPECT_NE(r.err.find("mesh \"folded\": texture coordinates: triangle 1 is flipped"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("TEXCOORD"), std::string::npos) << r.err;
}

TEST(UnwrapCli, BadOptionIsACommandLineMistake) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path in = write(dir / "cube.obj", cube_obj());
  const auto r = run("unwrap", in.string() + " -o " + (dir / "out.gltf").string() + " --padding -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "out.gltf"));
}

}  // namespace
