#include "compose/preview.h"

#include <algorithm>
#include <cmath>

#include "exr/png_io.h"

namespace lm::compose {

Image preview_image(const Image& lightmap, double exposure_ev) {
  const double scale = std::exp2(exposure_ev);
  Image out(lightmap.width, lightmap.height, {"R", "G", "B"});
  for (int c = 0; c < 3; ++c) {
    const std::vector<float>& in = lightmap.channel(out.channels[std::size_t(c)].name).texels;
    std::vector<float>& texels = out.channels[std::size_t(c)].texels;
    for (std::size_t i = 0; i < in.size(); ++i) texels[i] = exr::srgb_encode(float(in[i] * scale));
  }
  return out;
}

std::size_t clamp_to_half_range(Image& image) {
  std::size_t clamped = 0;
  for (Channel& channel : image.channels)
    for (float& v : channel.texels)
      if (std::abs(v) > kHalfMax) {
        v = std::clamp(v, -kHalfMax, kHalfMax);
        ++clamped;
      }
  return clamped;
}

}  // namespace lm::compose
