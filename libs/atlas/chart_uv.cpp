#include "atlas/chart_uv.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>
#include <Eigen/Geometry>

namespace lm::atlas {

double ChartUV::surface_area() const {
  double a = 0;
  for (const auto& t : tri) a += 0.5 * (xyz[t[1]] - xyz[t[0]]).cross(xyz[t[2]] - xyz[t[0]]).norm();
  return a;
}

double ChartUV::uv_area() const {
  double a = 0;
  for (const auto& t : tri) {
    const Eigen::Vector2d e1 = uv[t[1]] - uv[t[0]], e2 = uv[t[2]] - uv[t[0]];
    a += 0.5 * (e1.x() * e2.y() - e1.y() * e2.x());
  }
  return a;
}

std::vector<Eigen::Vector2d> uv_hull(const ChartUV& c) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_2> points, hull;
  for (const auto& p : c.uv) points.emplace_back(p.x(), p.y());
  CGAL::convex_hull_2(points.begin(), points.end(), std::back_inserter(hull));
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : hull) out.emplace_back(p.x(), p.y());
  return out;
}

double uv_hull_area(const ChartUV& c) {
  const std::vector<Eigen::Vector2d> hull = uv_hull(c);
  double a = 0;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& p = hull[i];
    const Eigen::Vector2d& q = hull[(i + 1) % hull.size()];
    a += 0.5 * (p.x() * q.y() - p.y() * q.x());
  }
  return a;
}

}  // namespace lm::atlas
