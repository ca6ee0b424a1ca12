#include "wavelet/dwt2.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>

#include "exr/exr_io.h"
#include "wavelet/pywt_reference.h"
#include "wavelet/test_images.h"

namespace lm::wavelet {
namespace {

struct Size {
  int width, height;
};

// Compares every band of every filter and mode with pywt.dwt2 on each image.
// PyWavelets returns (cA, (cH, cV, cD)); cH = 'da' is high-passed along axis 0
// (the columns) = our HL, cV = 'ad' along axis 1 (the rows) = our LH.
template <class T>
void expect_bands_match_pywt(const std::vector<test::PywtInput<T>>& inputs, double tolerance) {
  std::vector<std::pair<std::string, std::string>> cases;
  for (Filter f : all_filters())
    for (Mode m : {Mode::Periodization, Mode::Symmetric}) cases.emplace_back(pywt_name(f), mode_name(m));
  const auto references = test::pywt_dwt2(inputs, cases);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const test::PywtInput<T>& in = inputs[i];
    Plane<T> image(in.width, in.height);
    image.texels.assign(in.values.begin(), in.values.end());
    double scale = 0.0;
    for (T v : in.values) scale = std::max(scale, std::abs(double(v)));
    std::size_t k = 0;
    for (Filter f : all_filters())
      for (Mode m : {Mode::Periodization, Mode::Symmetric}) {
        const Bands<T> bands = dwt2(image, f, m);
        const std::vector<double>& ref = references[i][k++];
        const std::size_t n = bands.ll.texels.size();
        ASSERT_EQ(bands.ll.width, band_length(in.width, f, m));
        ASSERT_EQ(ref.size(), 4 * n) << pywt_name(f) << " " << mode_name(m) << ": band size differs from pywt's";
        const Plane<T>* ours[] = {&bands.ll, &bands.hl, &bands.lh, &bands.hh};  // pywt order cA, cH, cV, cD
        double worst = 0.0;
        for (int b = 0; b < 4; ++b)
          for (std::size_t t = 0; t < n; ++t)
            worst = std::max(worst, std::abs(double(ours[b]->texels[t]) - ref[std::size_t(b) * n + t]));
        EXPECT_LE(worst, tolerance * scale) << filter_name(f) << " (" << pywt_name(f) << ") " << mode_name(m)
                                            << " " << in.width << "x" << in.height;
      }
  }
}

// Even, odd, and smaller than the longest filter (d20 has 20 taps).
template <class T>
std::vector<test::PywtInput<T>> random_inputs(std::uint64_t seed) {
  std::vector<test::PywtInput<T>> inputs;
  for (auto [w, h] : {std::pair{32, 24}, {33, 21}, {7, 5}, {3, 2}}) {
    const std::vector<double> v = test::random_values(w, h, seed++);
    inputs.push_back({std::vector<T>(v.begin(), v.end()), w, h});
  }
  return inputs;
}

// A real baked lightmap (tests/cli/wavelet/data/README.md).
const char* kRealLightmap = LM_SOURCE_DIR "/tests/cli/wavelet/data/demo_96.exr";

template <class T>
std::vector<test::PywtInput<T>> lightmap_inputs() {
  std::vector<test::PywtInput<T>> inputs;
  const Image real = exr::read_exr(kRealLightmap).image;
  for (const char* c : {"R", "G"}) {
    const Texels<float>& v = real.channel(c).texels;
    inputs.push_back({std::vector<T>(v.begin(), v.end()), real.width, real.height});
  }
  for (auto [w, h] : {std::pair{64, 48}, {45, 31}}) {
    const Image lightmap = test::synthetic_lightmap(w, h, 3.0f);
    for (const char* c : {"R", "B"}) {
      const Texels<float>& v = lightmap.channel(c).texels;
      inputs.push_back({std::vector<T>(v.begin(), v.end()), w, h});
    }
  }
  return inputs;
}

// Tolerances relative to the largest |value|: 1e-10 in double (the rounding of
// the taps and of 4-6 lifting steps is ~1e-15; bior4.4's taps agree with the
// lifting factorisation to 4e-13), 1e-5 in float (pywt also computes in float32).
TEST(Dwt2, BandsEqualPywtInDoubleForRandomImagesAndLightmaps) {
  if (const std::string why = test::pywt_unavailable(); !why.empty()) GTEST_SKIP() << why;
  std::vector<test::PywtInput<double>> inputs = random_inputs<double>(1), maps = lightmap_inputs<double>();
  inputs.insert(inputs.end(), maps.begin(), maps.end());
  expect_bands_match_pywt(inputs, 1e-10);
}

TEST(Dwt2, BandsEqualPywtInFloatForRandomImagesAndLightmaps) {
  if (const std::string why = test::pywt_unavailable(); !why.empty()) GTEST_SKIP() << why;
  std::vector<test::PywtInput<float>> inputs = random_inputs<float>(11), maps = lightmap_inputs<float>();
  inputs.insert(inputs.end(), maps.begin(), maps.end());
  expect_bands_match_pywt(inputs, 1e-5);
}

TEST(Dwt2, PeriodizationOfEvenSizesWorksInTheImageBuffer) {
  Plane<double> image(16, 8);
  const std::vector<double> v = test::random_values(16, 8, 3);
  image.texels.assign(v.begin(), v.end());
  const double* buffer = image.texels.data();
  const Plane<double> packed = dwt2_packed(std::move(image), Filter::D4, Mode::Periodization);
  EXPECT_EQ(packed.texels.data(), buffer);
  EXPECT_EQ(packed.width, 16);
  EXPECT_EQ(packed.height, 8);
}

TEST(Dwt2, ResultDoesNotDependOnTheThreadCount) {
  Plane<float> image(301, 77);
  const std::vector<double> v = test::random_values(301, 77, 5);
  image.texels.assign(v.begin(), v.end());
  for (Filter f : {Filter::D4, Filter::Cdf97, Filter::D20}) {
    Plane<float> one, two;
    {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
      one = dwt2_packed(image, f, Mode::Symmetric);
    }
    {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
      two = dwt2_packed(image, f, Mode::Symmetric);
    }
    EXPECT_EQ(one.texels, two.texels) << filter_name(f);
  }
}

TEST(Dwt2, BandImageHoldsLayersOfRgbAtHalfResolution) {
  const Image lightmap = test::synthetic_lightmap(20, 14);
  const Image bands = band_image(lightmap, Filter::Haar, Mode::Periodization);
  EXPECT_EQ(bands.width, 10);
  EXPECT_EQ(bands.height, 7);
  EXPECT_EQ(bands.channels.size(), 12u);
  // Haar LL of a 2x2 block is its sum / 2.
  const double sum = lightmap.at(1, 4, 6) + lightmap.at(1, 5, 6) + lightmap.at(1, 4, 7) + lightmap.at(1, 5, 7);
  EXPECT_NEAR(bands.channel("LL.G").texels[bands.offset(2, 3)], sum / 2.0, 1e-3);
}

}  // namespace
}  // namespace lm::wavelet
