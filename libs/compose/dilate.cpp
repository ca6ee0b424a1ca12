#include "compose/dilate.h"

#include <cassert>
#include <cstdint>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace lm::compose {

Image dilate(Image lightmap, int texels) {
  assert(texels >= 0);
  const int w = lightmap.width, h = lightmap.height;
  const int alpha = lightmap.channel_index("A");
  if (alpha < 0) lightmap.channel("A");  // throws the "no channel" error
  Image out = std::move(lightmap);
  // filled[i]: the texel holds a value the next ring may average.
  std::vector<std::uint8_t> filled(out.texel_count());
  for (std::size_t i = 0; i < filled.size(); ++i) filled[i] = out.channels[std::size_t(alpha)].texels[i] > 0.0f;

  std::vector<std::uint8_t> next = filled;
  for (int ring = 0; ring < texels; ++ring) {
    // A ring reads only `filled` and `out` of earlier rings and writes its own texels: row-parallel, deterministic.
    tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
      for (int y = rows.begin(); y < rows.end(); ++y)
        for (int x = 0; x < w; ++x) {
          const std::size_t i = out.offset(x, y);
          if (filled[i]) continue;
          int count = 0;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int nx = x + dx, ny = y + dy;
              if ((dx || dy) && nx >= 0 && ny >= 0 && nx < w && ny < h && filled[out.offset(nx, ny)]) ++count;
            }
          if (count == 0) continue;
          next[i] = 1;
          for (std::size_t c = 0; c < out.channels.size(); ++c) {
            if (int(c) == alpha) continue;
            double sum = 0.0;
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                const int nx = x + dx, ny = y + dy;
                if ((dx || dy) && nx >= 0 && ny >= 0 && nx < w && ny < h && filled[out.offset(nx, ny)])
                  sum += out.channels[c].texels[out.offset(nx, ny)];
              }
            out.channels[c].texels[i] = float(sum / count);
          }
        }
    });
    filled = next;
  }
  return out;
}

}  // namespace lm::compose
