#include "warp/image_cover.h"

#include <algorithm>
#include <cmath>

namespace lm::warp {
namespace {

using Eigen::Vector2d;

double cross(const Vector2d& o, const Vector2d& a, const Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Sutherland–Hodgman: the part of `polygon` with coordinate `axis` on the
// `keep_below` side of `line` (inclusive), into `out`.
void clip(const std::vector<Vector2d>& polygon, int axis, double line, bool keep_below, std::vector<Vector2d>& out) {
  out.clear();
  auto inside = [&](const Vector2d& p) { return keep_below ? p[axis] <= line : p[axis] >= line; };
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vector2d& p = polygon[k];
    const Vector2d& q = polygon[(k + 1) % polygon.size()];
    if (inside(p)) out.push_back(p);
    if (inside(p) != inside(q)) {
      const double t = (line - p[axis]) / (q[axis] - p[axis]);
      Vector2d x = p + t * (q - p);
      x[axis] = line;  // exactly on the cell line
      out.push_back(x);
    }
  }
}

// The part of `polygon` between lines `line` and `line` + 1 of coordinate
// `axis`, into `out` (`scratch` holds the first cut).
void clip_to_slab(const std::vector<Vector2d>& polygon, int axis, int line, std::vector<Vector2d>& scratch,
                  std::vector<Vector2d>& out) {
  clip(polygon, axis, line, false, scratch);
  clip(scratch, axis, line + 1, true, out);
}

// Whether the segment p → q runs along a line of cell (i, j) (lattice units).
bool on_cell_line(const Vector2d& p, const Vector2d& q, int i, int j) {
  for (double line : {double(i), double(i + 1)})
    if (p.x() == line && q.x() == line) return true;
  for (double line : {double(j), double(j + 1)})
    if (p.y() == line && q.y() == line) return true;
  return false;
}

}  // namespace

namespace {

// convex_hull of `points` (which it sorts) into `hull`.
void hull_into(std::vector<Vector2d>& points, std::vector<Vector2d>& hull) {
  std::sort(points.begin(), points.end(),
            [](const Vector2d& a, const Vector2d& b) { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) {
    hull = points;
    return;
  }
  hull.resize(2 * points.size());
  std::size_t k = 0;
  for (const Vector2d& p : points) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
}

}  // namespace

std::vector<Vector2d> convex_hull(std::vector<Vector2d> points) {
  std::vector<Vector2d> hull;
  hull_into(points, hull);
  return hull;
}

void for_each_image_piece(const WarpGrid& warp, const Vector2d& a, const Vector2d& b, const Vector2d& c,
                          const std::function<void(const std::vector<Vector2d>&)>& piece) {
  const Vector2d lattice(warp.width, warp.height);
  const std::vector<Vector2d> triangle{a.cwiseProduct(lattice), b.cwiseProduct(lattice), c.cwiseProduct(lattice)};
  const Vector2d lo = triangle[0].cwiseMin(triangle[1]).cwiseMin(triangle[2]);
  const Vector2d hi = triangle[0].cwiseMax(triangle[1]).cwiseMax(triangle[2]);
  const int i0 = std::clamp(int(std::floor(lo.x())), 0, warp.width - 1), i1 = std::clamp(int(std::floor(hi.x())), 0, warp.width - 1);
  const int j0 = std::clamp(int(std::floor(lo.y())), 0, warp.height - 1), j1 = std::clamp(int(std::floor(hi.y())), 0, warp.height - 1);
  // Buffers reused from cell to cell: a triangle crosses many.
  std::vector<Vector2d> row, part, scratch, mapped, points, hull;
  for (int j = j0; j <= j1; ++j) {
    // The triangle's row of cells first, then each cell of it.
    clip_to_slab(triangle, 1, j, scratch, row);
    if (row.empty()) continue;
    for (int i = i0; i <= i1; ++i) {
      clip_to_slab(row, 0, i, scratch, part);
      if (part.empty()) continue;
      const bool rest = warp.is_at_rest(i, j);
      mapped.clear();
      for (const Vector2d& p : part) mapped.push_back(rest ? p.cwiseQuotient(lattice) : warp.in_cell(i, j, p));
      points.clear();
      for (std::size_t k = 0; k < part.size(); ++k) {
        const std::size_t next = (k + 1) % part.size();
        points.push_back(mapped[k]);
        // A quadratic arc through B(p), B(m), B(q) has its control point at 2 B(m) - (B(p) + B(q)) / 2.
        if (!rest && !on_cell_line(part[k], part[next], i, j))
          points.push_back(2 * warp.in_cell(i, j, 0.5 * (part[k] + part[next])) - 0.5 * (mapped[k] + mapped[next]));
      }
      hull_into(points, hull);
      piece(hull);
    }
  }
}

}  // namespace lm::warp
