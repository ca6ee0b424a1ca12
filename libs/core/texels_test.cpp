#include "core/texels.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdint>

#include "core/image.h"

namespace lm {
namespace {

// Floats in one 2 MiB huge page: filled_texels writes in blocks of these.
constexpr std::size_t kFloatsPerHugePage = (std::size_t(2) << 20) / sizeof(float);

std::size_t count_not_equal(const Texels<float>& texels, float value) {
  return std::size_t(std::count_if(texels.begin(), texels.end(), [&](float t) { return t != value; }));
}

TEST(FilledTexels, EveryTexelHoldsTheValueAcrossHugePageBlocks) {
  // Sizes around the block boundaries: empty, one texel, a page's worth and
  // several pages plus a ragged tail (the buffer's start is rarely aligned).
  for (std::size_t count : {std::size_t(0), std::size_t(1), kFloatsPerHugePage - 1, kFloatsPerHugePage,
                            kFloatsPerHugePage + 1, 5 * kFloatsPerHugePage + 12345}) {
    const Texels<float> texels = filled_texels(count, 0.75f);
    ASSERT_EQ(texels.size(), count);
    EXPECT_EQ(count_not_equal(texels, 0.75f), 0u) << count << " texels";
  }
}

TEST(FilledTexels, DoublesAreFilledToo) {
  const Texels<double> texels = filled_texels(3 * kFloatsPerHugePage + 7, -2.5);
  EXPECT_TRUE(std::all_of(texels.begin(), texels.end(), [](double t) { return t == -2.5; }));
}

TEST(FilledTexels, SameTexelsAtOneAndTwoThreads) {
  const std::size_t count = 4 * kFloatsPerHugePage + 99;
  Texels<float> one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = filled_texels(count, 3.0f);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = filled_texels(count, 3.0f);
  }
  EXPECT_TRUE(one == two);
}

TEST(Image, LargeChannelsAreFilledEverywhere) {
  // 1500 × 1500 floats span several huge pages per channel.
  const Image image(1500, 1500, {"R", "A"}, 1.0f);
  for (const Channel& channel : image.channels) EXPECT_EQ(count_not_equal(channel.texels, 1.0f), 0u) << channel.name;
  Image more = image;
  EXPECT_EQ(count_not_equal(more.add_channel("mask", -1.0f).texels, -1.0f), 0u);
}

TEST(Image, UnwrittenChannelHasTheImageSize) {
  Image image(7, 5, {"R"});
  Channel& mask = image.add_unwritten_channel("mask");
  ASSERT_EQ(mask.texels.size(), image.texel_count());
  std::fill(mask.texels.begin(), mask.texels.end(), 2.0f);
  EXPECT_EQ(image.at(image.channel_index("mask"), 6, 4), 2.0f);
  EXPECT_EQ(image.channel("R").texels.size(), image.texel_count());
}

}  // namespace
}  // namespace lm
