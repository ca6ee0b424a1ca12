// The shape of one cell from its four nodes (docs/relax.md §4): area,
// the smallest corner cross product and the smallest altitude of its four
// corner triangles, which bounds how far a node may move in one step.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "relax/lattice.h"

namespace lm::relax::detail {

struct Shape {
  double area = 0;    ///< texels, positive for a positively oriented cell
  double corner = 0;  ///< smallest of the four corner cross products (twice a corner triangle's area)
  double safe = 0;    ///< smallest altitude of a corner triangle, 0 if a corner is not a left turn
  double width2_h = 0; ///< squared shorter of the two edges along u (texels²)
  double width2_v = 0; ///< squared shorter of the two edges along v (texels²)
  /// The cell's width and height (texels); only gutter cells ask for them,
  /// so the square roots are not taken for every cell.
  double width_h() const { return std::sqrt(width2_h); }
  double width_v() const { return std::sqrt(width2_v); }
};

/// Nodes of cell (i, j) in order (i, j), (i+1, j), (i+1, j+1), (i, j+1):
/// counter-clockwise in (u, v) axes, so a valid cell has positive crosses.
inline Shape cell_shape(const Lattice& L, const Field& xs, const Field& ys, int i, int j) {
  const std::size_t n[4] = {L.node(i, j), L.node(i + 1, j), L.node(i + 1, j + 1), L.node(i, j + 1)};
  double px[4], py[4];
  for (int k = 0; k < 4; ++k) px[k] = xs[n[k]], py[k] = ys[n[k]];
  Shape s;
  s.area = 0.5 * ((px[2] - px[0]) * (py[3] - py[1]) - (py[2] - py[0]) * (px[3] - px[1]));
  double ex[4], ey[4], len2[4];
  for (int k = 0; k < 4; ++k) {
    ex[k] = px[(k + 1) & 3] - px[k];
    ey[k] = py[(k + 1) & 3] - py[k];
    len2[k] = ex[k] * ex[k] + ey[k] * ey[k];
  }
  const double d02 = (px[2] - px[0]) * (px[2] - px[0]) + (py[2] - py[0]) * (py[2] - py[0]);
  const double d13 = (px[3] - px[1]) * (px[3] - px[1]) + (py[3] - py[1]) * (py[3] - py[1]);
  double corner = INFINITY, alt2 = INFINITY;
  for (int k = 0; k < 4; ++k) {
    // Corner at node k+1: triangle (k, k+1, k+2), sides e_k, e_{k+1} and a diagonal.
    const int a = k, b = (k + 1) & 3;
    const double cross = ex[a] * ey[b] - ey[a] * ex[b];
    const double longest = std::max({len2[a], len2[b], (k & 1) ? d13 : d02});
    corner = std::min(corner, cross);
    alt2 = std::min(alt2, cross > 0 ? cross * cross / longest : 0.0);
  }
  s.corner = corner;
  s.safe = std::sqrt(alt2);
  s.width2_h = std::min(len2[0], len2[2]);
  s.width2_v = std::min(len2[1], len2[3]);
  return s;
}

}  // namespace lm::relax::detail
