#include "compose/smooth.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace lm::compose {

std::string filter_name(Filter filter) {
  switch (filter) {
    case Filter::None: return "none";
    case Filter::Bilinear: return "bilinear";
    case Filter::Box: return "box";
  }
  return "none";
}

Image smooth(const Image& lightmap, Filter filter) {
  const Texels<float>& alpha = lightmap.channel("A").texels;
  if (filter == Filter::None) return lightmap;
  // Separable 1D taps; the 2D weight of (dx, dy) is taps[dx+1] * taps[dy+1].
  const double centre = filter == Filter::Box ? 1.0 : 2.0;
  const double taps[3] = {1.0, centre, 1.0};
  const int w = lightmap.width, h = lightmap.height;
  const int a = lightmap.channel_index("A");
  Image out = lightmap;
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x = 0; x < w; ++x) {
        if (alpha[lightmap.offset(x, y)] <= 0.0f) continue;
        for (std::size_t c = 0; c < lightmap.channels.size(); ++c) {
          if (int(c) == a) continue;
          double sum = 0.0, weight = 0.0;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int nx = x + dx, ny = y + dy;
              if (nx < 0 || ny < 0 || nx >= w || ny >= h || alpha[lightmap.offset(nx, ny)] <= 0.0f) continue;
              const double k = taps[dx + 1] * taps[dy + 1];
              sum += k * lightmap.channels[c].texels[lightmap.offset(nx, ny)];
              weight += k;
            }
          out.channels[c].texels[out.offset(x, y)] = float(sum / weight);
        }
      }
  });
  return out;
}

}  // namespace lm::compose
