#include "compose/preview.h"

#include <algorithm>
#include <cmath>

#include "exr/png_io.h"

namespace lm::compose {

Image preview_image(const Image& lightmap, double exposure_ev) {
  return exr::srgb_picture(lightmap, std::exp2(exposure_ev));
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
