#include "warp/warp_inverse.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/LU>

namespace lm::warp {
namespace {

using Eigen::Vector2d;

double cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// The root of a t² + b t + c = 0 nearest to [0, 1] (the cell's range of t),
// computed without cancellation; the linear root when a vanishes.
double nearest_root(double a, double b, double c) {
  const double scale = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (scale == 0) return 0.5;
  if (std::abs(a) <= 1e-12 * scale) return b != 0 ? -c / b : 0.5;
  const double discriminant = std::max(b * b - 4 * a * c, 0.0);
  const double q = -0.5 * (b + std::copysign(std::sqrt(discriminant), b));
  const double r1 = q / a, r2 = q != 0 ? c / q : r1;
  auto outside = [](double t) { return std::max({-t, t - 1, 0.0}); };
  return outside(r1) <= outside(r2) ? r1 : r2;
}

// Whether p may lie in the convex quad c (counter-clockwise): on the inner
// side of every edge, up to a rounding's width, so that points on a border
// between cells are never lost.
bool may_contain(const Vector2d (&c)[4], const Vector2d& p) {
  for (int k = 0; k < 4; ++k) {
    const Vector2d e = c[(k + 1) % 4] - c[k];
    if (cross(e, p - c[k]) < -1e-9 * e.squaredNorm()) return false;
  }
  return true;
}

// How far (s, t) lies outside [0, 1]², 0 inside.
double outside_by(const Vector2d& st) {
  return std::max({-st.x(), st.x() - 1, -st.y(), st.y() - 1, 0.0});
}

}  // namespace

Vector2d inverse_bilinear(const Vector2d (&c)[4], const Vector2d& p) {
  // corners(s, t) = a + s e + t f + s t g.
  const Vector2d a = c[0], e = c[1] - c[0], f = c[3] - c[0], g = c[0] - c[1] + c[2] - c[3];
  const Vector2d h = p - a;
  // Crossing h = s (e + t g) + t f with (e + t g) leaves a quadratic in t.
  const double t0 = nearest_root(cross(f, g), cross(f, e) - cross(h, g), -cross(h, e));
  const Vector2d d = e + t0 * g;
  Vector2d st(d.squaredNorm() > 0 ? (h - t0 * f).dot(d) / d.squaredNorm() : 0.5, t0);
  for (int k = 0; k < 2; ++k) {
    const Vector2d r = a + st.x() * e + st.y() * f + st.x() * st.y() * g - p;
    Eigen::Matrix2d J;
    J.col(0) = e + st.y() * g;
    J.col(1) = f + st.x() * g;
    const double det = J.determinant();
    if (!(std::abs(det) > 0)) break;
    st -= J.inverse() * r;
  }
  return st;
}

WarpInverse::WarpInverse(const WarpGrid& warp) : warp_(warp), buckets_x_(warp.width), buckets_y_(warp.height) {
  nodes_.reserve(warp.du.size());
  for (int j = 0; j <= warp.height; ++j)
    for (int i = 0; i <= warp.width; ++i) nodes_.push_back(warp.node(i, j));
  // Each cell goes into every bucket its node box touches: a counting pass, then a filling pass.
  std::vector<Eigen::Array4i> ranges(std::size_t(warp.width) * std::size_t(warp.height));
  for (int j = 0; j < warp.height; ++j) {
    for (int i = 0; i < warp.width; ++i) {
      const Quad c = corners(i, j);
      Vector2d lo = c.corner[0], hi = lo;
      for (const Vector2d& n : c.corner) {
        lo = lo.cwiseMin(n);
        hi = hi.cwiseMax(n);
      }
      auto bucket = [](double x, int count) { return std::clamp(int(std::floor(x * count)), 0, count - 1); };
      ranges[std::size_t(j) * std::size_t(warp.width) + std::size_t(i)] =
          Eigen::Array4i(bucket(lo.x(), buckets_x_), bucket(lo.y(), buckets_y_), bucket(hi.x(), buckets_x_),
                         bucket(hi.y(), buckets_y_));
    }
  }
  offsets_.assign(std::size_t(buckets_x_) * std::size_t(buckets_y_) + 1, 0);
  for (const Eigen::Array4i& r : ranges)
    for (int y = r[1]; y <= r[3]; ++y)
      for (int x = r[0]; x <= r[2]; ++x) ++offsets_[std::size_t(y) * std::size_t(buckets_x_) + std::size_t(x) + 1];
  std::partial_sum(offsets_.begin(), offsets_.end(), offsets_.begin());
  cells_.resize(std::size_t(offsets_.back()));
  std::vector<int> next(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t cell = 0; cell < ranges.size(); ++cell) {
    const Eigen::Array4i& r = ranges[cell];
    for (int y = r[1]; y <= r[3]; ++y)
      for (int x = r[0]; x <= r[2]; ++x)
        cells_[std::size_t(next[std::size_t(y) * std::size_t(buckets_x_) + std::size_t(x)]++)] = int(cell);
  }
}

WarpInverse::Quad WarpInverse::corners(int i, int j) const {
  const std::size_t n = warp_.node_index(i, j), m = n + std::size_t(warp_.width + 1);
  return {{nodes_[n], nodes_[n + 1], nodes_[m + 1], nodes_[m]}};
}

WarpInverse::Location WarpInverse::locate(const Vector2d& warped) const {
  const int bx = std::clamp(int(std::floor(warped.x() * buckets_x_)), 0, buckets_x_ - 1);
  const int by = std::clamp(int(std::floor(warped.y() * buckets_y_)), 0, buckets_y_ - 1);
  const std::size_t b = std::size_t(by) * std::size_t(buckets_x_) + std::size_t(bx);
  // The first cell that holds the point; failing that (a point on a border,
  // lost to rounding), the one it lies least outside of, clamped into it.
  // Only cells that may hold it are inverted: the cell that does always
  // passes may_contain, unless rounding in a sliver of a cell loses it, and
  // then every cell of the bucket is tried.
  Location best;
  double best_outside = std::numeric_limits<double>::infinity();
  for (const bool only_candidates : {true, false}) {
    for (int k = offsets_[b]; k < offsets_[b + 1]; ++k) {
      const int i = cells_[std::size_t(k)] % warp_.width, j = cells_[std::size_t(k)] / warp_.width;
      const Quad c = corners(i, j);
      if (only_candidates && !may_contain(c.corner, warped)) continue;
      const Vector2d st = inverse_bilinear(c.corner, warped);
      const double outside = outside_by(st);
      if (outside < best_outside) {
        best_outside = outside;
        best = {i, j, st};
        if (outside == 0) break;
      }
    }
    if (best_outside < std::numeric_limits<double>::infinity()) break;
  }
  best.st = best.st.cwiseMax(0.0).cwiseMin(1.0);
  return best;
}

Vector2d WarpInverse::old_uv(const Location& l) const {
  return {(l.i + l.st.x()) / warp_.width, (l.j + l.st.y()) / warp_.height};
}

Vector2d WarpInverse::map(const Vector2d& warped) const {
  const Vector2d p = warped.cwiseMax(0.0).cwiseMin(1.0);
  const Location l = locate(p);
  // A cell at rest is the identity both ways, bit for bit, as WarpGrid::map is.
  return warp_.is_at_rest(l.i, l.j) ? p : old_uv(l);
}

}  // namespace lm::warp
