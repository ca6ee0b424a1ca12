#include "relax/multigrid.h"

#include <algorithm>

#include <tbb/parallel_for.h>

namespace lm::relax::detail {
namespace {

constexpr double kOmega = 0.8;
constexpr int kSmooth = 3;
constexpr int kCoarsestSweeps = 200;

// Σ w over the node's springs and Σ w·e_m over its neighbours.
template <class F>
void node_sums(const Lattice& L, int i, int j, F&& add) {
  const int W = L.W, H = L.H;
  if (i < W) add(L.eh_w[std::size_t(j) * std::size_t(W) + std::size_t(i)], L.node(i + 1, j));
  if (i > 0) add(L.eh_w[std::size_t(j) * std::size_t(W) + std::size_t(i - 1)], L.node(i - 1, j));
  if (j < H) add(L.ev_w[std::size_t(j) * std::size_t(W + 1) + std::size_t(i)], L.node(i, j + 1));
  if (j > 0) add(L.ev_w[std::size_t(j - 1) * std::size_t(W + 1) + std::size_t(i)], L.node(i, j - 1));
}

// visit(n, kind, sw, sx, sy) at every node n, in parallel over rows: sw is
// Σ w over its springs, (sx, sy) is Σ w·e_m over its neighbours m.
template <class F>
void for_each_node_sum(const Lattice& L, const std::vector<double>& ex, const std::vector<double>& ey, F&& visit) {
  tbb::parallel_for(0, L.H + 1, [&](int j) {
    for (int i = 0; i <= L.W; ++i) {
      const std::size_t n = L.node(i, j);
      double sw = 0, sx = 0, sy = 0;
      node_sums(L, i, j, [&](double w, std::size_t m) { sw += w, sx += w * ex[m], sy += w * ey[m]; });
      visit(n, L.kind[n], sw, sx, sy);
    }
  });
}

// Damped Jacobi sweeps on A e = r, both coordinates.
void smooth(const Lattice& L, const std::vector<double>& rx, const std::vector<double>& ry, std::vector<double>& ex,
            std::vector<double>& ey, int sweeps) {
  std::vector<double> nx(ex.size()), ny(ey.size());
  for (int s = 0; s < sweeps; ++s) {
    for_each_node_sum(L, ex, ey, [&](std::size_t n, std::uint8_t k, double sw, double sx, double sy) {
      nx[n] = (k & kHoldX) ? 0.0 : ex[n] + kOmega * ((rx[n] + sx) / sw - ex[n]);
      ny[n] = (k & kHoldY) ? 0.0 : ey[n] + kOmega * ((ry[n] + sy) / sw - ey[n]);
    });
    ex.swap(nx);
    ey.swap(ny);
  }
}

void error_residual(const Lattice& L, const std::vector<double>& rx, const std::vector<double>& ry,
                    const std::vector<double>& ex, const std::vector<double>& ey, std::vector<double>& ox,
                    std::vector<double>& oy) {
  ox.assign(L.nodes(), 0.0);
  oy.assign(L.nodes(), 0.0);
  for_each_node_sum(L, ex, ey, [&](std::size_t n, std::uint8_t k, double sw, double sx, double sy) {
    ox[n] = (k & kHoldX) ? 0.0 : rx[n] - (sw * ex[n] - sx);
    oy[n] = (k & kHoldY) ? 0.0 : ry[n] - (sw * ey[n] - sy);
  });
}

// Fine node i sits in coarse cell I at parameter t.
void locate(int i, int fine_n, int coarse_cells, int& I, double& t) {
  I = std::min(i / 2, coarse_cells - 1);
  const int a = 2 * I, b = std::min(2 * I + 2, fine_n);
  t = double(i - a) / double(b - a);
}

template <class F>
void for_each_weight(const Lattice& f, const Lattice& c, int i, int j, F&& f_of) {
  int I, J;
  double tx, ty;
  locate(i, f.W, c.W, I, tx);
  locate(j, f.H, c.H, J, ty);
  f_of(c.node(I, J), (1 - tx) * (1 - ty));
  f_of(c.node(I + 1, J), tx * (1 - ty));
  f_of(c.node(I, J + 1), (1 - tx) * ty);
  f_of(c.node(I + 1, J + 1), tx * ty);
}

// Restriction: a fine node field summed onto the coarse nodes with the
// prolongation's weights (its transpose), zero where a coarse node is held.
void restrict_to_coarse(const Lattice& L, const Lattice& C, const std::vector<double>& x, const std::vector<double>& y,
                        std::vector<double>& cx, std::vector<double>& cy) {
  cx.assign(C.nodes(), 0.0);
  cy.assign(C.nodes(), 0.0);
  for (int j = 0; j <= L.H; ++j)
    for (int i = 0; i <= L.W; ++i) {
      const std::size_t n = L.node(i, j);
      for_each_weight(L, C, i, j, [&](std::size_t m, double w) { cx[m] += w * x[n], cy[m] += w * y[n]; });
    }
  for (std::size_t m = 0; m < C.nodes(); ++m) {
    if (C.kind[m] & kHoldX) cx[m] = 0.0;
    if (C.kind[m] & kHoldY) cy[m] = 0.0;
  }
}

void vcycle(const std::vector<Lattice>& levels, std::size_t k, const std::vector<double>& rx,
            const std::vector<double>& ry, std::vector<double>& ex, std::vector<double>& ey) {
  const Lattice& L = levels[k];
  ex.assign(L.nodes(), 0.0);
  ey.assign(L.nodes(), 0.0);
  if (k + 1 == levels.size()) {
    smooth(L, rx, ry, ex, ey, kCoarsestSweeps);
    return;
  }
  smooth(L, rx, ry, ex, ey, kSmooth);
  std::vector<double> ox, oy;
  error_residual(L, rx, ry, ex, ey, ox, oy);
  const Lattice& C = levels[k + 1];
  std::vector<double> cx, cy;
  restrict_to_coarse(L, C, ox, oy, cx, cy);
  std::vector<double> fx, fy;
  vcycle(levels, k + 1, cx, cy, fx, fy);
  tbb::parallel_for(0, L.H + 1, [&](int j) {
    for (int i = 0; i <= L.W; ++i) {
      const std::size_t n = L.node(i, j);
      double px = 0, py = 0;
      for_each_weight(L, C, i, j, [&](std::size_t m, double w) { px += w * fx[m], py += w * fy[m]; });
      if (!(L.kind[n] & kHoldX)) ex[n] += px;
      if (!(L.kind[n] & kHoldY)) ey[n] += py;
    }
  });
  smooth(L, rx, ry, ex, ey, kSmooth);
}

}  // namespace

void spring_residual(const Lattice& L, std::vector<double>& rx, std::vector<double>& ry) {
  rx.assign(L.nodes(), 0.0);
  ry.assign(L.nodes(), 0.0);
  const int W = L.W, H = L.H;
  tbb::parallel_for(0, H + 1, [&](int j) {
    for (int i = 0; i <= W; ++i) {
      const std::size_t n = L.node(i, j);
      double fx = 0, fy = 0;
      if (i < W) {
        const std::size_t e = std::size_t(j) * std::size_t(W) + std::size_t(i), m = n + 1;
        fx += L.eh_w[e] * (L.x[m] - L.eh_rest[e] - L.x[n]), fy += L.eh_w[e] * (L.y[m] - L.y[n]);
      }
      if (i > 0) {
        const std::size_t e = std::size_t(j) * std::size_t(W) + std::size_t(i - 1), m = n - 1;
        fx += L.eh_w[e] * (L.x[m] + L.eh_rest[e] - L.x[n]), fy += L.eh_w[e] * (L.y[m] - L.y[n]);
      }
      if (j < H) {
        const std::size_t e = std::size_t(j) * std::size_t(W + 1) + std::size_t(i), m = n + std::size_t(W + 1);
        fx += L.ev_w[e] * (L.x[m] - L.x[n]), fy += L.ev_w[e] * (L.y[m] - L.ev_rest[e] - L.y[n]);
      }
      if (j > 0) {
        const std::size_t e = std::size_t(j - 1) * std::size_t(W + 1) + std::size_t(i), m = n - std::size_t(W + 1);
        fx += L.ev_w[e] * (L.x[m] - L.x[n]), fy += L.ev_w[e] * (L.y[m] + L.ev_rest[e] - L.y[n]);
      }
      // Boundary::Same: a border node pressed against the border is held
      // there by the clamp, so its outward force is not an error to correct.
      if (L.clamp_border) {
        if ((L.x[n] <= L.x0 && fx < 0) || (L.x[n] >= L.x1 && fx > 0)) fx = 0;
        if ((L.y[n] <= L.y0 && fy < 0) || (L.y[n] >= L.y1 && fy > 0)) fy = 0;
      }
      rx[n] = (L.kind[n] & kHoldX) ? 0.0 : fx;
      ry[n] = (L.kind[n] & kHoldY) ? 0.0 : fy;
    }
  });
}

double optimal_step(const Lattice& L, const std::vector<double>& rx, const std::vector<double>& ry,
                    const std::vector<double>& dx, const std::vector<double>& dy) {
  // The spring energy is quadratic: along d it is least at α = (r·d) / (d·A d).
  std::vector<double> row_num(std::size_t(L.H + 1)), row_den(std::size_t(L.H + 1));
  tbb::parallel_for(0, L.H + 1, [&](int j) {
    double num = 0, den = 0;
    for (int i = 0; i <= L.W; ++i) {
      const std::size_t n = L.node(i, j);
      double sw = 0, sx = 0, sy = 0;
      node_sums(L, i, j, [&](double w, std::size_t m) { sw += w, sx += w * dx[m], sy += w * dy[m]; });
      num += rx[n] * dx[n] + ry[n] * dy[n];
      den += dx[n] * (sw * dx[n] - sx) + dy[n] * (sw * dy[n] - sy);
    }
    row_num[std::size_t(j)] = num;
    row_den[std::size_t(j)] = den;
  });
  double num = 0, den = 0;
  for (std::size_t j = 0; j < row_num.size(); ++j) num += row_num[j], den += row_den[j];
  return den > 0 ? num / den : 0.0;
}

void coarse_correction(const std::vector<Lattice>& levels, std::size_t level, const std::vector<double>& rx,
                       const std::vector<double>& ry, std::vector<double>& dx, std::vector<double>& dy) {
  const Lattice& L = levels[level];
  const Lattice& C = levels[level + 1];
  std::vector<double> cx, cy;
  restrict_to_coarse(L, C, rx, ry, cx, cy);
  std::vector<double> fx, fy;
  vcycle(levels, level + 1, cx, cy, fx, fy);
  dx.assign(L.nodes(), 0.0);
  dy.assign(L.nodes(), 0.0);
  tbb::parallel_for(0, L.H + 1, [&](int j) {
    for (int i = 0; i <= L.W; ++i) {
      const std::size_t n = L.node(i, j);
      double px = 0, py = 0;
      for_each_weight(L, C, i, j, [&](std::size_t m, double w) { px += w * fx[m], py += w * fy[m]; });
      if (!(L.kind[n] & kHoldX)) dx[n] = px;
      if (!(L.kind[n] & kHoldY)) dy[n] = py;
    }
  });
}

}  // namespace lm::relax::detail
