// Small UV layouts built in memory for tests and benchmarks: a rectangle of
// the atlas cut into a grid of cells, two triangles per cell, all wound
// counter-clockwise in the (u, v) plane.
#pragma once

#include "check/layout_check.h"

namespace lm::check {

struct GridLayout {
  UvMatrix UV;
  IndexMatrix F;
};

/// (nu+1)×(nv+1) vertices spanning [u0, u1] × [v0, v1], 2·nu·nv triangles;
/// triangle 2·(j·nu + i) and the next one cover cell (i, j).
inline GridLayout grid_layout(int nu, int nv, double u0, double v0, double u1, double v1) {
  GridLayout g;
  g.UV.resize((nu + 1) * (nv + 1), 2);
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i <= nu; ++i) {
      g.UV.row(j * (nu + 1) + i) << u0 + (u1 - u0) * i / nu, v0 + (v1 - v0) * j / nv;
    }
  }
  g.F.resize(2 * nu * nv, 3);
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const int a = j * (nu + 1) + i, b = a + 1, c = a + nu + 1, d = c + 1;
      g.F.row(2 * (j * nu + i)) << a, b, d;
      g.F.row(2 * (j * nu + i) + 1) << a, d, c;
    }
  }
  return g;
}

/// Appends `b` to `a` as a separate piece (its vertex indices shifted).
inline GridLayout merged(const GridLayout& a, const GridLayout& b) {
  GridLayout m;
  m.UV.resize(a.UV.rows() + b.UV.rows(), 2);
  m.UV << a.UV, b.UV;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + int(a.UV.rows())).matrix();
  return m;
}

}  // namespace lm::check
