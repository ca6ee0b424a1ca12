#include "compose/layers.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace lm::compose {
namespace {

// A 4×3 layer: chart texels (x < 3) hold `value` + x in R, 2× in G, 3× in B; column 3 is gutter.
Layer layer(const std::string& name, float value, int width = 4, int height = 3) {
  Layer l{name, "/tmp/" + name + ".exr", Image(width, height, lightmap_channels())};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const bool is_chart = x < 3;
      l.image.at(0, x, y) = value + x;
      l.image.at(1, x, y) = 2 * (value + x);
      l.image.at(2, x, y) = 3 * (value + x);
      l.image.at(3, x, y) = is_chart ? 1.0f : 0.0f;
    }
  return l;
}

std::string error_of(const std::vector<Layer>& layers, const std::string& expression) {
  try {
    combine_layers(layers, Expression::parse(expression));
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(DefaultExpression, DropsMissingLayersFromTheFormula) {
  EXPECT_EQ(default_expression({"direct", "indirect", "ao"}), "(direct + indirect) * ao");
  EXPECT_EQ(default_expression({"direct", "indirect"}), "direct + indirect");
  EXPECT_EQ(default_expression({"direct", "ao"}), "direct * ao");
  EXPECT_EQ(default_expression({"indirect", "ao"}), "indirect * ao");
  EXPECT_EQ(default_expression({"direct"}), "direct");
  EXPECT_EQ(default_expression({"ao"}), "ao");
  EXPECT_THROW(default_expression({}), Error);
}

TEST(CombineLayers, DefaultFormulaPerChannelInChartsAndBlackGutter) {
  const std::vector<Layer> layers{layer("direct", 10), layer("indirect", 2), layer("ao", 0.5f)};
  const Image out = combine_layers(layers, Expression::parse(default_expression({"direct", "indirect", "ao"})));
  ASSERT_EQ(out.width, 4);
  ASSERT_EQ(out.height, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 3; ++c) {
        const double k = c + 1;  // channel multiplier of layer()
        const double expected = x < 3 ? (k * (10 + x) + k * (2 + x)) * (k * (0.5 + x)) : 0.0;
        EXPECT_FLOAT_EQ(out.at(c, x, y), float(expected)) << x << "," << y << " channel " << c;
        EXPECT_EQ(out.at(3, x, y), x < 3 ? 1.0f : 0.0f);
      }
}

TEST(CombineLayers, CustomExpressionUsesOnlyItsLayers) {
  const std::vector<Layer> layers{layer("direct", 10), layer("ao", 0.5f)};
  const Image out = combine_layers(layers, Expression::parse("2 * direct - 1"));
  EXPECT_FLOAT_EQ(out.at(0, 1, 2), 2 * 11 - 1);
  EXPECT_FLOAT_EQ(out.at(2, 0, 0), 2 * 30 - 1);
}

TEST(CombineLayers, DifferentSizeNamesTheFile) {
  const std::vector<Layer> layers{layer("direct", 1), layer("ao", 1, 4, 4)};
  EXPECT_EQ(error_of(layers, "direct * ao"), "/tmp/ao.exr: 4x4 texels, but /tmp/direct.exr has 4x3");
}

TEST(CombineLayers, MissingChannelNamesTheFile) {
  std::vector<Layer> layers{layer("direct", 1), layer("ao", 1)};
  layers[1].image.channels.erase(layers[1].image.channels.begin() + 1);  // drop G
  EXPECT_EQ(error_of(layers, "direct * ao"),
            "/tmp/ao.exr: no channel \"G\" (an effect layer holds R, G, B, A)");
}

TEST(CombineLayers, DisagreeingCoverageNamesTheFileAndTexel) {
  std::vector<Layer> layers{layer("direct", 1), layer("indirect", 1), layer("ao", 1)};
  layers[2].image.at(3, 3, 1) = 1.0f;  // ao claims a gutter texel
  layers[2].image.at(3, 0, 2) = 0.0f;
  EXPECT_EQ(error_of(layers, "direct"),
            "/tmp/ao.exr: coverage (A) differs from /tmp/direct.exr at 2 texels, first at texel (3, 1)");
}

TEST(MakeLayer, TakesPlainOrLayerPrefixedChannels) {
  Image plain(2, 1, {"A", "B", "G", "R"}, 0.0f);  // EXR order
  plain.channel("G").texels = {1, 2};
  const Layer from_plain = make_layer("direct", "d.exr", plain);
  ASSERT_EQ(from_plain.image.channels.size(), 4u);
  EXPECT_EQ(from_plain.image.channels[1].name, "G");
  EXPECT_EQ(from_plain.image.channels[1].texels, (Texels<float>{1, 2}));

  Image layered(2, 1, {"A", "ao.B", "ao.G", "ao.R", "direct.R"}, 0.0f);
  layered.channel("ao.R").texels = {0.5f, 0.25f};
  layered.channel("A").texels = {1, 0};
  const Layer ao = make_layer("ao", "m.exr", layered);
  EXPECT_EQ(ao.image.channels[0].texels, (Texels<float>{0.5f, 0.25f}));
  EXPECT_EQ(ao.image.channels[3].texels, (Texels<float>{1, 0}));
  try {
    make_layer("direct", "m.exr", layered);
    ADD_FAILURE() << "no direct.G: expected an error";
  } catch (const Error& error) {
    EXPECT_STREQ(error.what(), "m.exr: no channel \"direct.G\" (an effect layer holds R, G, B, A)");
  }
}

TEST(CombineLayers, ExpressionNameWithoutLayerIsAnError) {
  EXPECT_EQ(error_of({layer("direct", 1)}, "direct * ao"), "--expr: no layer \"ao\" was given");
}

TEST(CombineLayers, OverflowToInfinityIsAnError) {
  EXPECT_NE(error_of({layer("direct", 1)}, "direct * 1e300").find("overflows to infinity"), std::string::npos);
}

}  // namespace
}  // namespace lm::compose
