#include "wavelet/gradient.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "exr/exr_io.h"
#include "wavelet/test_images.h"

namespace lm::wavelet {
namespace {

enum Dir { kNorth = 0, kEast = 1, kSouth = 2, kWest = 3 };

float dir(const Gradient& g, Dir d, int x, int y) { return g.image.at(int(d), x, y); }

// Rows [0, k) at `above` lux, rows [k, h) at `below` lux, full coverage.
Image horizontal_step(int w, int h, int k, float above, float below) {
  Image image(w, h, lightmap_channels(), 1.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) image.at(c, x, y) = y < k ? above : below;
  return image;
}

Image transposed(const Image& in) {
  Image out(in.height, in.width, {});
  for (const Channel& c : in.channels) {
    Channel& t = out.add_channel(c.name);
    for (int y = 0; y < in.height; ++y)
      for (int x = 0; x < in.width; ++x) t.texels[out.offset(y, x)] = c.texels[in.offset(x, y)];
  }
  return out;
}

GradientOptions with_filter(Filter f, Mode m = Mode::Symmetric) {
  GradientOptions o;
  o.filter = f;
  o.mode = m;
  return o;
}

TEST(Gradient, HaarStepEdgeIsSouthAboveAndNorthBelowExactly) {
  const Gradient g = gradient(horizontal_step(12, 10, 4, 10.0f, 30.0f), with_filter(Filter::Haar));
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 12; ++x) {
      EXPECT_EQ(dir(g, kSouth, x, y), y == 3 ? 1.0f : 0.0f) << x << "," << y;
      EXPECT_EQ(dir(g, kNorth, x, y), y == 4 ? 1.0f : 0.0f) << x << "," << y;
      EXPECT_EQ(dir(g, kEast, x, y), 0.0f);
      EXPECT_EQ(dir(g, kWest, x, y), 0.0f);
      EXPECT_EQ(g.image.channel("mask").texels[g.image.offset(x, y)], 1.0f);
    }
  EXPECT_NEAR(g.scale, 20.0 / std::sqrt(2.0), 1e-5);  // |10 - 30| / sqrt 2
}

TEST(Gradient, PeriodizationWrapsTheImageBorderIntoASecondEdge) {
  const Gradient g = gradient(horizontal_step(6, 10, 4, 10.0f, 30.0f), with_filter(Filter::Haar, Mode::Periodization));
  for (int y = 0; y < 10; ++y) {
    EXPECT_EQ(dir(g, kSouth, 2, y), y == 3 || y == 9 ? 1.0f : 0.0f) << y;
    EXPECT_EQ(dir(g, kNorth, 2, y), y == 4 || y == 0 ? 1.0f : 0.0f) << y;
  }
}

TEST(Gradient, LongerFiltersPutTheStepWithinTwoTexelsAndNothingSideways) {
  // Symmetric mode: periodization would wrap row 39 onto row 0, a second step.
  for (Filter f : all_filters())
    for (Mode m : {Mode::Symmetric}) {
      const Gradient g = gradient(horizontal_step(24, 40, 20, 50.0f, 800.0f), with_filter(f, m));
      for (int x = 0; x < 24; ++x) {
        int south_max = 0, north_max = 0;
        for (int y = 0; y < 40; ++y) {
          if (dir(g, kSouth, x, y) > dir(g, kSouth, x, south_max)) south_max = y;
          if (dir(g, kNorth, x, y) > dir(g, kNorth, x, north_max)) north_max = y;
          EXPECT_EQ(dir(g, kEast, x, y), 0.0f) << filter_name(f);
          EXPECT_EQ(dir(g, kWest, x, y), 0.0f) << filter_name(f);
        }
        EXPECT_NEAR(south_max, 19, 2) << filter_name(f) << " " << mode_name(m);
        EXPECT_NEAR(north_max, 20, 2) << filter_name(f) << " " << mode_name(m);
        // The edge's own texels carry energy on the edge's side.
        EXPECT_GT(dir(g, kSouth, x, 19), 0.1f) << filter_name(f);
        EXPECT_GT(dir(g, kNorth, x, 20), 0.1f) << filter_name(f);
      }
    }
}

TEST(Gradient, TransposingSwapsNorthSouthWithWestEast) {
  Image lightmap = test::synthetic_lightmap(37, 29, 7.0f);
  for (Filter f : {Filter::Haar, Filter::D4, Filter::D12, Filter::Cdf97})
    for (bool relative : {false, true}) {
      GradientOptions o = with_filter(f);
      o.relative = relative;
      const Gradient g = gradient(lightmap, o);
      const Gradient t = gradient(transposed(lightmap), o);
      for (int y = 0; y < 29; ++y)
        for (int x = 0; x < 37; ++x) {
          ASSERT_EQ(dir(g, kNorth, x, y), dir(t, kWest, y, x)) << filter_name(f) << " " << x << "," << y;
          ASSERT_EQ(dir(g, kSouth, x, y), dir(t, kEast, y, x));
          ASSERT_EQ(dir(g, kEast, x, y), dir(t, kSouth, y, x));
          ASSERT_EQ(dir(g, kWest, x, y), dir(t, kNorth, y, x));
        }
    }
}

TEST(Gradient, ConstantImageGivesZero) {
  Image image(19, 23, lightmap_channels(), 1.0f);
  for (int c = 0; c < 3; ++c) std::fill(image.channels[std::size_t(c)].texels.begin(), image.channels[std::size_t(c)].texels.end(), 321.7f);
  for (Filter f : all_filters())
    for (Mode m : {Mode::Symmetric, Mode::Periodization})
      for (bool relative : {false, true}) {
        GradientOptions o = with_filter(f, m);
        o.relative = relative;
        const Gradient g = gradient(image, o);
        for (int c = 0; c < 4; ++c)
          for (float v : g.image.channels[std::size_t(c)].texels) ASSERT_EQ(v, 0.0f) << filter_name(f);
        EXPECT_EQ(g.scale, 0.0);
      }
}

TEST(Gradient, FlatChartsNextToGuttersHaveNoBorderEnergy) {
  // Two flat charts of different brightness, a one-texel gutter between
  // them, garbage in the gutter: none of it is a transition.
  Image image(30, 20, lightmap_channels(), 0.0f);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 30; ++x) {
      const bool chart1 = x >= 3 && x < 14 && y >= 2 && y < 17;
      const bool chart2 = x >= 15 && x < 28 && y >= 0 && y < 20;
      const float v = chart1 ? 40.0f : chart2 ? 900.0f : float(1000 * ((x * 7 + y * 3) % 5));
      for (int c = 0; c < 3; ++c) image.at(c, x, y) = v;
      image.at(3, x, y) = chart1 || chart2 ? 1.0f : 0.0f;
    }
  for (Filter f : all_filters())
    for (bool relative : {false, true}) {
      GradientOptions o = with_filter(f);
      o.relative = relative;
      const Gradient g = gradient(image, o);
      for (int c = 0; c < 4; ++c)
        for (float v : g.image.channels[std::size_t(c)].texels) ASSERT_EQ(v, 0.0f) << filter_name(f);
      EXPECT_EQ(g.image.channel("mask").texels, image.channel("A").texels);
    }
}

TEST(Gradient, GutterTexelsAreZeroAndTheMaskIsTheCoverage) {
  const Image lightmap = test::synthetic_lightmap(50, 40, 123.0f);
  const Gradient g = gradient(lightmap, GradientOptions{});
  const Texels<float>& a = lightmap.channel("A").texels;
  EXPECT_EQ(g.image.channel("mask").texels, a);
  float largest = 0.0f;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 4; ++c) {
      const float v = g.image.channels[std::size_t(c)].texels[i];
      if (a[i] == 0.0f) {
        ASSERT_EQ(v, 0.0f);
      }
      ASSERT_GE(v, 0.0f);
      ASSERT_LE(v, 1.0f);
      largest = std::max(largest, v);
    }
  EXPECT_EQ(largest, 1.0f);
}

TEST(Gradient, RealLightmapGuttersAreZeroAndTransposeSwapsDirections) {
  const Image real = exr::read_exr(LM_SOURCE_DIR "/tests/cli/wavelet/data/demo_96.exr").image;
  GradientOptions o;
  o.relative = true;
  const Gradient g = gradient(real, o), t = gradient(transposed(real), o);
  const Texels<float>& a = real.channel("A").texels;
  std::size_t gutters = 0, lit = 0;
  for (int y = 0; y < real.height; ++y)
    for (int x = 0; x < real.width; ++x) {
      const std::size_t i = real.offset(x, y);
      gutters += a[i] == 0.0f;
      for (int c = 0; c < 4; ++c) {
        if (a[i] == 0.0f) {
          ASSERT_EQ(g.image.channels[std::size_t(c)].texels[i], 0.0f);
        }
        lit += g.image.channels[std::size_t(c)].texels[i] > 0.0f;
      }
      ASSERT_EQ(dir(g, kNorth, x, y), dir(t, kWest, y, x));
      ASSERT_EQ(dir(g, kEast, x, y), dir(t, kSouth, y, x));
    }
  EXPECT_GT(gutters, 0u);
  EXPECT_GT(lit, 100u);
  EXPECT_EQ(g.image.channel("mask").texels, a);
}

TEST(Gradient, RelativeIsUnchangedWhenTheLightmapIsScaledBy1000) {
  const Image lightmap = test::synthetic_lightmap(48, 36);
  Image scaled = lightmap;
  for (int c = 0; c < 3; ++c)
    for (float& v : scaled.channels[std::size_t(c)].texels) v *= 1000.0f;
  GradientOptions o;
  o.relative = true;
  const Gradient g = gradient(lightmap, o), s = gradient(scaled, o);
  EXPECT_NEAR(s.epsilon / g.epsilon, 1000.0, 1e-3);
  // Only the float rounding of the scaled input (~6e-8 relative) differs.
  for (int c = 0; c < 4; ++c)
    for (std::size_t i = 0; i < lightmap.texel_count(); ++i)
      ASSERT_NEAR(g.image.channels[std::size_t(c)].texels[i], s.image.channels[std::size_t(c)].texels[i], 1e-5);
}

TEST(Gradient, RelativeWeighsTenToTwentyLikeAThousandToTwoThousand) {
  // Left half: rows step 10 -> 20; right half: 1000 -> 2000 (Haar: exact edges).
  Image image(16, 12, lightmap_channels(), 1.0f);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) image.at(c, x, y) = (x < 8 ? 10.0f : 1000.0f) * (y < 6 ? 1.0f : 2.0f);
  GradientOptions o = with_filter(Filter::Haar);
  o.relative = true;
  o.relative_floor = 1e-6;
  const Gradient rel = gradient(image, o);
  EXPECT_NEAR(dir(rel, kSouth, 2, 5), dir(rel, kSouth, 13, 5), 1e-4);
  // (10 - 20)/sqrt2 / 15 against the 10 -> 1000 step's 990/sqrt2 / 505, which sets the scale.
  EXPECT_NEAR(dir(rel, kSouth, 2, 5), (10.0 / 15.0) / (990.0 / 505.0), 1e-4);
  o.relative = false;
  const Gradient abs = gradient(image, o);
  EXPECT_LT(dir(abs, kSouth, 2, 5), 0.02f * dir(abs, kSouth, 13, 5));
}

TEST(Gradient, RelativeStaysFiniteAtZeroAndNearZero) {
  Image image(20, 20, lightmap_channels(), 1.0f);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x)
      for (int c = 0; c < 3; ++c) image.at(c, x, y) = x < 10 ? 0.0f : (y % 2 ? 1e-30f : 1e-3f * float(x));
  image.at(0, 15, 15) = 50.0f;
  for (Filter f : all_filters()) {
    GradientOptions o = with_filter(f);
    o.relative = true;
    const Gradient g = gradient(image, o);
    EXPECT_TRUE(std::isfinite(g.scale));
    for (int c = 0; c < 4; ++c)
      for (float v : g.image.channels[std::size_t(c)].texels) ASSERT_TRUE(v >= 0.0f && v <= 1.0f) << v;
    // Deep inside the black half there is no energy (D20 reaches the 1e-30 texels).
    EXPECT_LT(dir(g, kEast, 0, 3), 1e-20f);
  }
  Image black(8, 8, lightmap_channels(), 0.0f);
  for (float& a : black.channel("A").texels) a = 1.0f;
  GradientOptions o;
  o.relative = true;
  const Gradient g = gradient(black, o);
  EXPECT_EQ(g.scale, 0.0);
}

TEST(Gradient, OneFireflyDoesNotSetTheScale) {
  // 1600 edge values of the steps against the firefly's 8: the 99th percentile
  // lands on the steps, where the maximum would make them 1e-4.
  Image image(200, 200, lightmap_channels(), 1.0f);
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x)
      for (int c = 0; c < 3; ++c) image.at(c, x, y) = (y / 40) % 2 ? 200.0f : 100.0f;
  for (int c = 0; c < 3; ++c) image.at(c, 5, 5) = 1.0e6f;
  const Gradient g = gradient(image, with_filter(Filter::Haar));
  EXPECT_EQ(dir(g, kSouth, 30, 39), 1.0f);
  EXPECT_EQ(dir(g, kNorth, 30, 40), 1.0f);
}

TEST(Gradient, GainAndGammaShapeTheNormalisedEnergy) {
  const Image lightmap = test::synthetic_lightmap(40, 30);
  const Gradient plain = gradient(lightmap, GradientOptions{});
  GradientOptions o;
  o.gain = 0.5;
  o.gamma = 2.0;
  const Gradient shaped = gradient(lightmap, o);
  EXPECT_EQ(shaped.scale, plain.scale);
  for (std::size_t i = 0; i < lightmap.texel_count(); ++i) {
    const float p = plain.image.channels[1].texels[i];
    if (p < 1.0f) {
      ASSERT_NEAR(shaped.image.channels[1].texels[i], 0.5 * p * p, 1e-6);
    }
  }
}

TEST(Gradient, OutputDoesNotDependOnTheThreadCount) {
  const Image lightmap = test::synthetic_lightmap(130, 97, 2.0f);
  for (Filter f : {Filter::D4, Filter::Cdf53, Filter::D16}) {
    GradientOptions o = with_filter(f);
    o.relative = true;
    Gradient one, two;
    {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
      one = gradient(lightmap, o);
    }
    {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
      two = gradient(lightmap, o);
    }
    for (int c = 0; c < 5; ++c) EXPECT_EQ(one.image.channels[std::size_t(c)].texels, two.image.channels[std::size_t(c)].texels);
  }
}

TEST(Gradient, PercentileIsTheNearestRankOfThePositiveValues) {
  Texels<float> values;
  std::vector<float> positive;
  for (int i = 0; i < 1000; ++i) {
    const float v = i % 3 == 0 ? 0.0f : float(std::exp(20.0 * Rng(9, std::uint64_t(i)).uniform() - 10.0));
    values.push_back(v);
    if (v > 0.0f) positive.push_back(v);
  }
  std::sort(positive.begin(), positive.end());
  for (double p : {1.0, 50.0, 99.0, 100.0}) {
    const std::size_t rank = std::size_t(std::ceil(p / 100.0 * double(positive.size()))) - 1;
    EXPECT_EQ(percentile_of_positive({&values}, p), positive[rank]) << p;
  }
  const Texels<float> zeros = filled_texels(10, 0.0f);
  EXPECT_EQ(percentile_of_positive({&zeros}, 99.0), 0.0f);
}

TEST(Gradient, MissingColourChannelThrows) {
  Image image(4, 4, {"R", "G", "A"}, 1.0f);
  EXPECT_THROW(gradient(image, GradientOptions{}), lm::Error);
  EXPECT_THROW(parse_source("luma"), lm::Error);
}

}  // namespace
}  // namespace lm::wavelet
