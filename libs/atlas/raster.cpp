#include "atlas/raster.h"

#include <algorithm>
#include <cmath>

namespace lm::atlas {
namespace {

// The x extent of triangle (a, b, c) within the horizontal strip y ∈ [y0, y1]; false when it misses.
bool strip_extent(const Eigen::Vector2d* v, double y0, double y1, double& lo, double& hi) {
  lo = HUGE_VAL;
  hi = -HUGE_VAL;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d& a = v[k];
    const Eigen::Vector2d& b = v[(k + 1) % 3];
    if (a.y() >= y0 && a.y() <= y1) lo = std::min(lo, a.x()), hi = std::max(hi, a.x());
    for (double y : {y0, y1})
      if ((a.y() - y) * (b.y() - y) < 0) {
        const double x = a.x() + (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y());
        lo = std::min(lo, x), hi = std::max(hi, x);
      }
  }
  return lo <= hi;
}

void merge_runs(std::vector<std::array<int, 2>>& runs) {
  if (runs.empty()) return;
  std::sort(runs.begin(), runs.end());
  size_t out = 0;
  for (size_t i = 1; i < runs.size(); ++i) {
    if (runs[i][0] <= runs[out][1] + 1)
      runs[out][1] = std::max(runs[out][1], runs[i][1]);
    else
      runs[++out] = runs[i];
  }
  runs.resize(out + 1);
}

}  // namespace

long long Footprint::texels() const {
  long long n = 0;
  for (const auto& row : rows)
    for (const auto& r : row) n += r[1] - r[0] + 1;
  return n;
}

Footprint conservative_footprint(const std::vector<std::array<int, 3>>& tri, const std::vector<Eigen::Vector2d>& p,
                                 int width, int height, double epsilon) {
  Footprint fp;
  fp.width = width;
  fp.height = height;
  fp.rows.resize(height);
  for (const auto& t : tri) {
    const Eigen::Vector2d v[3] = {p[t[0]], p[t[1]], p[t[2]]};
    const double ymin = std::min({v[0].y(), v[1].y(), v[2].y()}) - epsilon;
    const double ymax = std::max({v[0].y(), v[1].y(), v[2].y()}) + epsilon;
    const int r0 = std::max(0, int(std::floor(ymin))), r1 = std::min(height - 1, int(std::floor(ymax)));
    for (int r = r0; r <= r1; ++r) {
      double lo, hi;
      // Clamped to the triangle's own span, so a row within epsilon of it still counts.
      const double ya = std::clamp(double(r), ymin + epsilon, ymax - epsilon);
      const double yb = std::clamp(double(r + 1), ymin + epsilon, ymax - epsilon);
      if (!strip_extent(v, ya, yb, lo, hi)) continue;
      const int x0 = std::max(0, int(std::floor(lo - epsilon))), x1 = std::min(width - 1, int(std::floor(hi + epsilon)));
      if (x0 <= x1) fp.rows[r].push_back({x0, x1});
    }
  }
  for (auto& row : fp.rows) merge_runs(row);
  return fp;
}

Footprint dilate(const Footprint& fp, int radius) {
  Footprint out;
  out.width = fp.width + 2 * radius;
  out.height = fp.height + 2 * radius;
  out.rows.resize(out.height);
  for (int r = 0; r < fp.height; ++r)
    for (const auto& run : fp.rows[r])
      for (int d = 0; d <= 2 * radius; ++d) out.rows[r + d].push_back({run[0], run[1] + 2 * radius});
  for (auto& row : out.rows) merge_runs(row);
  return out;
}

void cover_texel_centres(const std::vector<std::array<int, 3>>& tri, const std::vector<Eigen::Vector2d>& p, int width,
                         int height, std::vector<char>& covered) {
  for (const auto& t : tri) {
    const Eigen::Vector2d v[3] = {p[t[0]], p[t[1]], p[t[2]]};
    const double ymin = std::min({v[0].y(), v[1].y(), v[2].y()});
    const double ymax = std::max({v[0].y(), v[1].y(), v[2].y()});
    const int r0 = std::max(0, int(std::ceil(ymin - 0.5))), r1 = std::min(height - 1, int(std::floor(ymax - 0.5)));
    for (int r = r0; r <= r1; ++r) {
      double lo, hi;
      const double y = r + 0.5;
      if (!strip_extent(v, y, y, lo, hi)) continue;
      const int x0 = std::max(0, int(std::ceil(lo - 0.5))), x1 = std::min(width - 1, int(std::floor(hi - 0.5)));
      for (int x = x0; x <= x1; ++x) covered[size_t(r) * width + x] = 1;
    }
  }
}

}  // namespace lm::atlas
