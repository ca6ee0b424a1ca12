#include "evaluate/closest_point.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lm::evaluate {

Vector2d closest_barycentrics(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {0, 0};
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return {d1 / (d1 - d3), 0};
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return {0, d2 / (d2 - d6)};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {1 - w, w};
  }
  const double denom = 1.0 / (va + vb + vc);
  return {vb * denom, vc * denom};
}

ClosestPointGrid::ClosestPointGrid(const Surface& surface) : surface_(surface) {
  const int count = surface.triangle_count();
  if (count == 0) return;
  Vector3d upper = surface.P[std::size_t(surface.F[0][0])];
  lower_ = upper;
  double total_area = 0;
  for (int t = 0; t < count; ++t) {
    for (int k = 0; k < 3; ++k) {
      lower_ = lower_.cwiseMin(surface.P[std::size_t(surface.F[std::size_t(t)][k])]);
      upper = upper.cwiseMax(surface.P[std::size_t(surface.F[std::size_t(t)][k])]);
    }
    total_area += surface.area[std::size_t(t)];
  }
  const Vector3d extent = upper - lower_;
  tolerance_ = 1e-6 * extent.norm();
  // About one triangle per cell on a surface: the cell edge is the mean triangle's size.
  // A volume full of small triangles would ask for too many cells: coarsen until
  // there are at most a few per triangle.
  double edge = std::max(std::sqrt(total_area / count), 1e-9 * std::max(extent.maxCoeff(), 1e-30));
  const double max_cells = 4.0 * count + 64.0;
  auto cells_along = [&](int a) { return std::clamp(std::ceil(extent[a] / edge), 1.0, 1024.0); };
  while (cells_along(0) * cells_along(1) * cells_along(2) > max_cells) edge *= 1.25;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = int(cells_along(a));
    cell_[a] = extent[a] > 0 ? extent[a] / dims_[a] : 1.0;
  }
  auto clamp_cell = [&](double x, int a) {
    return std::clamp(int(std::floor((x - lower_[a]) / cell_[a])), 0, dims_[a] - 1);
  };
  const std::size_t cell_count = std::size_t(dims_[0]) * std::size_t(dims_[1]) * std::size_t(dims_[2]);
  std::vector<std::vector<int>> buckets(cell_count);
  for (int t = 0; t < count; ++t) {
    Vector3d lo = surface.P[std::size_t(surface.F[std::size_t(t)][0])], hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = lo.cwiseMin(surface.P[std::size_t(surface.F[std::size_t(t)][k])]);
      hi = hi.cwiseMax(surface.P[std::size_t(surface.F[std::size_t(t)][k])]);
    }
    for (int z = clamp_cell(lo.z(), 2); z <= clamp_cell(hi.z(), 2); ++z)
      for (int y = clamp_cell(lo.y(), 1); y <= clamp_cell(hi.y(), 1); ++y)
        for (int x = clamp_cell(lo.x(), 0); x <= clamp_cell(hi.x(), 0); ++x)
          buckets[std::size_t(cell_index(x, y, z))].push_back(t);
  }
  start_.assign(buckets.size() + 1, 0);
  for (std::size_t c = 0; c < buckets.size(); ++c) start_[c + 1] = start_[c] + int(buckets[c].size());
  items_.reserve(std::size_t(start_.back()));
  for (const std::vector<int>& bucket : buckets) items_.insert(items_.end(), bucket.begin(), bucket.end());
}

ClosestHit ClosestPointGrid::find(const Vector3d& p, const Vector3d& normal) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  ClosestHit best, facing;
  best.distance = facing.distance = kInf;
  if (surface_.triangle_count() == 0) return best;
  int centre[3];
  for (int a = 0; a < 3; ++a) {
    centre[a] = std::clamp(int(std::floor((p[a] - lower_[a]) / cell_[a])), 0, dims_[a] - 1);
  }
  const int max_shell = std::max({dims_[0], dims_[1], dims_[2]});
  for (int s = 0; s <= max_shell; ++s) {
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) lo[a] = centre[a] - s, hi[a] = centre[a] + s;
    for (int z = std::max(lo[2], 0); z <= std::min(hi[2], dims_[2] - 1); ++z) {
      for (int y = std::max(lo[1], 0); y <= std::min(hi[1], dims_[1] - 1); ++y) {
        for (int x = std::max(lo[0], 0); x <= std::min(hi[0], dims_[0] - 1); ++x) {
          const bool on_shell = x == lo[0] || x == hi[0] || y == lo[1] || y == hi[1] || z == lo[2] || z == hi[2];
          if (!on_shell) continue;
          const int c = cell_index(x, y, z);
          for (int i = start_[std::size_t(c)]; i < start_[std::size_t(c) + 1]; ++i) {
            const int t = items_[std::size_t(i)];
            const Eigen::Vector3i& f = surface_.F[std::size_t(t)];
            const Vector3d& a = surface_.P[std::size_t(f[0])];
            const Vector3d& b = surface_.P[std::size_t(f[1])];
            const Vector3d& cc = surface_.P[std::size_t(f[2])];
            const Vector2d bc = closest_barycentrics(p, a, b, cc);
            const double d = (p - ((1 - bc.x() - bc.y()) * a + bc.x() * b + bc.y() * cc)).norm();
            const ClosestHit hit{t, bc.x(), bc.y(), d};
            // Ties go to the lower triangle index, so the answer never depends on visiting order.
            auto better = [](const ClosestHit& h, const ClosestHit& than) {
              return h.distance < than.distance || (h.distance == than.distance && h.triangle < than.triangle);
            };
            if (better(hit, best)) best = hit;
            if (surface_.face_normal[std::size_t(t)].dot(normal) > 0 && better(hit, facing)) facing = hit;
          }
        }
      }
    }
    // Anything outside the visited block lies at least this far from p.
    double bound = kInf;
    for (int a = 0; a < 3; ++a) {
      if (lo[a] > 0) bound = std::min(bound, p[a] - (lower_[a] + lo[a] * cell_[a]));
      if (hi[a] < dims_[a] - 1) bound = std::min(bound, lower_[a] + (hi[a] + 1) * cell_[a] - p[a]);
    }
    if (bound > best.distance + tolerance_) break;
  }
  return facing.distance <= best.distance + tolerance_ ? facing : best;
}

}  // namespace lm::evaluate
