// End-to-end runs of `wavelet` on small EXR lightmaps in a scratch folder.
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "../tool_runner.h"
#include "core/atomic_write.h"
#include "exr/exr_io.h"
#include "wavelet/dwt2.h"
#include "wavelet/pywt_reference.h"
#include "wavelet/test_images.h"

namespace lm {
namespace {

namespace fs = std::filesystem;
using test::expect_one_line_error;
using test::run;

std::string write_lightmap(const fs::path& dir, const std::string& name, const Image& image) {
  const std::string path = (dir / (name + ".exr")).string();
  exr::write_exr(path, image);
  return path;
}

float texel(const Image& image, const char* name, int x, int y) { return image.channel(name).texels[image.offset(x, y)]; }

// Rows [0, 4) at 10 lux, rows [4, 9) at 30 lux, on a 7 × 9 chart.
Image step_lightmap() {
  Image image(7, 9, lightmap_channels(), 1.0f);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 7; ++x)
      for (int c = 0; c < 3; ++c) image.at(c, x, y) = y < 4 ? 10.0f : 30.0f;
  return image;
}

TEST(WaveletCli, HaarStepEdgeGradientWithHeaderAndMask) {
  const fs::path dir = test::scratch_dir();
  const std::string in = write_lightmap(dir, "step", step_lightmap());
  const fs::path out = dir / "grad.exr";
  const test::ToolRun r = run("wavelet", in + " -o " + out.string() + " --filter haar");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const exr::ExrFile file = exr::read_exr(out.string());
  const Image& g = file.image;
  ASSERT_EQ(g.width, 7);
  ASSERT_EQ(g.height, 9);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 7; ++x) {
      EXPECT_EQ(texel(g, "B", x, y), y == 3 ? 1.0f : 0.0f);  // south of the texels above the edge
      EXPECT_EQ(texel(g, "R", x, y), y == 4 ? 1.0f : 0.0f);  // north of the texels below it
      EXPECT_EQ(texel(g, "G", x, y), 0.0f);
      EXPECT_EQ(texel(g, "A", x, y), 0.0f);
      EXPECT_EQ(texel(g, "mask", x, y), 1.0f);
    }
  EXPECT_EQ(file.attributes.at("tool"), "wavelet");
  EXPECT_NEAR(std::stod(file.attributes.at("wavelet:scale")), 20.0 / std::sqrt(2.0), 1e-5);
  EXPECT_EQ(file.attributes.at("wavelet:percentile"), "99");
  EXPECT_NE(file.attributes.at("wavelet:filter").find("haar"), std::string::npos);
}

// Runs --bands for every filter and mode on `in` and compares channel G with pywt.dwt2.
void expect_cli_bands_match_pywt(const fs::path& dir, const std::string& in, const Image& lightmap) {
  std::vector<std::pair<std::string, std::string>> cases;
  for (wavelet::Filter f : wavelet::all_filters())
    for (wavelet::Mode m : {wavelet::Mode::Periodization, wavelet::Mode::Symmetric})
      cases.emplace_back(wavelet::pywt_name(f), wavelet::mode_name(m));
  const lm::Texels<float>& g = lightmap.channel("G").texels;
  const auto reference =
      wavelet::test::pywt_dwt2<float>({{std::vector<float>(g.begin(), g.end()), lightmap.width, lightmap.height}}, cases);
  double scale = 0.0;
  for (float v : g) scale = std::max(scale, double(std::abs(v)));
  std::size_t k = 0;
  for (wavelet::Filter f : wavelet::all_filters())
    for (wavelet::Mode m : {wavelet::Mode::Periodization, wavelet::Mode::Symmetric}) {
      const fs::path out = dir / ("bands-" + std::to_string(k) + ".exr");
      const test::ToolRun r = run("wavelet", in + " --bands " + out.string() + " --filter " + wavelet::filter_name(f) +
                                                 " --mode " + wavelet::mode_name(m));
      ASSERT_EQ(r.exit_code, 0) << r.err;
      const Image bands = exr::read_exr(out.string()).image;
      const std::vector<double>& ref = reference[0][k++];
      const std::size_t n = bands.texel_count();
      ASSERT_EQ(ref.size(), 4 * n) << wavelet::filter_name(f);
      // pywt's (cA, cH, cV, cD): cH is high-passed along the columns (our HL), cV along the rows (our LH).
      const char* ours[] = {"LL.G", "HL.G", "LH.G", "HH.G"};
      for (int b = 0; b < 4; ++b)
        for (std::size_t i = 0; i < n; ++i)
          ASSERT_NEAR(bands.channel(ours[b]).texels[i], ref[std::size_t(b) * n + i], 1e-5 * scale)
              << wavelet::filter_name(f) << " " << wavelet::mode_name(m) << " " << ours[b];
    }
}

TEST(WaveletCli, BandsEqualPywtForEveryFilterAndModeOnASyntheticLightmap) {
  if (const std::string why = wavelet::test::pywt_unavailable(); !why.empty()) GTEST_SKIP() << why;
  const fs::path dir = test::scratch_dir();
  const Image lightmap = wavelet::test::synthetic_lightmap(41, 27, 2.0f);
  expect_cli_bands_match_pywt(dir, write_lightmap(dir, "lightmap", lightmap), lightmap);
}

TEST(WaveletCli, BandsEqualPywtForEveryFilterAndModeOnABakedLightmap) {
  if (const std::string why = wavelet::test::pywt_unavailable(); !why.empty()) GTEST_SKIP() << why;
  const std::string in = LM_SOURCE_DIR "/tests/cli/wavelet/data/demo_96.exr";
  expect_cli_bands_match_pywt(test::scratch_dir(), in, exr::read_exr(in).image);
}

TEST(WaveletCli, ThreadCountDoesNotChangeTheTexels) {
  const fs::path dir = test::scratch_dir();
  const std::string in = write_lightmap(dir, "lightmap", wavelet::test::synthetic_lightmap(300, 200, 1.0f));
  const fs::path one = dir / "one.exr", two = dir / "two.exr";
  ASSERT_EQ(run("wavelet", in + " -o " + one.string() + " --relative --threads 1").exit_code, 0);
  ASSERT_EQ(run("wavelet", in + " -o " + two.string() + " --relative --threads 2").exit_code, 0);
  const Image a = exr::read_exr(one.string()).image, b = exr::read_exr(two.string()).image;
  for (const char* c : {"R", "G", "B", "A", "mask"}) EXPECT_EQ(a.channel(c).texels, b.channel(c).texels) << c;
}

TEST(WaveletCli, CompareReportsLowerPeakForASpreadTransition) {
  const fs::path dir = test::scratch_dir();
  Image sharp(64, 16, lightmap_channels(), 1.0f), spread = sharp;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c) {
        sharp.at(c, x, y) = x < 32 ? 100.0f : 400.0f;
        spread.at(c, x, y) = float(100.0 + 300.0 * std::clamp((x - 28) / 8.0, 0.0, 1.0));
      }
  const std::string a = write_lightmap(dir, "a", sharp), b = write_lightmap(dir, "b", spread);
  const test::ToolRun r = run("wavelet", "--compare " + a + " " + b + " --filter haar");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("p99"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("B/A"), std::string::npos) << r.out;
  // Haar: 8 ramp edges of 300/8 each against one of 300: p99 ratio 1/8, spans 9 edges' texels.
  EXPECT_NE(r.out.find("0.1250"), std::string::npos) << r.out;
}

// Bad inputs: exit 1, one line naming the file, and no output left behind.
void expect_rejected(const std::string& input, const fs::path& out) {
  const test::ToolRun r = run("wavelet", input + " -o " + out.string());
  expect_one_line_error(r, input);
  EXPECT_FALSE(fs::exists(out)) << r.err;
}

TEST(WaveletCli, NotAnExrIsRejected) {
  const fs::path dir = test::scratch_dir();
  const fs::path bad = dir / "text.exr";
  write_atomically(bad.string(), [](const std::string& p) { std::ofstream(p) << "not an image\n"; });
  expect_rejected(bad.string(), dir / "out.exr");
  expect_rejected((dir / "missing.exr").string(), dir / "out.exr");
}

TEST(WaveletCli, MissingColourChannelsAreRejected) {
  const fs::path dir = test::scratch_dir();
  const std::string in = write_lightmap(dir, "noblue", Image(8, 8, {"R", "G", "A"}, 1.0f));
  expect_rejected(in, dir / "out.exr");
  const test::ToolRun r = run("wavelet", in + " -o " + (dir / "out.exr").string());
  EXPECT_NE(r.err.find("B"), std::string::npos) << r.err;
}

TEST(WaveletCli, NanAndInfiniteTexelsAreRejected) {
  const fs::path dir = test::scratch_dir();
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    Image image = step_lightmap();
    image.at(1, 3, 3) = bad;
    expect_rejected(write_lightmap(dir, std::isnan(bad) ? "nan" : "inf", image), dir / "out.exr");
  }
}

TEST(WaveletCli, AbsurdAndZeroSizesAreRejected) {
  const fs::path dir = test::scratch_dir();
  const std::string wide = write_lightmap(dir, "wide", Image(exr::kMaxDimension + 1, 1, lightmap_channels(), 1.0f));
  expect_rejected(wide, dir / "out.exr");
  // A valid file whose data window is patched to xMax = xMin - 1 (zero width).
  const std::string small = write_lightmap(dir, "small", Image(4, 4, lightmap_channels(), 1.0f));
  std::string bytes = read_file_bytes(small);
  const std::string key = std::string("dataWindow") + '\0' + "box2i" + '\0';
  const std::size_t at = bytes.find(key);
  ASSERT_NE(at, std::string::npos);
  const std::size_t x_max = at + key.size() + 4 + 8;  // size field, then xMin, yMin
  const std::int32_t minus_one = -1;
  bytes.replace(x_max, 4, reinterpret_cast<const char*>(&minus_one), 4);
  const fs::path empty = dir / "empty.exr";
  write_atomically(empty.string(), [&](const std::string& p) { std::ofstream(p, std::ios::binary) << bytes; });
  expect_rejected(empty.string(), dir / "out.exr");
}

TEST(WaveletCli, CommandLineMistakesExitTwo) {
  EXPECT_EQ(run("wavelet", "").exit_code, 2);
  EXPECT_EQ(run("wavelet", "in.exr").exit_code, 2);  // no output asked for
  EXPECT_EQ(run("wavelet", "in.exr -o x.exr --filter db2").exit_code, 2);
  EXPECT_EQ(run("wavelet", "in.exr -o x.exr --gamma 0").exit_code, 2);
}

}  // namespace
}  // namespace lm
