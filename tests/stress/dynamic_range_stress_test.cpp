// Lightmaps spanning 1e-6 to 1e6 lux through `wavelet` and `compose`. The
// gradient is normalised by a percentile of its own energy, so it does not
// change when the lightmap is scaled by a power of two (exact in float);
// compose must keep every chart texel as it was, rounded to half.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <functional>

#include <gtest/gtest.h>

#include "exr/exr_io.h"
#include "stress_support.h"

namespace {

using namespace lm::stress;

constexpr int kGutter = 2;  // uncovered texels around the one chart

// A lightmap of one chart inside a 2-texel gutter, R = G = B = value(x, y).
lm::Image lightmap_of(int size, const std::function<double(int, int)>& value) {
  lm::Image map(size, size, lm::lightmap_channels());
  for (int y = kGutter; y < size - kGutter; ++y)
    for (int x = kGutter; x < size - kGutter; ++x) {
      for (int c = 0; c < 3; ++c) map.at(c, x, y) = float(value(x, y));
      map.at(3, x, y) = 1.0f;
    }
  return map;
}

struct Pattern {
  const char* name;
  std::function<double(int x, int y, int size)> value;
};

const std::vector<Pattern>& patterns() {
  static const std::vector<Pattern> all = {
      {"LogRamp", [](int x, int, int n) { return std::pow(10.0, -6.0 + 12.0 * x / (n - 1)); }},
      {"Step", [](int x, int, int n) { return x < n / 2 ? 1e-6 : 1e6; }},
      {"Checkerboard", [](int x, int y, int) { return (x + y) % 2 ? 1e-6 : 1e6; }},
      {"Firefly", [](int x, int y, int n) { return x == n / 2 && y == n / 3 ? 1e6 : 1e-6; }},
      {"FlatMicrolux", [](int, int, int) { return 1e-6; }},
      {"FlatMegalux", [](int, int, int) { return 1e6; }},
  };
  return all;
}

lm::Image pattern_map(const Pattern& pattern, int size, double factor = 1.0) {
  return lightmap_of(size, [&](int x, int y) { return factor * pattern.value(x, y, size); });
}

struct WaveletOptions {
  const char* name;
  const char* args;
};
const WaveletOptions kWaveletOptions[] = {{"Default", ""},
                                          {"Relative", "--relative"},
                                          {"HaarGamma", "--filter haar --gamma 0.5"},
                                          {"Cdf97SymmetricRelative", "--filter cdf97 --mode symmetric --relative"}};

class DynamicRange : public ::testing::TestWithParam<std::tuple<int, int>> {
 protected:
  const Pattern& pattern() const { return patterns()[std::size_t(std::get<0>(GetParam()))]; }
  std::string options() const { return kWaveletOptions[std::get<1>(GetParam())].args; }
};

// The gradient is valid, and the same (to 1e-5, float rounding of the
// percentile and the relative floor) for the map × 2^20 and × 2^-20.
TEST_P(DynamicRange, WaveletGradientIsValidAndScaleInvariant) {
  const fs::path dir = lm::test::scratch_dir();
  const int size = sized(64, 512);
  std::vector<lm::Image> gradients;
  for (const double factor : {1.0, 0x1p20, 0x1p-20}) {
    const fs::path map = dir / ("map" + std::to_string(gradients.size()) + ".exr");
    const fs::path gradient = dir / ("gradient" + std::to_string(gradients.size()) + ".exr");
    lm::exr::write_exr(map.string(), pattern_map(pattern(), size, factor));
    ASSERT_TRUE(stage("wavelet", quoted(map) + " " + options(), gradient, expect_valid_gradient));
    gradients.push_back(read_finite_exr(gradient));
  }
  for (std::size_t k = 1; k < gradients.size(); ++k)
    for (const char* name : {"R", "G", "B", "A"}) {
      const auto& a = gradients[0].channel(name).texels;
      const auto& b = gradients[k].channel(name).texels;
      float worst = 0;
      for (std::size_t t = 0; t < a.size(); ++t) worst = std::max(worst, std::abs(a[t] - b[t]));
      EXPECT_LE(worst, 1e-5f) << name << " of the map scaled " << (k == 1 ? "up" : "down");
    }
}

// compose keeps every chart texel: to half rounding (relative 2^-11 in the
// normal range, 2^-25 absolute among subnormals), 65504 above the half range,
// and exactly with --pixel-type float.
INSTANTIATE_TEST_SUITE_P(Stress, DynamicRange,
                         ::testing::Combine(::testing::Range(0, int(patterns().size())),
                                            ::testing::Range(0, int(std::size(kWaveletOptions)))),
                         [](const auto& test) {
                           return std::string(patterns()[std::size_t(std::get<0>(test.param))].name) +
                                  kWaveletOptions[std::get<1>(test.param)].name;
                         });

class DynamicRangeCompose : public ::testing::TestWithParam<int> {
 protected:
  const Pattern& pattern() const { return patterns()[std::size_t(GetParam())]; }
};

TEST_P(DynamicRangeCompose, KeepsEveryChartTexel) {
  const fs::path dir = lm::test::scratch_dir();
  const int size = sized(64, 512);
  const fs::path map = dir / "map.exr";
  const lm::Image input = pattern_map(pattern(), size);
  lm::exr::write_exr(map.string(), input);
  for (const char* type : {"half", "float"}) {
    SCOPED_TRACE(type);
    const fs::path out = dir / (std::string(type) + ".exr");
    ASSERT_TRUE(stage("compose", "--direct " + quoted(map) + " --pixel-type " + type, out, expect_finite_exr));
    const lm::Image composed = read_finite_exr(out);
    const bool half = std::string(type) == "half";
    long wrong = 0;
    for (const char* name : {"R", "G", "B"}) {
      const auto& out_texels = composed.channel(name).texels;
      for (std::size_t t = 0; t < out_texels.size(); ++t) {
        if (input.channel("A").texels[t] != 1.0f) continue;
        const double in = input.channel(name).texels[t];
        const double expected = half ? std::min(in, 65504.0) : in;
        const double tolerance = half ? std::max(expected * 0x1p-11, 0x1p-25) : 0.0;
        if (!(std::abs(out_texels[t] - expected) <= tolerance) && ++wrong == 1)
          ADD_FAILURE() << name << " of texel " << t << ": " << out_texels[t] << " lux, expected " << expected;
      }
    }
    EXPECT_EQ(wrong, 0) << "chart texels changed by compose";
  }
}

INSTANTIATE_TEST_SUITE_P(Stress, DynamicRangeCompose, ::testing::Range(0, int(patterns().size())),
                         [](const auto& test) { return std::string(patterns()[std::size_t(test.param)].name); });

}  // namespace
