// Byte-identical output at --threads 1 and --threads 2 for the tools whose
// CLI tests do not check it already (bake, wavelet, relax, compose and
// evaluate do, in tests/cli/<tool>/): unwrap, remap and preview, on a real
// pipeline's files.
#include <cmath>

#include <gtest/gtest.h>

#include "exr/exr_io.h"
#include "stress_support.h"

namespace {

using namespace lm::stress;
using lm::test::run;
using lm::test::slurp;

// Runs `tool args -o <dir>/<name>-1<ext>` and `... -2<ext>` at one and two
// threads and expects the same bytes.
void expect_same_bytes_at_one_and_two_threads(const std::string& tool, const std::string& args, const fs::path& dir,
                                              const std::string& name, const std::string& extension) {
  const fs::path one = dir / (name + "-1" + extension), two = dir / (name + "-2" + extension);
  const auto a = run(tool, args + " --quiet --threads 1 -o " + quoted(one));
  const auto b = run(tool, args + " --quiet --threads 2 -o " + quoted(two));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string bytes = slurp(one);
  EXPECT_FALSE(bytes.empty());
  EXPECT_TRUE(bytes == slurp(two)) << tool << " " << name << ": the outputs at 1 and 2 threads differ";
}

// A smooth warp of an n² atlas, curved enough to be refined: every node moves
// along u by 2 texels · sin(πu) sin(πv), the border stays in place.
void write_curved_warp(const fs::path& path, int n) {
  lm::Image warp(n + 1, n + 1, {"u", "v"});
  const double pi = 3.14159265358979323846;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double u = double(i) / n, v = double(j) / n;
      warp.at(0, i, j) = float(u + 2.0 / n * std::sin(pi * u) * std::sin(pi * v));
      warp.at(1, i, j) = float(v);
    }
  lm::exr::write_exr(path.string(), warp);
}

TEST(Determinism, UnwrapGivesTheSameBytesAtOneAndTwoThreads) {
  const fs::path dir = lm::test::scratch_dir();
  // 2072 triangles in some 250 charts: packing has work to share.
  expect_same_bytes_at_one_and_two_threads("unwrap", quoted(shipped_scene("small_occluders.gltf")) + " --resolution 256",
                                           dir, "atlas", ".gltf");
}

TEST(Determinism, RemapAndPreviewGiveTheSameBytesAtOneAndTwoThreads) {
  const fs::path dir = lm::test::scratch_dir();
  const PipelineFiles f = pipeline_files(dir);
  ASSERT_TRUE(stage("unwrap", quoted(shipped_scene("hard_shadow.gltf")) + " --resolution 64", f.atlas, expect_valid_layout));
  ASSERT_TRUE(stage("bake", quoted(f.atlas) + " --samples 4", f.pass0, expect_valid_lightmap));
  ASSERT_TRUE(stage("wavelet", quoted(f.pass0) + " --gamma 0.5", f.gradient, expect_valid_gradient));
  ASSERT_TRUE(stage("relax", quoted(f.gradient), f.warp, expect_valid_warp));
  expect_same_bytes_at_one_and_two_threads("remap", quoted(f.atlas) + " " + quoted(f.warp) + " --no-refine", dir,
                                           "damped", ".gltf");
  // Refinement (752 triangles added to 128) on a one-chart atlas: no padding
  // between charts to lose.
  const fs::path plane = dir / "plane.gltf", curved = dir / "curved-warp.exr";
  ASSERT_TRUE(stage("unwrap", quoted(shipped_scene("plane_point.gltf")) + " --resolution 64", plane, expect_valid_layout));
  write_curved_warp(curved, 64);
  expect_same_bytes_at_one_and_two_threads("remap", quoted(plane) + " " + quoted(curved) + " --tolerance 0.01", dir,
                                           "refined", ".gltf");
  expect_same_bytes_at_one_and_two_threads(
      "preview", quoted(f.atlas) + " " + quoted(f.pass0) + " --size 160 --texel-grid", dir, "view", ".png");
  expect_same_bytes_at_one_and_two_threads(
      "preview", quoted(f.atlas) + " " + quoted(f.pass0) + " --layout --warp " + quoted(f.warp) + " --size 160", dir,
      "layout", ".png");
}

}  // namespace
