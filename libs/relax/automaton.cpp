#include "relax/automaton.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "relax/shape.h"

namespace lm::relax::detail {
namespace {

// A cell passes when every corner turns left with a margin that survives
// rounding the nodes to the float a warp EXR stores, and its area stays in
// bounds (or at least does not move further out of them).
constexpr double kSafeMargin = 1e-3;  // smallest corner altitude, in rest cell sides

double harmonic(double a, double b) { return 2.0 * a * b / (a + b); }

// to = from (same size), by blocks in parallel: a step copies whole
// lattice-sized buffers, 33 MB each at 2048², too much for one thread.
void copy_field(const Field& from, Field& to) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, from.size(), std::size_t(1) << 16),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      std::copy(from.begin() + std::ptrdiff_t(r.begin()), from.begin() + std::ptrdiff_t(r.end()),
                                to.begin() + std::ptrdiff_t(r.begin()));
                    });
}

}  // namespace

Automaton::Automaton(Lattice& L, const StepParams& params, int tile)
    : L_(L), p_(params), tile_(tile), tw_((L.W + tile - 1) / tile), th_((L.H + tile - 1) / tile) {
  const std::size_t tiles = std::size_t(tw_) * std::size_t(th_);
  active_.assign(tiles, 1);
  processed_.assign(tiles, 1);
  touched_.assign(tiles, 1);
  tile_diff_.assign(tiles, 0.0);
  tile_move_.assign(tiles, 0.0);
  nx_ = L.x;
  ny_ = L.y;
  ne_ = L.energy;
  node_move_.assign(L.nodes(), 0.0);
  na_ = L.area;
  ns_ = L.safe;
  if (p_.dynamic) q_.assign(L.cells() * 3, 0.0);
}

bool Automaton::cell_passes(const Shape& s, std::size_t c) const {
  const double margin = kSafeMargin * std::sqrt(L_.nominal_area);
  if (!(s.corner > 0.0) || !(s.safe > margin)) return false;
  if (s.area < p_.min_area && s.area < L_.area[c]) return false;
  if (s.area > p_.max_area && s.area > L_.area[c]) return false;
  return keeps_gutter_width(s, c);
}

// Gutter cells between charts keep the width bilinear filtering needs: no
// move may squeeze such a cell across its gutter below its kept extent
// (Lattice::keep_h/v; a cell that starts narrower may only widen). The
// springs alone cannot promise this where a row's charts want more room
// than the row has.
bool Automaton::keeps_gutter_width(const Shape& s, std::size_t c) const {
  const double side = std::sqrt(L_.nominal_area);
  const bool narrow_h = s.width_h() < L_.keep_h[c] * side, narrow_v = s.width_v() < L_.keep_v[c] * side;
  if (!narrow_h && !narrow_v) return true;
  // Narrow, but a cell that starts narrower may still widen.
  const int i = int(c % std::size_t(L_.W)), j = int(c / std::size_t(L_.W));
  const Shape now = cell_shape(L_, L_.x, L_.y, i, j);
  return !(narrow_h && s.width_h() < now.width_h()) && !(narrow_v && s.width_v() < now.width_v());
}

// The second buffer's nodes moved by s·(dx, dy) from the current ones.
void Automaton::place_all(const std::vector<double>& dx, const std::vector<double>& dy, double s) {
  Lattice& L = L_;
  if (stale_) {
    copy_field(L.energy, ne_);
    stale_ = false;
  }
  for_range(L, L.H + 1, [&](int j) {
    for (int i = 0; i <= L.W; ++i) {
      const std::size_t n = L.node(i, j);
      nx_[n] = (L.kind[n] & kHoldX) ? L.x[n] : std::clamp(L.x[n] + s * dx[n], L.x0, L.x1);
      ny_[n] = (L.kind[n] & kHoldY) ? L.y[n] : std::clamp(L.y[n] + s * dy[n], L.y0, L.y1);
    }
  });
}

// The cells that fail their check with the second buffer's nodes (their
// shapes are left in the second buffer), in cell order.
std::vector<std::size_t> Automaton::failing_placed_cells() {
  Lattice& L = L_;
  std::vector<std::vector<std::size_t>> failed_rows(static_cast<std::size_t>(L.H));
  for_range(L, L.H, [&](int j) {
    for (int i = 0; i < L.W; ++i) {
      const std::size_t c = L.cell(i, j);
      const Shape sh = cell_shape(L, nx_, ny_, i, j);
      na_[c] = sh.area;
      ns_[c] = sh.safe;
      if (!cell_passes(sh, c)) failed_rows[std::size_t(j)].push_back(c);
    }
  });
  std::vector<std::size_t> failed;
  for (const auto& row : failed_rows) failed.insert(failed.end(), row.begin(), row.end());
  return failed;
}

// Every node moves by s_n·(dx, dy) with s_n the first of 1, 1/2, ...,
// 2^-kHalvings, then 0, at which all its cells pass: the nodes of a failing
// cell have their step halved and the cells around them are checked again,
// until every cell passes (at s_n = 0 the cell is as it was, and passed).
void Automaton::displace(const std::vector<double>& dx, const std::vector<double>& dy) {
  constexpr int kHalvings = 12;
  Lattice& L = L_;
  const int W = L.W, H = L.H;
  place_all(dx, dy, 1.0);
  std::vector<std::size_t> failing = failing_placed_cells();

  std::vector<std::uint8_t>& halvings = halvings_;
  halvings.assign(L.nodes(), 0);
  while (!failing.empty()) {
    std::vector<std::size_t> nodes;
    for (const std::size_t c : failing) {
      const int i = int(c % std::size_t(W)), j = int(c / std::size_t(W));
      for (const std::size_t n : {L.node(i, j), L.node(i + 1, j), L.node(i + 1, j + 1), L.node(i, j + 1)}) nodes.push_back(n);
    }
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    for (const std::size_t n : nodes) {
      if (halvings[n] > kHalvings) continue;
      ++halvings[n];
      const double s = halvings[n] > kHalvings ? 0.0 : std::ldexp(1.0, -int(halvings[n]));
      nx_[n] = (L.kind[n] & kHoldX) ? L.x[n] : std::clamp(L.x[n] + s * dx[n], L.x0, L.x1);
      ny_[n] = (L.kind[n] & kHoldY) ? L.y[n] : std::clamp(L.y[n] + s * dy[n], L.y0, L.y1);
    }
    std::vector<std::size_t> again;
    for (const std::size_t n : nodes) {
      const int i = int(n % std::size_t(W + 1)), j = int(n / std::size_t(W + 1));
      for (int cj = std::max(j - 1, 0); cj <= std::min(j, H - 1); ++cj)
        for (int ci = std::max(i - 1, 0); ci <= std::min(i, W - 1); ++ci) again.push_back(L.cell(ci, cj));
    }
    std::sort(again.begin(), again.end());
    again.erase(std::unique(again.begin(), again.end()), again.end());
    failing.clear();
    for (const std::size_t c : again) {
      const Shape sh = cell_shape(L, nx_, ny_, int(c % std::size_t(W)), int(c / std::size_t(W)));
      na_[c] = sh.area;
      ns_[c] = sh.safe;
      if (!cell_passes(sh, c)) failing.push_back(c);
    }
  }
  mark_moved_tiles();
  copy_field(nx_, L.x);
  copy_field(ny_, L.y);
  copy_field(na_, L.area);
  copy_field(ns_, L.safe);
}

// Tiles that the nodes in the second buffer moved by more than a quarter of
// the tolerance become active; the others stay as they were.
void Automaton::mark_moved_tiles() {
  const Lattice& L = L_;
  for_range(L_, active_.size(), [&](std::size_t t) {
    const int ti = int(t % std::size_t(tw_)), tj = int(t / std::size_t(tw_));
    const int i_end = ti == tw_ - 1 ? L.W + 1 : (ti + 1) * tile_, j_end = tj == th_ - 1 ? L.H + 1 : (tj + 1) * tile_;
    double move = 0.0;
    for (int j = tj * tile_; j < j_end; ++j)
      for (int i = ti * tile_; i < i_end; ++i) {
        const std::size_t n = L.node(i, j);
        move = std::max({move, std::abs(nx_[n] - L.x[n]), std::abs(ny_[n] - L.y[n])});
      }
    if (move > 0.25 * p_.tolerance) active_[t] = 1;
  });
}

bool Automaton::node_processed(int i, int j) const {
  const int ti = std::min(i / tile_, tw_ - 1), tj = std::min(j / tile_, th_ - 1);
  return processed_[std::size_t(tj) * std::size_t(tw_) + std::size_t(ti)];
}

bool Automaton::cell_processed(int i, int j) const {
  return processed_[std::size_t(j / tile_) * std::size_t(tw_) + std::size_t(i / tile_)];
}

void Automaton::grow_by_one_tile(const std::vector<std::uint8_t>& from, std::vector<std::uint8_t>& to, bool all) const {
  for (int tj = 0; tj < th_; ++tj)
    for (int ti = 0; ti < tw_; ++ti) {
      bool on = all;
      for (int dj = -1; dj <= 1 && !on; ++dj)
        for (int di = -1; di <= 1 && !on; ++di) {
          const int a = ti + di, b = tj + dj;
          if (a >= 0 && b >= 0 && a < tw_ && b < th_) on = from[std::size_t(b) * std::size_t(tw_) + std::size_t(a)];
        }
      to[std::size_t(tj) * std::size_t(tw_) + std::size_t(ti)] = on;
    }
}

StepStats Automaton::step(bool full) {
  const std::size_t tiles = processed_.size();
  std::size_t count = 0;
  // A tile steps when it or a neighbouring tile moved (energy and nodes cross
  // tile borders); shapes are recomputed one tile further out.
  grow_by_one_tile(active_, processed_, full);
  for (const std::uint8_t on : processed_) count += on;
  grow_by_one_tile(processed_, touched_, false);
  all_ = count == tiles;
  if (stale_ && !all_) {
    copy_field(L_.x, nx_), copy_field(L_.y, ny_), copy_field(L_.energy, ne_);
    copy_field(L_.area, na_), copy_field(L_.safe, ns_);
  }
  stale_ = false;
  StepStats stats;
  std::fill(tile_diff_.begin(), tile_diff_.end(), 0.0);
  std::fill(tile_move_.begin(), tile_move_.end(), 0.0);
  if (count == 0) {
    std::fill(active_.begin(), active_.end(), 0);
    return stats;
  }
  energy_pass(stats);
  node_pass(stats);
  cell_pass();
  for (std::size_t t = 0; t < tiles; ++t) {
    active_[t] = processed_[t] && (tile_diff_[t] > 0.25 * p_.epsilon || tile_move_[t] > 0.25 * p_.tolerance);
    stats.residual = std::max(stats.residual, tile_diff_[t]);
    stats.move = std::max(stats.move, tile_move_[t]);
  }
  return stats;
}

// Energy: F = k_cd · H(a_c, a_d) · (e_c/a_c − e_d/a_d) across every edge
// whose two cells are chart cells of processed tiles. F is computed the
// same way, bit for bit, from both sides, so what one cell loses its
// neighbour gains; outflow is subtracted before inflow is added, so a cell
// never goes negative.
void Automaton::energy_pass(StepStats&) {
  Lattice& L = L_;
  const int W = L.W, H = L.H;
  const std::size_t cells = L.cells();
  const int C = L.channels;
  auto exchanges = [&](int i, int j) { return L.chart[L.cell(i, j)] && (all_ || cell_processed(i, j)); };
  if (p_.dynamic) {
    for_range(L_, processed_.size(), [&](std::size_t t) {
      if (!processed_[t]) return;
      const int ti = int(t % std::size_t(tw_)), tj = int(t / std::size_t(tw_));
      for (int j = tj * tile_; j < std::min(H, (tj + 1) * tile_); ++j)
        for (int i = ti * tile_; i < std::min(W, (ti + 1) * tile_); ++i) {
          const std::size_t c = L.cell(i, j);
          if (!L.chart[c]) continue;
          const double a = L.area[c];
          double sh = 0, sv = 0;
          if (i > 0 && exchanges(i - 1, j)) sh += harmonic(a, L.area[c - 1]);
          if (i + 1 < W && exchanges(i + 1, j)) sh += harmonic(a, L.area[c + 1]);
          if (j > 0 && exchanges(i, j - 1)) sv += harmonic(a, L.area[c - std::size_t(W)]);
          if (j + 1 < H && exchanges(i, j + 1)) sv += harmonic(a, L.area[c + std::size_t(W)]);
          q_[3 * c + 0] = sh + sv > 0 ? a / (sh + sv) : 0.0;
          q_[3 * c + 1] = sh > 0 ? a / sh : 0.0;
          q_[3 * c + 2] = sv > 0 ? a / sv : 0.0;
        }
    });
  }
  for_range(L_, processed_.size(), [&](std::size_t t) {
    if (!processed_[t]) return;
    const int ti = int(t % std::size_t(tw_)), tj = int(t / std::size_t(tw_));
    double diff = 0.0;
    for (int j = tj * tile_; j < std::min(H, (tj + 1) * tile_); ++j)
      for (int i = ti * tile_; i < std::min(W, (ti + 1) * tile_); ++i) {
        const std::size_t c = L.cell(i, j);
        if (!L.chart[c]) continue;
        const double a = L.area[c];
        // Neighbours in order W, E, N, S; axis 1 = across, 2 = down.
        std::size_t nb[4];
        int axis[4], count = 0;
        if (i > 0 && exchanges(i - 1, j)) nb[count] = c - 1, axis[count++] = 1;
        if (i + 1 < W && exchanges(i + 1, j)) nb[count] = c + 1, axis[count++] = 1;
        if (j > 0 && exchanges(i, j - 1)) nb[count] = c - std::size_t(W), axis[count++] = 2;
        if (j + 1 < H && exchanges(i, j + 1)) nb[count] = c + std::size_t(W), axis[count++] = 2;
        for (int k = 0; k < C; ++k) {
          // Directional channels N, S move down the columns, E, W across the rows.
          const int own_axis = C == 1 ? 0 : (k == 0 || k == 2 ? 2 : 1);
          const double* e = &L.energy[std::size_t(k) * cells];
          const double rho = e[c] / a;
          double out = 0.0, in = 0.0;
          for (int m = 0; m < count; ++m) {
            if (own_axis && axis[m] != own_axis) continue;
            const std::size_t d = nb[m];
            const double rd = e[d] / L.area[d];
            const double coefficient =
                p_.dynamic ? kDynamicTheta * std::min(q_[3 * c + std::size_t(own_axis)], q_[3 * d + std::size_t(own_axis)])
                           : p_.transfer;
            const double flux = coefficient * harmonic(a, L.area[d]) * (rho - rd);
            if (flux > 0) out += flux; else in -= flux;
            diff = std::max(diff, std::abs(rho - rd));
          }
          ne_[std::size_t(k) * cells + c] = (e[c] - out) + in;
        }
      }
    tile_diff_[t] = diff;
  });
}

// Nodes: the target is where the four springs of the node agree,
// x* = Σ w_e x_m / Σ w_e (springs of zero rest length); the node moves ω of the way, by at most
// `limit` times the smallest altitude of the corner triangles of its cells,
// held coordinates stay, and the result is clamped into the domain.
void Automaton::node_pass(StepStats&) {
  Lattice& L = L_;
  const int W = L.W, H = L.H;
  for_range(L_, processed_.size(), [&](std::size_t t) {
    if (!processed_[t]) return;
    const int ti = int(t % std::size_t(tw_)), tj = int(t / std::size_t(tw_));
    const int i_end = ti == tw_ - 1 ? W + 1 : (ti + 1) * tile_, j_end = tj == th_ - 1 ? H + 1 : (tj + 1) * tile_;
    double move = 0.0;
    for (int j = tj * tile_; j < j_end; ++j)
      for (int i = ti * tile_; i < i_end; ++i) {
        const std::size_t n = L.node(i, j);
        const std::uint8_t kind = L.kind[n];
        node_move_[n] = 0.0;
        if (kind == kHeld) continue;
        double sw = 0, sx = 0, sy = 0, safe = INFINITY;
        if (i < W) {
          const std::size_t e = std::size_t(j) * std::size_t(W) + std::size_t(i), m = n + 1;
          sw += L.eh_w[e], sx += L.eh_w[e] * L.x[m], sy += L.eh_w[e] * L.y[m];
        }
        if (i > 0) {
          const std::size_t e = std::size_t(j) * std::size_t(W) + std::size_t(i - 1), m = n - 1;
          sw += L.eh_w[e], sx += L.eh_w[e] * L.x[m], sy += L.eh_w[e] * L.y[m];
        }
        if (j < H) {
          const std::size_t e = std::size_t(j) * std::size_t(W + 1) + std::size_t(i), m = n + std::size_t(W + 1);
          sw += L.ev_w[e], sx += L.ev_w[e] * L.x[m], sy += L.ev_w[e] * L.y[m];
        }
        if (j > 0) {
          const std::size_t e = std::size_t(j - 1) * std::size_t(W + 1) + std::size_t(i), m = n - std::size_t(W + 1);
          sw += L.ev_w[e], sx += L.ev_w[e] * L.x[m], sy += L.ev_w[e] * L.y[m];
        }
        for (int dj = -1; dj <= 0; ++dj)
          for (int di = -1; di <= 0; ++di) {
            const int ci = i + di, cj = j + dj;
            if (ci >= 0 && cj >= 0 && ci < W && cj < H) safe = std::min(safe, L.safe[L.cell(ci, cj)]);
          }
        double dx = (kind & kHoldX) ? 0.0 : p_.omega * (sx / sw - L.x[n]);
        double dy = (kind & kHoldY) ? 0.0 : p_.omega * (sy / sw - L.y[n]);
        const double length = std::sqrt(dx * dx + dy * dy), allowed = p_.limit * safe;
        if (length > allowed) {
          const double s = allowed / length;
          dx *= s, dy *= s;
        }
        const double x = std::clamp(L.x[n] + dx, L.x0, L.x1), y = std::clamp(L.y[n] + dy, L.y0, L.y1);
        nx_[n] = x;
        ny_[n] = y;
        node_move_[n] = std::sqrt((x - L.x[n]) * (x - L.x[n]) + (y - L.y[n]) * (y - L.y[n]));
        move = std::max(move, node_move_[n]);
      }
    tile_move_[t] = move;
  });
}

// Cells: recompute the shape of every cell a moved node touches, put back
// the nodes of any cell that fails its check (rarely, if ever: the move
// limit already keeps every corner turning left to first order), repeat
// until every cell passes, then commit.
void Automaton::cell_pass() {
  Lattice& L = L_;
  const int W = L.W, H = L.H;
  auto passes = [&](const Shape& s, std::size_t c) { return cell_passes(s, c); };
  std::vector<std::vector<std::size_t>>& failed = failed_;
  failed.resize(processed_.size());
  for (auto& f : failed) f.clear();
  Field& na = na_;
  Field& ns = ns_;
  for_range(L_, touched_.size(), [&](std::size_t t) {
    if (!touched_[t]) return;
    const int ti = int(t % std::size_t(tw_)), tj = int(t / std::size_t(tw_));
    for (int j = tj * tile_; j < std::min(H, (tj + 1) * tile_); ++j)
      for (int i = ti * tile_; i < std::min(W, (ti + 1) * tile_); ++i) {
        const Shape s = cell_shape(L, nx_, ny_, i, j);
        const std::size_t c = L.cell(i, j);
        na[c] = s.area;
        ns[c] = s.safe;
        if (!passes(s, c)) failed[t].push_back(c);
      }
  });
  std::vector<std::size_t> queue;
  for (const auto& f : failed) queue.insert(queue.end(), f.begin(), f.end());
  while (!queue.empty()) {
    std::vector<std::size_t> reverted;
    for (std::size_t c : queue) {
      const int i = int(c % std::size_t(W)), j = int(c / std::size_t(W));
      for (const std::size_t n : {L.node(i, j), L.node(i + 1, j), L.node(i + 1, j + 1), L.node(i, j + 1)})
        if (nx_[n] != L.x[n] || ny_[n] != L.y[n]) {
          nx_[n] = L.x[n], ny_[n] = L.y[n], node_move_[n] = 0.0;
          reverted.push_back(n);
        }
    }
    std::sort(reverted.begin(), reverted.end());
    std::vector<std::size_t> again;
    for (std::size_t n : reverted) {
      const int i = int(n % std::size_t(W + 1)), j = int(n / std::size_t(W + 1));
      for (int dj = -1; dj <= 0; ++dj)
        for (int di = -1; di <= 0; ++di) {
          const int ci = i + di, cj = j + dj;
          if (ci < 0 || cj < 0 || ci >= W || cj >= H) continue;
          const Shape s = cell_shape(L, nx_, ny_, ci, cj);
          const std::size_t c = L.cell(ci, cj);
          na[c] = s.area;
          ns[c] = s.safe;
          if (!passes(s, c)) again.push_back(c);
        }
    }
    std::sort(again.begin(), again.end());
    again.erase(std::unique(again.begin(), again.end()), again.end());
    queue = std::move(again);
  }
  // Commit: nodes and energies of processed tiles, shapes of touched ones;
  // after a full step the buffers are swapped instead.
  const std::size_t cells = L.cells();
  if (all_) {
    L.x.swap(nx_), L.y.swap(ny_), L.energy.swap(ne_), L.area.swap(na), L.safe.swap(ns);
    stale_ = true;
    for (std::size_t t = 0; t < processed_.size(); ++t) {
      const int ti = int(t % std::size_t(tw_)), tj = int(t / std::size_t(tw_));
      const int i_end = ti == tw_ - 1 ? W + 1 : (ti + 1) * tile_, j_end = tj == th_ - 1 ? H + 1 : (tj + 1) * tile_;
      double move = 0.0;
      for (int j = tj * tile_; j < j_end; ++j)
        for (int i = ti * tile_; i < i_end; ++i) move = std::max(move, node_move_[L.node(i, j)]);
      tile_move_[t] = move;
    }
    return;
  }
  for_range(L_, touched_.size(), [&](std::size_t t) {
    const int ti = int(t % std::size_t(tw_)), tj = int(t / std::size_t(tw_));
    if (processed_[t]) {
      const int i_end = ti == tw_ - 1 ? W + 1 : (ti + 1) * tile_, j_end = tj == th_ - 1 ? H + 1 : (tj + 1) * tile_;
      double move = 0.0;
      for (int j = tj * tile_; j < j_end; ++j)
        for (int i = ti * tile_; i < i_end; ++i) {
          const std::size_t n = L.node(i, j);
          L.x[n] = nx_[n];
          L.y[n] = ny_[n];
          move = std::max(move, node_move_[n]);
        }
      tile_move_[t] = move;
      for (int j = tj * tile_; j < std::min(H, (tj + 1) * tile_); ++j)
        for (int i = ti * tile_; i < std::min(W, (ti + 1) * tile_); ++i)
          for (int k = 0; k < L.channels; ++k) {
            const std::size_t c = std::size_t(k) * cells + L.cell(i, j);
            L.energy[c] = ne_[c];
          }
    }
    if (touched_[t]) {
      for (int j = tj * tile_; j < std::min(H, (tj + 1) * tile_); ++j)
        for (int i = ti * tile_; i < std::min(W, (ti + 1) * tile_); ++i) {
          const std::size_t c = L.cell(i, j);
          L.area[c] = na[c];
          L.safe[c] = ns[c];
        }
    }
  });
}

}  // namespace lm::relax::detail
