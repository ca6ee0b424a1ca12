#include "atlas/injectivity.h"

#include <algorithm>
#include <cmath>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

namespace lm::atlas {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_2;

Point point(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

// Whether triangle b lies on the outer (right, closed) side of one of a's edges.
bool separated_by_edge_of(const std::array<Point, 3>& a, const std::array<Point, 3>& b) {
  for (int k = 0; k < 3; ++k) {
    bool outside = true;
    for (int m = 0; m < 3 && outside; ++m) outside = CGAL::orientation(a[k], a[(k + 1) % 3], b[m]) != CGAL::LEFT_TURN;
    if (outside) return true;
  }
  return false;
}

}  // namespace

Border chart_border(const std::vector<std::array<int, 3>>& tri) {
  // The half-edges leaving each vertex, grouped by vertex (counting sort).
  int n = 0;
  for (const auto& t : tri) n = std::max({n, t[0] + 1, t[1] + 1, t[2] + 1});
  std::vector<int> first(size_t(n) + 1, 0), target(3 * tri.size());
  for (const auto& t : tri)
    for (int v : t) ++first[v + 1];
  for (int v = 0; v < n; ++v) first[v + 1] += first[v];
  std::vector<int> fill(first.begin(), first.end() - 1);
  for (const auto& t : tri)
    for (int k = 0; k < 3; ++k) target[fill[t[k]]++] = t[(k + 1) % 3];
  auto count = [&](int a, int b) { return std::count(target.begin() + first[a], target.begin() + first[a + 1], b); };
  Border border;
  for (const auto& t : tri)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (count(a, b) > 1) border.manifold = false;
      if (count(b, a) == 0) border.edges.push_back({a, b});
    }
  return border;
}

int flipped_triangles(const std::vector<std::array<int, 3>>& tri, const std::vector<Eigen::Vector2d>& uv) {
  int flipped = 0;
  for (const auto& t : tri)
    if (CGAL::orientation(point(uv[t[0]]), point(uv[t[1]]), point(uv[t[2]])) != CGAL::LEFT_TURN) ++flipped;
  return flipped;
}

bool is_disk(const std::vector<std::array<int, 3>>& tri, int vertex_count) {
  const Border chart = chart_border(tri);
  const auto& border = chart.edges;
  if (!chart.manifold || border.empty()) return false;
  std::vector<int> next(vertex_count, -1);
  std::vector<char> used(vertex_count, 0);
  for (const auto& t : tri)
    for (int v : t) used[v] = 1;
  for (const auto& e : border) {
    if (next[e[0]] >= 0) return false;  // two border loops meet at a vertex
    next[e[0]] = e[1];
  }
  int length = 0;
  for (int v = border[0][0];;) {
    v = next[v];
    ++length;
    if (v < 0 || length > int(border.size())) return false;
    if (v == border[0][0]) break;
  }
  if (length != int(border.size())) return false;  // more than one loop
  const long long V = std::count(used.begin(), used.end(), 1);
  const long long E = (3 * (long long)tri.size() + (long long)border.size()) / 2;
  return V - E + (long long)tri.size() == 1;
}

bool overlaps_itself(const std::vector<std::array<int, 3>>& tri, const std::vector<Eigen::Vector2d>& uv) {
  const auto border = chart_border(tri).edges;
  // Angle sums: an interior vertex wound twice has about 4π around it.
  std::vector<double> angle(uv.size(), 0);
  std::vector<char> on_border(uv.size(), 0);
  for (const auto& e : border) on_border[e[0]] = on_border[e[1]] = 1;
  for (const auto& t : tri)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d a = uv[t[(k + 1) % 3]] - uv[t[k]], b = uv[t[(k + 2) % 3]] - uv[t[k]];
      angle[t[k]] += std::atan2(std::abs(a.x() * b.y() - a.y() * b.x()), a.dot(b));
    }
  for (size_t v = 0; v < uv.size(); ++v)
    if (!on_border[v] && angle[v] > 3 * 3.14159265358979323846) return true;
  if (border.size() < 3) return false;
  // Border segments into a uniform grid, then exact tests of the pairs sharing a cell.
  Eigen::Vector2d lo = uv[border[0][0]], hi = lo;
  for (const auto& e : border) {
    lo = lo.cwiseMin(uv[e[0]]);
    hi = hi.cwiseMax(uv[e[0]]);
  }
  const int n = std::max(1, int(std::sqrt(double(border.size()))));
  const Eigen::Vector2d size = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-300));
  auto cell = [&](double x, double lo_x, double size_x) {
    return std::clamp(int((x - lo_x) / size_x * n), 0, n - 1);
  };
  std::vector<std::vector<int>> grid(size_t(n) * n);
  for (size_t i = 0; i < border.size(); ++i) {
    const Eigen::Vector2d a = uv[border[i][0]], b = uv[border[i][1]];
    const int x0 = cell(std::min(a.x(), b.x()), lo.x(), size.x()), x1 = cell(std::max(a.x(), b.x()), lo.x(), size.x());
    const int y0 = cell(std::min(a.y(), b.y()), lo.y(), size.y()), y1 = cell(std::max(a.y(), b.y()), lo.y(), size.y());
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) grid[size_t(y) * n + x].push_back(int(i));
  }
  for (const auto& bucket : grid)
    for (size_t i = 0; i < bucket.size(); ++i)
      for (size_t j = i + 1; j < bucket.size(); ++j) {
        const auto& e = border[bucket[i]];
        const auto& f = border[bucket[j]];
        const K::Segment_2 s(point(uv[e[0]]), point(uv[e[1]])), t(point(uv[f[0]]), point(uv[f[1]]));
        const bool adjacent = e[0] == f[0] || e[0] == f[1] || e[1] == f[0] || e[1] == f[1];
        if (!adjacent) {
          if (CGAL::do_intersect(s, t)) return true;
          continue;
        }
        // Adjacent border edges overlap only when they fold back onto each other.
        const int shared = (e[0] == f[0] || e[0] == f[1]) ? e[0] : e[1];
        const int a = e[0] == shared ? e[1] : e[0], b = f[0] == shared ? f[1] : f[0];
        if (a == b) return true;
        if (CGAL::orientation(point(uv[a]), point(uv[shared]), point(uv[b])) == CGAL::COLLINEAR &&
            (uv[a] - uv[shared]).dot(uv[b] - uv[shared]) > 0)
          return true;
      }
  return false;
}

std::array<int, 2> overlapping_triangles(const std::vector<std::array<int, 3>>& tri,
                                         const std::vector<Eigen::Vector2d>& uv) {
  if (tri.size() < 2) return {-1, -1};
  Eigen::Vector2d lo = uv[tri[0][0]], hi = lo;
  for (const auto& t : tri)
    for (int v : t) lo = lo.cwiseMin(uv[v]), hi = hi.cwiseMax(uv[v]);
  const int n = std::max(1, int(std::sqrt(double(tri.size()))));
  const Eigen::Vector2d size = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-300));
  auto cell = [&](double x, int axis) { return std::clamp(int((x - lo[axis]) / size[axis] * n), 0, n - 1); };
  std::vector<std::vector<int>> grid(size_t(n) * n);
  for (size_t i = 0; i < tri.size(); ++i) {
    Eigen::Vector2d a = uv[tri[i][0]], b = a;
    for (int v : tri[i]) a = a.cwiseMin(uv[v]), b = b.cwiseMax(uv[v]);
    for (int y = cell(a.y(), 1); y <= cell(b.y(), 1); ++y)
      for (int x = cell(a.x(), 0); x <= cell(b.x(), 0); ++x) grid[size_t(y) * n + x].push_back(int(i));
  }
  std::array<int, 2> first{-1, -1};
  for (const auto& bucket : grid)
    for (size_t i = 0; i < bucket.size(); ++i)
      for (size_t j = i + 1; j < bucket.size(); ++j) {
        const auto& s = tri[bucket[i]];
        const auto& t = tri[bucket[j]];
        const std::array<Point, 3> a{point(uv[s[0]]), point(uv[s[1]]), point(uv[s[2]])};
        const std::array<Point, 3> b{point(uv[t[0]]), point(uv[t[1]]), point(uv[t[2]])};
        if (separated_by_edge_of(a, b) || separated_by_edge_of(b, a)) continue;
        // The least pair, whatever the grid's order, so the message does not depend on it.
        const std::array<int, 2> pair{std::min(bucket[i], bucket[j]), std::max(bucket[i], bucket[j])};
        if (first[0] < 0 || pair < first) first = pair;
      }
  return first;
}

}  // namespace lm::atlas
