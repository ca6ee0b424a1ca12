// The whole pipeline (unwrap → bake → wavelet → relax → remap → bake →
// compose) through the built tools on scenes at extreme scales and on tiny
// and huge atlases. Every stage must succeed with valid output or fail with
// one line and no file (stress_support.h).
#include <algorithm>
#include <cstdint>
#include <fstream>

#include <gtest/gtest.h>

#include "exr/exr_io.h"
#include "stress_support.h"

namespace {

using namespace lm::stress;
using lm::test::run;

class ExtremeScale : public ::testing::TestWithParam<double> {};

// 1 mm and 10 km versions of hard_shadow (light intensity × scale², so the
// irradiance is that of the 1 m scene) run through every stage, and their
// first bake sees the same mean irradiance as the 1 m scene's: 1 % covers the
// texels the packing rounds differently at another scale.
TEST_P(ExtremeScale, HardShadowRunsThroughThePipelineWithTheIrradianceOfOneMetre) {
  const double scale = GetParam();
  const fs::path dir = lm::test::scratch_dir();
  const fs::path scaled = dir / "scaled.gltf";
  write_scaled_scene(shipped_scene("hard_shadow.gltf"), scale, scaled);
  const int resolution = sized(64, 512);
  const PipelineFiles f = pipeline_files(dir);
  ASSERT_EQ(run_pipeline(scaled, f, resolution), 7);

  const fs::path reference_dir = dir / "one_metre";
  fs::create_directories(reference_dir);
  const PipelineFiles reference = pipeline_files(reference_dir);
  ASSERT_TRUE(stage("unwrap", quoted(shipped_scene("hard_shadow.gltf")) + " --resolution " + std::to_string(resolution),
                    reference.atlas, expect_valid_layout));
  ASSERT_TRUE(stage("bake", quoted(reference.atlas) + " --samples 8", reference.pass0, expect_valid_lightmap));
  const double expected = mean_covered_irradiance(read_finite_exr(reference.pass0));
  EXPECT_NEAR(mean_covered_irradiance(read_finite_exr(f.pass0)), expected, 0.01 * expected);
}

INSTANTIATE_TEST_SUITE_P(Stress, ExtremeScale, ::testing::Values(1e-3, 1e4), [](const auto& test) {
  return test.param < 1 ? std::string("OneMillimetre") : std::string("TenKilometres");
});

class TinyAtlas : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

// A one-chart plane must go all the way at 8² and 16²; a scene of many
// charts may stop early, but only with a clean one-line error.
TEST_P(TinyAtlas, EveryStageSucceedsOrFailsCleanly) {
  const auto& [scene, resolution] = GetParam();
  const fs::path dir = lm::test::scratch_dir();
  const int done = run_pipeline(shipped_scene(scene), pipeline_files(dir), resolution);
  RecordProperty("stages_done", done);
  if (scene == "plane_point.gltf") {
    EXPECT_EQ(done, 7);
  }
}

INSTANTIATE_TEST_SUITE_P(Stress, TinyAtlas,
                         ::testing::Combine(::testing::Values("plane_point.gltf", "hard_shadow.gltf", "cube.gltf"),
                                            ::testing::Values(8, 16)),
                         [](const auto& test) {
                           std::string name = std::get<0>(test.param);
                           name = name.substr(0, name.find('.'));
                           name.erase(std::remove(name.begin(), name.end(), '_'), name.end());
                           return name + std::to_string(std::get<1>(test.param));
                         });

// A size past a tool's limit is refused — a command-line mistake (exit 2) or
// a one-line error (exit 1) — and leaves no file.
void expect_refused(const lm::test::ToolRun& r, const fs::path& output) {
  EXPECT_TRUE(r.exit_code == 1 || r.exit_code == 2) << r.err;
  if (r.exit_code == 1) {
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(fs::exists(output));
}

TEST(HugeAtlas, ResolutionsPastTheLimitsAreRefusedWithoutOutput) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path out = dir / "out.gltf", map = dir / "map.exr";
  expect_refused(run("unwrap", quoted(shipped_scene("plane_point.gltf")) + " --resolution 65536 -o " + quoted(out)), out);
  expect_refused(run("bake", quoted(shipped_scene("plane_point.gltf")) + " --resolution 16384 -o " + quoted(map)), map);
}

// An 8×8 EXR whose header claims 40000×40000 texels (its dataWindow patched):
// every tool that reads an EXR refuses it in one line before allocating.
fs::path write_exr_claiming_40000_squared(const fs::path& path, const std::vector<std::string>& channels) {
  lm::exr::write_exr(path.string(), lm::Image(8, 8, channels, 0.5f));
  std::string bytes = lm::test::slurp(path);
  const std::string key = std::string("dataWindow\0box2i\0", 17);
  const std::size_t at = bytes.find(key);
  EXPECT_NE(at, std::string::npos);
  const std::int32_t box[4] = {0, 0, 39999, 39999};
  bytes.replace(at + key.size() + 4, sizeof box, reinterpret_cast<const char*>(box), sizeof box);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

TEST(HugeAtlas, ExrClaimingFortyThousandSquaredIsOneLineErrorInEveryReader) {
  const fs::path dir = lm::test::scratch_dir();
  const fs::path map = write_exr_claiming_40000_squared(dir / "lightmap.exr", lm::lightmap_channels());
  const fs::path gradient = write_exr_claiming_40000_squared(dir / "gradient.exr", {"R", "G", "B", "A", "mask"});
  const fs::path warp = write_exr_claiming_40000_squared(dir / "warp.exr", {"u", "v"});
  const fs::path out = dir / "out";
  const fs::path scene = dir / "atlas.gltf";
  ASSERT_TRUE(stage("unwrap", quoted(shipped_scene("plane_point.gltf")) + " --resolution 8", scene, expect_valid_layout));
  const std::string to_out = " -o " + quoted(out);
  const std::vector<std::tuple<std::string, std::string, fs::path>> runs = {
      {"wavelet", quoted(map) + to_out, map},
      {"relax", quoted(gradient) + to_out, gradient},
      {"remap", quoted(scene) + " " + quoted(warp) + to_out, warp},
      {"compose", "--direct " + quoted(map) + to_out, map},
      {"preview", quoted(scene) + " " + quoted(map) + to_out, map},
      {"evaluate", quoted(scene) + " " + quoted(scene) + " " + quoted(map) + " --json " + quoted(out), map},
  };
  for (const auto& [tool, args, named] : runs) {
    SCOPED_TRACE(tool);
    lm::test::expect_one_line_error(run(tool, args), named.string());
    EXPECT_FALSE(fs::exists(out));
  }
}

// The long form only: a 4096² atlas (16.8 M texels) through every stage.
// The case is about sizes (buffers, indices, the validators at that count),
// so relax gets a capped budget: settling at 4096² would take hours, and
// BreakRelax checks relax's whole budget on hostile gradients at 256².
TEST(HugeAtlas, FourThousandSquaredRunsThroughThePipelineInTheLongForm) {
  if (!is_long_form()) GTEST_SKIP() << "long form only (scripts/stress)";
  constexpr int kRelaxSteps = 100;
  const fs::path dir = lm::test::scratch_dir();
  EXPECT_EQ(run_pipeline(shipped_scene("hard_shadow.gltf"), pipeline_files(dir), 4096, kRelaxSteps), 7);
}

}  // namespace
