// Synthetic gradients for tests and benchmarks: the directional transition
// energy of a made-up lightmap with hard and soft shadow edges, computed the
// way `wavelet` measures it (relative difference to each edge neighbour),
// until a real bake is available.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/random.h"
#include "relax/relax.h"

namespace lm::relax::synthetic {

/// A w × h gradient, all chart, of zero energy.
inline Gradient all_chart(int w, int h) {
  Gradient g;
  g.width = w;
  g.height = h;
  const std::size_t n = std::size_t(w) * std::size_t(h);
  g.north.assign(n, 0.0f), g.east.assign(n, 0.0f), g.south.assign(n, 0.0f), g.west.assign(n, 0.0f);
  g.chart.assign(n, 1);
  return g;
}

/// A gradient whose energies are `f(x, y)` in every channel, all chart.
inline Gradient uniform_channels(int w, int h, const std::function<double(int, int)>& f) {
  Gradient g = all_chart(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t c = std::size_t(y) * std::size_t(w) + std::size_t(x);
      g.north[c] = g.east[c] = g.south[c] = g.west[c] = float(f(x, y));
    }
  return g;
}

/// Irradiance of a test lightmap at texel centre (x, y) of a w×h map: a lit
/// floor (1) with the shadow (0.15) of a tilted bar (hard edges), of a disc
/// (soft penumbra) and of a grille of thin posts.
inline double shadow_lightmap(int w, int h, int x, int y) {
  const double u = (x + 0.5) / w, v = (y + 0.5) / h;
  double light = 1.0;
  // Tilted bar: hard edges.
  const double d = std::abs((u - 0.3) * 0.8 + (v - 0.35) * 0.6);
  if (d < 0.06 && u < 0.7) light = 0.15;
  // Disc: penumbra 0.03 wide.
  const double r = std::hypot(u - 0.7, v - 0.7);
  light = std::min(light, 0.15 + 0.85 * std::clamp((r - 0.12) / 0.03, 0.0, 1.0));
  // Posts.
  if (v > 0.8 && v < 0.95 && std::fmod(u * 10.0, 1.0) < 0.25 && u < 0.5) light = 0.15;
  return light;
}

/// The directional energy of shadow_lightmap: channel N (E, S, W) is the
/// relative difference to the north (east, south, west) neighbour,
/// |a − b| / (a + b), doubled and clamped to [0, 1]. With `charts`, the
/// map is split into four charts separated by 2-texel gutters and a band of
/// empty space on the right.
inline Gradient shadow_edges(int w, int h, bool charts = false) {
  Gradient g = all_chart(w, h);
  auto covered = [&](int x, int y) {
    if (!charts) return true;
    const int gx = w / 2, gy = h / 2;
    if (x >= w - std::max(2, w / 8)) return false;       // empty space
    if (std::abs(x - gx) <= 1 || std::abs(y - gy) <= 1) return false;  // gutters
    return true;
  };
  auto lm = [&](int x, int y) { return shadow_lightmap(w, h, std::clamp(x, 0, w - 1), std::clamp(y, 0, h - 1)); };
  auto rel = [&](int x, int y, int xx, int yy) {
    if (xx < 0 || yy < 0 || xx >= w || yy >= h || !covered(xx, yy)) return 0.0;
    const double a = lm(x, y), b = lm(xx, yy);
    return std::clamp(2.0 * std::abs(a - b) / (a + b), 0.0, 1.0);
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t c = std::size_t(y) * std::size_t(w) + std::size_t(x);
      g.chart[c] = covered(x, y);
      if (!g.chart[c]) continue;  // gutter: no energy
      g.north[c] = float(rel(x, y, x, y - 1));
      g.east[c] = float(rel(x, y, x + 1, y));
      g.south[c] = float(rel(x, y, x, y + 1));
      g.west[c] = float(rel(x, y, x - 1, y));
    }
  return g;
}

/// White noise energies in [0, 1], keyed on the texel.
inline Gradient white_noise(int w, int h, std::uint64_t seed) {
  return uniform_channels(w, h, [&](int x, int y) {
    Rng rng(seed, std::uint64_t(y) * std::uint64_t(w) + std::uint64_t(x));
    return rng.uniform();
  });
}

}  // namespace lm::relax::synthetic
