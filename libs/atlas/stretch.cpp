#include "atlas/stretch.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace lm::atlas {

void StretchSums::add(const ChartUV& c) {
  for (const auto& t : c.tri) {
    const Eigen::Vector3d &q1 = c.xyz[t[0]], &q2 = c.xyz[t[1]], &q3 = c.xyz[t[2]];
    const double s1 = c.uv[t[0]].x(), s2 = c.uv[t[1]].x(), s3 = c.uv[t[2]].x();
    const double t1 = c.uv[t[0]].y(), t2 = c.uv[t[1]].y(), t3 = c.uv[t[2]].y();
    const double a2 = 0.5 * ((s2 - s1) * (t3 - t1) - (s3 - s1) * (t2 - t1));
    const double a3 = 0.5 * (q2 - q1).cross(q3 - q1).norm();
    surface_area += a3;
    if (!(a2 > 0)) {
      ++degenerate;
      continue;
    }
    const Eigen::Vector3d Ss = (q1 * (t2 - t3) + q2 * (t3 - t1) + q3 * (t1 - t2)) / (2 * a2);
    const Eigen::Vector3d St = (q1 * (s3 - s2) + q2 * (s1 - s3) + q3 * (s2 - s1)) / (2 * a2);
    const double a = Ss.dot(Ss), b = Ss.dot(St), cc = St.dot(St);
    const double gamma_max = std::sqrt(0.5 * ((a + cc) + std::sqrt((a - cc) * (a - cc) + 4 * b * b)));
    l2_squared_area += 0.5 * (a + cc) * a3;
    uv_area += a2;
    max_gamma = std::max(max_gamma, gamma_max);
  }
}

void StretchSums::add(const StretchSums& o) {
  l2_squared_area += o.l2_squared_area;
  surface_area += o.surface_area;
  uv_area += o.uv_area;
  max_gamma = std::max(max_gamma, o.max_gamma);
  degenerate += o.degenerate;
}

double StretchSums::l2() const {
  if (surface_area <= 0) return 1;
  return std::sqrt(l2_squared_area / surface_area) * std::sqrt(uv_area / surface_area);
}

double StretchSums::linf() const {
  if (surface_area <= 0) return 1;
  return max_gamma * std::sqrt(uv_area / surface_area);
}

StretchSums stretch(const ChartUV& chart) {
  StretchSums s;
  s.add(chart);
  return s;
}

}  // namespace lm::atlas
