// End-to-end runs of `remap` on scenes and warps written to a scratch folder.
#include <cmath>
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "../tool_runner.h"
#include "check/layout_check.h"
#include "exr/exr_io.h"
#include "scene/scene_io.h"
#include "remap/test_meshes.h"
#include "warp/warp_grid.h"

namespace {

namespace fs = std::filesystem;
using lm::test::run;

// A 64² atlas, padding 2: two charts of one mesh and a second mesh.
lm::scene::Scene test_scene() {
  using lm::check::grid_layout;
  const lm::check::GridLayout a =
      lm::check::merged(grid_layout(6, 6, 0.2, 0.2, 0.8, 0.8), grid_layout(3, 2, 0.05, 0.85, 0.45, 0.95));
  const lm::check::GridLayout b = grid_layout(4, 4, 0.85, 0.05, 0.95, 0.45);
  return lm::remap::testing::scene_of({lm::remap::testing::grid_mesh(a, "a"), lm::remap::testing::grid_mesh(b, "b")},
                                     128, 2);
}

struct Files {
  fs::path dir, scene, warp, out, report;
};

Files write_inputs(const lm::scene::Scene& scene, const lm::warp::WarpGrid& warp) {
  Files f;
  f.dir = lm::test::scratch_dir();
  f.scene = f.dir / "scene.gltf";
  f.warp = f.dir / "warp.exr";
  f.out = f.dir / "out.gltf";
  f.report = f.dir / "report.json";
  lm::scene::write_scene(f.scene.string(), scene);
  lm::exr::write_exr(f.warp.string(), lm::warp::warp_image(warp));
  return f;
}

std::string args(const Files& f, const std::string& extra = "") {
  return f.scene.string() + " " + f.warp.string() + " -o " + f.out.string() + " --report " + f.report.string() + " " +
         extra;
}

lm::check::CheckReport check_scene(const lm::scene::Scene& s) {
  std::vector<lm::check::UvMesh> views;
  for (const auto& m : s.meshes) views.push_back({&m.UV1, &m.F, nullptr});
  lm::check::CheckOptions o;
  o.width = o.height = s.atlas.resolution;
  o.padding = s.atlas.padding;
  return lm::check::check_layout(views, o);
}

void expect_failure_without_output(const lm::test::ToolRun& r, const Files& f, const std::string& named) {
  lm::test::expect_one_line_error(r, named);
  EXPECT_FALSE(fs::exists(f.out));
  EXPECT_FALSE(fs::exists(f.report));
}

TEST(RemapCli, HelpDescribesTheTool) {
  const auto r = run("remap", "--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--no-refine"), std::string::npos);
  EXPECT_NE(r.out.find("--tolerance"), std::string::npos);
}

TEST(RemapCli, IdentityWarpWritesTheSameUvs) {
  const Files f = write_inputs(test_scene(), lm::warp::identity_warp(128, 128));
  const auto r = run("remap", args(f));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const lm::scene::Scene in = lm::scene::read_scene(f.scene.string());
  const lm::scene::Scene out = lm::scene::read_scene(f.out.string());
  ASSERT_EQ(out.meshes.size(), in.meshes.size());
  for (std::size_t i = 0; i < in.meshes.size(); ++i) {
    const auto& a = in.meshes[i].UV1;
    const auto& b = out.meshes[i].UV1;
    ASSERT_EQ(a.rows(), b.rows());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * std::size_t(a.size())), 0);
    EXPECT_EQ(in.meshes[i].V, out.meshes[i].V);
    EXPECT_EQ(in.meshes[i].N, out.meshes[i].N);
    EXPECT_EQ(in.meshes[i].UV0, out.meshes[i].UV0);
    EXPECT_EQ(in.meshes[i].F, out.meshes[i].F);
  }
  EXPECT_EQ(out.atlas.resolution, 128);
  EXPECT_EQ(out.atlas.padding, 2);
  const std::string report = lm::test::slurp(f.report);
  EXPECT_NE(report.find("\"valid\": true"), std::string::npos) << report;
  EXPECT_NE(report.find("\"added\": 0"), std::string::npos) << report;
}

TEST(RemapCli, CurvedWarpIsRefinedAndTheOutputValidates) {
  const Files f = write_inputs(test_scene(), lm::remap::testing::twist_warp(128, 2 * M_PI, 0.28));
  const auto r = run("remap", args(f));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const lm::scene::Scene in = lm::scene::read_scene(f.scene.string());
  const lm::scene::Scene out = lm::scene::read_scene(f.out.string());
  EXPECT_GT(out.meshes[0].F.rows(), in.meshes[0].F.rows());
  EXPECT_EQ(out.meshes[1].F.rows(), in.meshes[1].F.rows());  // outside the twist
  const lm::check::CheckReport check = check_scene(out);  // as read back: float32 UVs
  EXPECT_TRUE(check.is_valid()) << check.describe();
  // The new vertices carry attributes: positions stay on the plane of the chart.
  const auto& m = out.meshes[0];
  const Eigen::Vector3d n = (m.V.row(1) - m.V.row(0)).cross(m.V.row(7) - m.V.row(0)).normalized();
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) EXPECT_NEAR(n.dot(m.V.row(v) - m.V.row(0)), 0.0, 1e-5);
}

// Two pages with the same chart in the same place: remap --page 1 follows
// the warp on page 1 only; page 0's mesh is written back as it was.
TEST(RemapCli, PageMovesOnlyThatPagesMeshes) {
  lm::scene::Scene scene = test_scene();
  scene.meshes.resize(1);
  scene.meshes.push_back(scene.meshes[0]);
  scene.meshes[1].name = "a on page 1";
  scene.meshes[1].lightmap_page = 1;
  scene.atlas.pages = 2;
  const Files f = write_inputs(scene, lm::remap::testing::twist_warp(128, 2 * M_PI, 0.28));
  const auto r = run("remap", args(f, "--page 1"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const lm::scene::Scene in = lm::scene::read_scene(f.scene.string());
  lm::scene::Scene out = lm::scene::read_scene(f.out.string());
  ASSERT_EQ(out.meshes.size(), 2u);
  EXPECT_EQ(out.atlas.pages, 2);
  EXPECT_EQ(out.meshes[0].lightmap_page, 0);
  EXPECT_EQ(out.meshes[1].lightmap_page, 1);
  EXPECT_EQ(out.meshes[0].UV1, in.meshes[0].UV1);
  EXPECT_EQ(out.meshes[0].F, in.meshes[0].F);
  EXPECT_GT(out.meshes[1].F.rows(), in.meshes[1].F.rows());
  lm::scene::Scene page1 = out;
  page1.meshes.erase(page1.meshes.begin());
  const lm::check::CheckReport check = check_scene(page1);
  EXPECT_TRUE(check.is_valid()) << check.describe();
  fs::remove(f.out), fs::remove(f.report);
  expect_failure_without_output(run("remap", args(f, "--page 2")), f, f.scene.string() + ": no lightmap page 2");
}

TEST(RemapCli, NoRefineKeepsTheTrianglesAndValidates) {
  const Files f = write_inputs(test_scene(), lm::remap::testing::twist_warp(128, 2 * M_PI, 0.28));
  const auto r = run("remap", args(f, "--no-refine"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("remap: warning: warp damped at"), std::string::npos) << r.err;
  const lm::scene::Scene out = lm::scene::read_scene(f.out.string());
  const lm::scene::Scene in = lm::scene::read_scene(f.scene.string());
  EXPECT_EQ(out.meshes[0].F, in.meshes[0].F);
  EXPECT_TRUE(check_scene(out).is_valid()) << check_scene(out).describe();
}

TEST(RemapCli, WarpForAnotherResolutionIsRejected) {
  const Files f = write_inputs(test_scene(), lm::warp::identity_warp(64, 64));
  expect_failure_without_output(run("remap", args(f)), f, f.warp.string());
}

TEST(RemapCli, InvertedWarpIsRejected) {
  lm::warp::WarpGrid w = lm::warp::identity_warp(128, 128);
  w.du[w.node_index(40, 40)] = 3.0 / 128;  // past its right neighbour
  const Files f = write_inputs(test_scene(), w);
  const auto r = run("remap", args(f));
  expect_failure_without_output(r, f, f.warp.string());
  EXPECT_NE(r.err.find("inverted"), std::string::npos) << r.err;
}

TEST(RemapCli, NanWarpIsRejected) {
  const Files f = write_inputs(test_scene(), lm::warp::identity_warp(128, 128));
  lm::Image image = lm::warp::warp_image(lm::warp::identity_warp(128, 128));
  image.at(1, 3, 4) = std::nanf("");
  lm::exr::write_exr(f.warp.string(), image);
  expect_failure_without_output(run("remap", args(f)), f, f.warp.string());
}

TEST(RemapCli, WarpWithoutUvChannelsIsRejected) {
  const Files f = write_inputs(test_scene(), lm::warp::identity_warp(128, 128));
  lm::exr::write_exr(f.warp.string(), lm::Image(129, 129, {"R", "G"}));
  expect_failure_without_output(run("remap", args(f)), f, f.warp.string());
}

TEST(RemapCli, InvalidInputLayoutFailsNamingTheTriangles) {
  lm::scene::Scene s = test_scene();
  s.meshes[1].UV1.row(0) << 0.5, 0.5;  // drags mesh b's corner into mesh a's chart
  const Files f = write_inputs(s, lm::warp::identity_warp(128, 128));
  const auto r = run("remap", args(f));
  expect_failure_without_output(r, f, f.scene.string());
  EXPECT_NE(r.err.find("fails validation"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mesh 1 triangle 0"), std::string::npos) << r.err;
}

TEST(RemapCli, MeshWithoutLightmapUvsAsksForUnwrap) {
  lm::scene::Scene s = test_scene();
  for (auto& m : s.meshes) m.UV1.resize(0, 2);
  const Files f = write_inputs(s, lm::warp::identity_warp(128, 128));
  const auto r = run("remap", args(f));
  expect_failure_without_output(r, f, f.scene.string());
  EXPECT_NE(r.err.find("run unwrap"), std::string::npos) << r.err;
}

TEST(RemapCli, MissingInputsAndBadArguments) {
  const Files f = write_inputs(test_scene(), lm::warp::identity_warp(128, 128));
  const fs::path missing = f.dir / "missing.gltf";
  expect_failure_without_output(
      run("remap", missing.string() + " " + f.warp.string() + " -o " + f.out.string()), f, missing.string());
  const auto no_output = run("remap", f.scene.string() + " " + f.warp.string());
  EXPECT_EQ(no_output.exit_code, 2);
  const auto bad_tolerance = run("remap", args(f, "--tolerance -1"));
  EXPECT_EQ(bad_tolerance.exit_code, 2);
  EXPECT_FALSE(fs::exists(f.out));
}

}  // namespace
