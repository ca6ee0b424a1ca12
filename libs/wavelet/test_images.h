// Test helper: random images and a synthetic HDR lightmap (charts lit by a
// point light, with a hard shadow, a penumbra, a firefly and gutters).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/image.h"
#include "core/random.h"

namespace lm::wavelet::test {

inline std::vector<double> random_values(int width, int height, std::uint64_t seed) {
  std::vector<double> v(std::size_t(width) * std::size_t(height));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = Rng(seed, i).uniform();
  return v;
}

/// Irradiance in lux of three charts under a 2000 cd point light 1.5 m above
/// the floor, a box shadow with a soft side, one firefly; gutter texels 0 with
/// A = 0 (the gutter colour can be set to test that it is ignored).
inline Image synthetic_lightmap(int width, int height, float gutter_value = 0.0f) {
  Image image(width, height, lightmap_channels(), 0.0f);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double u = (x + 0.5) / width, v = (y + 0.5) / height;
      const bool chart1 = u > 0.05 && u < 0.55 && v > 0.05 && v < 0.6;
      const bool chart2 = u > 0.6 && u < 0.95 && v > 0.05 && v < 0.95;
      const bool chart3 = u > 0.05 && u < 0.55 && v > 0.65 && v < 0.95;
      if (!(chart1 || chart2 || chart3)) {
        for (int c = 0; c < 3; ++c) image.at(c, x, y) = gutter_value;
        continue;
      }
      const double px = 4.0 * u - 1.5, py = 4.0 * v - 2.0, h = 1.5;
      const double d2 = px * px + py * py + h * h;
      double e = 2000.0 * h / (d2 * std::sqrt(d2));
      if (chart1 && u > 0.25 && u < 0.4 && v > 0.2) e *= std::clamp((v - 0.2) / 0.08, 0.0, 1.0) * 0.9 + 0.1;
      if (chart2 && u > 0.75) e *= 0.05;  // hard shadow
      image.at(0, x, y) = float(e);
      image.at(1, x, y) = float(0.9 * e);
      image.at(2, x, y) = float(0.7 * e + 5.0);
      image.at(3, x, y) = 1.0f;
    }
  const int fx = width * 3 / 4 - 3, fy = height / 3;
  for (int c = 0; c < 3; ++c) image.at(c, fx, fy) = 5.0e5f;
  return image;
}

}  // namespace lm::wavelet::test
