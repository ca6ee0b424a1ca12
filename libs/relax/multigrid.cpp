#include "relax/multigrid.h"

#include <algorithm>

#include <tbb/parallel_for.h>

namespace lm::relax::detail {
namespace {

constexpr double kOmega = 0.8;
// Lattices with fewer nodes than this are swept on one thread: a V-cycle
// makes hundreds of sweeps of its coarsest lattices, too small to share.
constexpr std::size_t kParallelNodes = 16384;

// f(j) for every node row j; rows are independent, so the order is free.
template <class F>
void for_rows(const Lattice& L, F&& f) {
  if (L.nodes() < kParallelNodes) {
    for (int j = 0; j <= L.H; ++j) f(j);
    return;
  }
  tbb::parallel_for(0, L.H + 1, f);
}
constexpr int kSmooth = 2;
constexpr int kCoarsestSweeps = 200;
// The held solve stops when its residual has fallen by this factor.
constexpr double kHeldTolerance = 1e-3;

// Σ w over the node's springs and Σ w·e_m over its neighbours.
template <class F>
void node_sums(const Lattice& L, int i, int j, F&& add) {
  const int W = L.W, H = L.H;
  if (i < W) add(L.eh_w[std::size_t(j) * std::size_t(W) + std::size_t(i)], L.node(i + 1, j));
  if (i > 0) add(L.eh_w[std::size_t(j) * std::size_t(W) + std::size_t(i - 1)], L.node(i - 1, j));
  if (j < H) add(L.ev_w[std::size_t(j) * std::size_t(W + 1) + std::size_t(i)], L.node(i, j + 1));
  if (j > 0) add(L.ev_w[std::size_t(j - 1) * std::size_t(W + 1) + std::size_t(i)], L.node(i, j - 1));
}

// visit(n, sw, sx, sy) at every node n, rows in parallel (for_rows): sw is
// Σ w over its springs, (sx, sy) is Σ w·e_m over its neighbours m.
template <class F>
void for_each_node_sum(const Lattice& L, const std::vector<double>& ex, const std::vector<double>& ey, F&& visit) {
  for_rows(L, [&](int j) {
    for (int i = 0; i <= L.W; ++i) {
      const std::size_t n = L.node(i, j);
      double sw = 0, sx = 0, sy = 0;
      node_sums(L, i, j, [&](double w, std::size_t m) { sw += w, sx += w * ex[m], sy += w * ey[m]; });
      visit(n, sw, sx, sy);
    }
  });
}

// Damped Jacobi sweeps on A e = r, both coordinates, with the coordinates
// `hold` marks kept at 0; `t` is scratch of the same size.
void smooth(const Lattice& L, const std::uint8_t* hold, const std::vector<double>& rx, const std::vector<double>& ry,
            std::vector<double>& ex, std::vector<double>& ey, std::vector<double>& tx, std::vector<double>& ty,
            int sweeps) {
  for (int s = 0; s < sweeps; ++s) {
    for_each_node_sum(L, ex, ey, [&](std::size_t n, double sw, double sx, double sy) {
      tx[n] = (hold[n] & kHoldX) ? 0.0 : ex[n] + kOmega * ((rx[n] + sx) / sw - ex[n]);
      ty[n] = (hold[n] & kHoldY) ? 0.0 : ey[n] + kOmega * ((ry[n] + sy) / sw - ey[n]);
    });
    ex.swap(tx);
    ey.swap(ty);
  }
}

// o = A e on the coordinates `hold` leaves free (0 on the others).
void apply_springs(const Lattice& L, const std::uint8_t* hold, const std::vector<double>& ex,
                   const std::vector<double>& ey, std::vector<double>& ox, std::vector<double>& oy) {
  for_each_node_sum(L, ex, ey, [&](std::size_t n, double sw, double sx, double sy) {
    ox[n] = (hold[n] & kHoldX) ? 0.0 : sw * ex[n] - sx;
    oy[n] = (hold[n] & kHoldY) ? 0.0 : sw * ey[n] - sy;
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
  std::fill(cx.begin(), cx.end(), 0.0);
  std::fill(cy.begin(), cy.end(), 0.0);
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

}  // namespace

void spring_residual(const Lattice& L, std::vector<double>& rx, std::vector<double>& ry) {
  rx.assign(L.nodes(), 0.0);
  ry.assign(L.nodes(), 0.0);
  const int W = L.W, H = L.H;
  for_rows(L, [&](int j) {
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

HeldSolver::HeldSolver(const std::vector<Lattice>& levels, std::size_t level)
    : levels_(levels), level_(level), hold_(levels[level].nodes()) {
  for (std::size_t k = level; k < levels.size(); ++k) {
    Buffers b;
    for (std::vector<double>* v : {&b.rx, &b.ry, &b.ex, &b.ey, &b.tx, &b.ty, &b.ox, &b.oy}) v->assign(levels[k].nodes(), 0.0);
    buffers_.push_back(std::move(b));
  }
  for (std::vector<double>* v : {&px_, &py_, &qx_, &qy_}) v->assign(levels[level].nodes(), 0.0);
  rows_.resize(std::size_t(levels[level].H + 1));
}

// buffers_[k].e = M buffers_[k].r: a V-cycle from levels_[k] down, whose
// sweeps keep the held coordinates at 0 (symmetric: as many sweeps after
// the coarser levels as before, so that M can precondition conjugate gradients).
void HeldSolver::vcycle(std::size_t k) {
  const Lattice& L = levels_[k];
  Buffers& b = buffers_[k - level_];
  const std::uint8_t* hold = k == level_ ? hold_.data() : L.kind.data();
  std::fill(b.ex.begin(), b.ex.end(), 0.0);
  std::fill(b.ey.begin(), b.ey.end(), 0.0);
  if (k + 1 == levels_.size()) {
    smooth(L, hold, b.rx, b.ry, b.ex, b.ey, b.tx, b.ty, kCoarsestSweeps);
    return;
  }
  smooth(L, hold, b.rx, b.ry, b.ex, b.ey, b.tx, b.ty, kSmooth);
  apply_springs(L, hold, b.ex, b.ey, b.ox, b.oy);
  for_rows(L, [&](int j) {
    for (int i = 0; i <= L.W; ++i) {
      const std::size_t n = L.node(i, j);
      b.ox[n] = b.rx[n] - b.ox[n], b.oy[n] = b.ry[n] - b.oy[n];
    }
  });
  const Lattice& C = levels_[k + 1];
  Buffers& cb = buffers_[k + 1 - level_];
  restrict_to_coarse(L, C, b.ox, b.oy, cb.rx, cb.ry);
  vcycle(k + 1);
  for_rows(L, [&](int j) {
    for (int i = 0; i <= L.W; ++i) {
      const std::size_t n = L.node(i, j);
      double px = 0, py = 0;
      for_each_weight(L, C, i, j, [&](std::size_t m, double w) { px += w * cb.ex[m], py += w * cb.ey[m]; });
      if (!(hold[n] & kHoldX)) b.ex[n] += px;
      if (!(hold[n] & kHoldY)) b.ey[n] += py;
    }
  });
  smooth(L, hold, b.rx, b.ry, b.ex, b.ey, b.tx, b.ty, kSmooth);
}

// Σ a·b over both coordinates, summed per row and then in row order, so
// that the result does not depend on the thread count.
double HeldSolver::dot(const std::vector<double>& ax, const std::vector<double>& ay, const std::vector<double>& bx,
                       const std::vector<double>& by) {
  const Lattice& L = levels_[level_];
  for_rows(L, [&](int j) {
    double sum = 0;
    for (int i = 0; i <= L.W; ++i) {
      const std::size_t n = L.node(i, j);
      sum += ax[n] * bx[n] + ay[n] * by[n];
    }
    rows_[std::size_t(j)] = sum;
  });
  double sum = 0;
  for (const double r : rows_) sum += r;
  return sum;
}

void HeldSolver::solve(const std::vector<std::uint8_t>& held, int iterations, std::vector<double>& dx,
                       std::vector<double>& dy) {
  const Lattice& L = levels_[level_];
  for (std::size_t n = 0; n < hold_.size(); ++n) hold_[n] = std::uint8_t(L.kind[n] | (held[n] ? kHeld : 0));
  // Conjugate gradients on A d = r over the free coordinates, from d = 0;
  // the residual lives in the top level's r buffer, the V-cycle's input.
  Buffers& top = buffers_.front();
  std::vector<double>&rx = top.rx, &ry = top.ry;
  spring_residual(L, rx, ry);
  for (std::size_t n = 0; n < hold_.size(); ++n) {
    if (hold_[n] & kHoldX) rx[n] = 0.0;
    if (hold_[n] & kHoldY) ry[n] = 0.0;
  }
  dx.assign(L.nodes(), 0.0);
  dy.assign(L.nodes(), 0.0);
  const double r0 = dot(rx, ry, rx, ry);
  vcycle(level_);
  px_ = top.ex, py_ = top.ey;
  double rz = dot(rx, ry, top.ex, top.ey);
  for (int it = 0; it < iterations && rz > 0; ++it) {
    apply_springs(L, hold_.data(), px_, py_, qx_, qy_);
    const double pq = dot(px_, py_, qx_, qy_);
    if (!(pq > 0)) break;
    const double alpha = rz / pq;
    for_rows(L, [&](int j) {
      for (int i = 0; i <= L.W; ++i) {
        const std::size_t n = L.node(i, j);
        dx[n] += alpha * px_[n], dy[n] += alpha * py_[n];
        rx[n] -= alpha * qx_[n], ry[n] -= alpha * qy_[n];
      }
    });
    if (it + 1 == iterations || dot(rx, ry, rx, ry) < kHeldTolerance * kHeldTolerance * r0) break;
    vcycle(level_);
    const double rz_next = dot(rx, ry, top.ex, top.ey);
    const double beta = rz_next / rz;
    rz = rz_next;
    for_rows(L, [&](int j) {
      for (int i = 0; i <= L.W; ++i) {
        const std::size_t n = L.node(i, j);
        px_[n] = top.ex[n] + beta * px_[n], py_[n] = top.ey[n] + beta * py_[n];
      }
    });
  }
}

}  // namespace lm::relax::detail
