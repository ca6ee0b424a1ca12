#include "relax/frames.h"

#include <algorithm>
#include <cmath>

namespace lm::relax::detail {

Image render_lattice(const Lattice& L, double reference, int size) {
  const double span = std::max(L.x1 - L.x0, L.y1 - L.y0);
  const double s = double(size) / span;
  const int w = std::max(1, int(std::lround((L.x1 - L.x0) * s))), h = std::max(1, int(std::lround((L.y1 - L.y0) * s)));
  Image picture(w, h, {"R", "G", "B"}, 0.0f);
  auto px = [&](std::size_t n) { return (L.x[n] - L.x0) * s; };
  auto py = [&](std::size_t n) { return (L.y[n] - L.y0) * s; };
  const std::size_t cells = L.cells();
  for (int j = 0; j < L.H; ++j)
    for (int i = 0; i < L.W; ++i) {
      const std::size_t c = L.cell(i, j);
      double e = 0.0;
      for (int k = 0; k < L.channels; ++k) e += L.energy[std::size_t(k) * cells + c];
      const double density = e / L.area[c] * L.nominal_area;
      const float grey = L.chart[c] ? float(0.12 + 0.88 * std::clamp(reference > 0 ? density / reference : 0.0, 0.0, 1.0))
                                    : 0.04f;
      const std::size_t n[4] = {L.node(i, j), L.node(i + 1, j), L.node(i + 1, j + 1), L.node(i, j + 1)};
      double qx[4], qy[4];
      for (int k = 0; k < 4; ++k) qx[k] = px(n[k]), qy[k] = py(n[k]);
      const int xa = std::max(0, int(std::floor(*std::min_element(qx, qx + 4)))),
                xb = std::min(w - 1, int(std::ceil(*std::max_element(qx, qx + 4))));
      const int ya = std::max(0, int(std::floor(*std::min_element(qy, qy + 4)))),
                yb = std::min(h - 1, int(std::ceil(*std::max_element(qy, qy + 4))));
      for (int y = ya; y <= yb; ++y)
        for (int x = xa; x <= xb; ++x) {
          const double cx = x + 0.5, cy = y + 0.5;
          bool inside = true;
          for (int k = 0; k < 4 && inside; ++k) {
            const int m = (k + 1) & 3;
            inside = (qx[m] - qx[k]) * (cy - qy[k]) - (qy[m] - qy[k]) * (cx - qx[k]) >= 0;
          }
          if (!inside) continue;
          // Chart cells grey, empty and gutter cells a dark blue-grey.
          picture.at(0, x, y) = grey;
          picture.at(1, x, y) = grey;
          picture.at(2, x, y) = L.chart[c] ? grey : 0.10f;
        }
    }
  // Edges, when a rest cell spans at least four pixels.
  if (s * std::sqrt(L.nominal_area) >= 4.0) {
    auto line = [&](std::size_t a, std::size_t b) {
      const double ax = px(a), ay = py(a), bx = px(b), by = py(b);
      const int steps = int(std::ceil(2.0 * std::hypot(bx - ax, by - ay))) + 1;
      for (int k = 0; k <= steps; ++k) {
        const double t = double(k) / steps;
        const int x = int(ax + t * (bx - ax)), y = int(ay + t * (by - ay));
        if (x < 0 || y < 0 || x >= w || y >= h) continue;
        picture.at(0, x, y) = 0.2f;
        picture.at(1, x, y) = 0.45f;
        picture.at(2, x, y) = 0.8f;
      }
    };
    for (int j = 0; j <= L.H; ++j)
      for (int i = 0; i <= L.W; ++i) {
        if (i < L.W) line(L.node(i, j), L.node(i + 1, j));
        if (j < L.H) line(L.node(i, j), L.node(i, j + 1));
      }
  }
  return picture;
}

}  // namespace lm::relax::detail
