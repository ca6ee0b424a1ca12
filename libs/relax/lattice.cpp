#include "relax/lattice.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "relax/shape.h"

namespace lm::relax::detail {
namespace {

struct CellSprings {
  double mass_h = 1, mass_v = 1;
  bool rigid_h = false, rigid_v = false;
  bool between_h = false, between_v = false;  // keeps chart texels apart across (h) / down (v)
  bool chart = false;
  double energy[4] = {0, 0, 0, 0};  // N, E, S, W
};

// The springs of a chart texel: masses 1 + G·ε across and down.
CellSprings chart_springs(const Gradient& g, const RelaxOptions& o, std::size_t c) {
  CellSprings s;
  s.chart = true;
  s.energy[0] = g.north[c];
  s.energy[1] = g.east[c];
  s.energy[2] = g.south[c];
  s.energy[3] = g.west[c];
  const double total = (s.energy[0] + s.energy[1] + s.energy[2] + s.energy[3]) / 4.0;
  const double across = o.directional ? (s.energy[1] + s.energy[3]) / 2.0 : total;
  const double down = o.directional ? (s.energy[0] + s.energy[2]) / 2.0 : total;
  s.mass_h = 1.0 + o.gain * across;
  s.mass_v = 1.0 + o.gain * down;
  return s;
}

// Gutter texel (x, y) lies in a run of at most twice the padding of
// non-chart texels along a row (`along_x`) or a column with chart texels at
// both ends: there the run's extent is what keeps the two apart (the same
// chart's two parts or two charts). Toward empty space, the atlas border or
// a chart farther away it keeps nothing apart.
bool between_charts(const Gradient& g, int padding, int x, int y, bool along_x) {
  const int n = along_x ? g.width : g.height;
  auto chart_at = [&](int k) {
    const int xx = along_x ? k : x, yy = along_x ? y : k;
    return g.chart[std::size_t(yy) * std::size_t(g.width) + std::size_t(xx)] != 0;
  };
  const int at = along_x ? x : y;
  int first = at, last = at;
  while (first > 0 && !chart_at(first - 1) && at - first < 2 * padding) --first;
  while (last < n - 1 && !chart_at(last + 1) && last - at < 2 * padding) ++last;
  return first > 0 && last < n - 1 && chart_at(first - 1) && chart_at(last + 1) && last - first < 2 * padding;
}

// Gutter cells keep their extent across the gutter: across (h) when the
// nearest chart texel within the padding lies more sideways than up or
// down, down (v) in the other case, both when it lies diagonally (a chart
// corner) or nearest texels disagree. Along the gutter a cell takes the
// springs of its nearest chart texels (their mean, when several are as
// near), so it stretches and shrinks with the chart border beside it: a
// connected gutter network neither freezes the layout nor holds a chart back.
// No chart texel within the padding: empty space.
CellSprings gutter_springs(const Gradient& g, const RelaxOptions& o, int x, int y) {
  CellSprings s;
  int nearest = std::numeric_limits<int>::max(), count = 0;
  double along_h = 0.0, along_v = 0.0;
  for (int dy = -o.padding; dy <= o.padding; ++dy) {
    const int yy = y + dy;
    if (yy < 0 || yy >= g.height) continue;
    for (int dx = -o.padding; dx <= o.padding; ++dx) {
      const int xx = x + dx;
      const std::size_t c = std::size_t(yy) * std::size_t(g.width) + std::size_t(xx);
      if (xx < 0 || xx >= g.width || !g.chart[c]) continue;
      const int distance = dx * dx + dy * dy;
      if (distance > nearest) continue;
      if (distance < nearest) s.rigid_h = s.rigid_v = false, nearest = distance, count = 0, along_h = along_v = 0.0;
      if (std::abs(dx) >= std::abs(dy)) s.rigid_h = true;
      if (std::abs(dy) >= std::abs(dx)) s.rigid_v = true;
      const CellSprings chart = chart_springs(g, o, c);
      along_h += chart.mass_h, along_v += chart.mass_v, ++count;
    }
  }
  if (count == 0) {
    s.mass_h = s.mass_v = o.empty_mass;
    return s;
  }
  s.mass_h = along_h / count;
  s.mass_v = along_v / count;
  s.between_h = between_charts(g, o.padding, x, y, true);
  s.between_v = between_charts(g, o.padding, x, y, false);
  s.rigid_h = s.rigid_h || s.between_h;
  s.rigid_v = s.rigid_v || s.between_v;
  return s;
}

CellSprings cell_springs(const Gradient& g, const RelaxOptions& o, int x, int y) {
  const std::size_t c = std::size_t(y) * std::size_t(g.width) + std::size_t(x);
  return g.chart[c] ? chart_springs(g, o, c) : gutter_springs(g, o, x, y);
}

// The per-cell fields of L's W × H cells: no energy, no chart, springs of
// compliance `spring`, none rigid.
void allocate_cells(Lattice& L, double spring) {
  const std::size_t cells = L.cells();
  L.energy.assign(cells * std::size_t(L.channels), 0.0);
  L.chart.assign(cells, 0);
  L.comp_h.assign(cells, spring);
  L.comp_v.assign(cells, spring);
  L.rigid_h.assign(cells, 0);
  L.rigid_v.assign(cells, 0);
  L.keep_h.assign(cells, 0.0f);
  L.keep_v.assign(cells, 0.0f);
}

}  // namespace

Lattice fine_lattice(const Gradient& g, const RelaxOptions& o) {
  const int ring = o.boundary == Boundary::Ring ? 1 : 0;
  Lattice L;
  L.W = g.width + 2 * ring;
  L.H = g.height + 2 * ring;
  L.channels = o.directional ? 4 : 1;
  L.x0 = -ring;
  L.y0 = -ring;
  L.x1 = g.width + ring;
  L.y1 = g.height + ring;
  L.clamp_border = o.boundary == Boundary::Same;
  const std::size_t cells = L.cells();
  allocate_cells(L, 1.0);

  Field mass_h = unwritten_texels<double>(cells), mass_v = unwritten_texels<double>(cells);
  tbb::parallel_for(0, L.H, [&](int j) {
    for (int i = 0; i < L.W; ++i) {
      // Ring cells copy the springs of the border cell beside them and stay
      // adiabatic (no chart, no energy).
      const int gx = std::clamp(i - ring, 0, g.width - 1), gy = std::clamp(j - ring, 0, g.height - 1);
      const bool in_ring = gx != i - ring || gy != j - ring;
      const CellSprings s = cell_springs(g, o, gx, gy);
      const std::size_t c = L.cell(i, j);
      mass_h[c] = s.mass_h;
      mass_v[c] = s.mass_v;
      L.rigid_h[c] = s.rigid_h;
      L.rigid_v[c] = s.rigid_v;
      L.keep_h[c] = s.between_h ? float(kKeptGutterWidth) : 0.0f;
      L.keep_v[c] = s.between_v ? float(kKeptGutterWidth) : 0.0f;
      if (in_ring || !s.chart) continue;
      L.chart[c] = 1;
      if (L.channels == 1) {
        L.energy[c] = (s.energy[0] + s.energy[1] + s.energy[2] + s.energy[3]) / 4.0;
      } else {
        for (int k = 0; k < 4; ++k) L.energy[std::size_t(k) * cells + c] = s.energy[k];
      }
    }
  });

  // Compliances are the masses normalised to a mean of one over the
  // compliant cells and bounded by the scale limits; a rigid cell starts at
  // one, and fit_gutter_springs sets it to what keeps its extent.
  auto normalise = [&](const Field& mass, const std::vector<std::uint8_t>& rigid, Field& comp) {
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t c = 0; c < cells; ++c)
      if (!rigid[c]) sum += mass[c], ++count;
    const double mean = count ? sum / double(count) : 1.0;
    for (std::size_t c = 0; c < cells; ++c)
      comp[c] = rigid[c] ? 1.0 : std::clamp(mass[c] / mean, std::sqrt(o.min_scale), std::sqrt(o.max_scale));
  };
  normalise(mass_h, L.rigid_h, L.comp_h);
  normalise(mass_v, L.rigid_v, L.comp_v);

  L.x.resize(L.nodes());
  L.y.resize(L.nodes());
  L.kind.assign(L.nodes(), kFree);
  for (int j = 0; j <= L.H; ++j) {
    for (int i = 0; i <= L.W; ++i) {
      const std::size_t n = L.node(i, j);
      L.x[n] = L.x0 + i;
      L.y[n] = L.y0 + j;
      std::uint8_t k = kFree;
      const bool left_right = i == 0 || i == L.W, top_bottom = j == 0 || j == L.H;
      if (left_right && top_bottom) {
        k = kHeld;
      } else if (!L.clamp_border) {
        if (left_right) k |= kHoldX;
        if (top_bottom) k |= kHoldY;
      }
      L.kind[n] = k;
    }
  }
  derive_edges(L);
  update_geometry(L);
  return L;
}

void derive_edges(Lattice& L) {
  const int W = L.W, H = L.H;
  L.eh_w.assign(std::size_t(W) * std::size_t(H + 1), 1.0);
  L.ev_w.assign(std::size_t(W + 1) * std::size_t(H), 1.0);
  // An edge takes the springs of the cells beside it (stiffness = 1 / mean
  // compliance); a rigid cell's spring wins, so that a gutter keeps its
  // extent on both of its edges.
  auto combine = [](int count, const std::size_t* c, const Field& comp, const std::vector<std::uint8_t>& rigid,
                    double& w) {
    double cs = 0;
    int n = 0;
    for (int pass = 0; pass < 2 && n == 0; ++pass)
      for (int k = 0; k < count; ++k)
        if (pass == 1 || rigid[c[k]]) cs += comp[c[k]], ++n;
    w = double(n) / cs;
  };
  for (int j = 0; j <= H; ++j) {
    for (int i = 0; i < W; ++i) {
      std::size_t c[2] = {0, 0};
      int count = 0;
      if (j > 0) c[count++] = L.cell(i, j - 1);
      if (j < H) c[count++] = L.cell(i, j);
      const std::size_t e = std::size_t(j) * std::size_t(W) + std::size_t(i);
      combine(count, c, L.comp_h, L.rigid_h, L.eh_w[e]);
    }
  }
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i <= W; ++i) {
      std::size_t c[2] = {0, 0};
      int count = 0;
      if (i > 0) c[count++] = L.cell(i - 1, j);
      if (i < W) c[count++] = L.cell(i, j);
      const std::size_t e = std::size_t(j) * std::size_t(W + 1) + std::size_t(i);
      combine(count, c, L.comp_v, L.rigid_v, L.ev_w[e]);
    }
  }
}

void update_geometry(Lattice& L) {
  L.area.resize(L.cells());
  L.safe.resize(L.cells());
  tbb::parallel_for(0, L.H, [&](int j) {
    for (int i = 0; i < L.W; ++i) {
      const Shape s = cell_shape(L, L.x, L.y, i, j);
      L.area[L.cell(i, j)] = s.area;
      L.safe[L.cell(i, j)] = s.safe;
    }
  });
}

Lattice coarsen(const Lattice& f) {
  Lattice c;
  c.W = (f.W + 1) / 2;
  c.H = (f.H + 1) / 2;
  c.nominal_area = 4.0 * f.nominal_area;
  c.comp_h.assign(c.cells(), 0.0);  // the children's springs are added up below
  c.comp_v.assign(c.cells(), 0.0);
  c.rigid_h.assign(c.cells(), 0);
  c.rigid_v.assign(c.cells(), 0);
  for (int J = 0; J < c.H; ++J) {
    for (int I = 0; I < c.W; ++I) {
      const std::size_t C = c.cell(I, J);
      const int i0 = 2 * I, i1 = std::min(2 * I + 2, f.W), j0 = 2 * J, j1 = std::min(2 * J + 2, f.H);
      // Across: the children of a row are springs in series (compliance
      // adds), the rows side by side share the load (compliance divided by
      // their count), so that the coarse springs store the energy of the
      // fine ones under a smooth stretch.
      for (int j = j0; j < j1; ++j)
        for (int i = i0; i < i1; ++i) {
          const std::size_t F = f.cell(i, j);
          c.comp_h[C] += f.comp_h[F] / double((j1 - j0) * (j1 - j0));
          c.comp_v[C] += f.comp_v[F] / double((i1 - i0) * (i1 - i0));
          c.rigid_h[C] |= f.rigid_h[F];
          c.rigid_v[C] |= f.rigid_v[F];
        }
    }
  }
  c.kind.resize(c.nodes());
  for (int J = 0; J <= c.H; ++J)
    for (int I = 0; I <= c.W; ++I) c.kind[c.node(I, J)] = f.kind[f.node(std::min(2 * I, f.W), std::min(2 * J, f.H))];
  derive_edges(c);
  return c;
}

void coarsen_levels(std::vector<Lattice>& levels) {
  levels.resize(1);
  while (std::min(levels.back().W, levels.back().H) > kCoarsest) levels.push_back(coarsen(levels.back()));
}

double total_energy(const Lattice& L) {
  double sum = 0.0;
  for (double e : L.energy) sum += e;
  return sum;
}

}  // namespace lm::relax::detail
