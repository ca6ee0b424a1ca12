#include "atlas/flat_triangles.h"

#include <cmath>

#include <Eigen/Geometry>

namespace lm::atlas {

std::vector<FlatTriangle> flat_triangles(const ChartUV& c) {
  std::vector<FlatTriangle> out(c.tri.size());
  for (size_t f = 0; f < c.tri.size(); ++f) {
    const Eigen::Vector3d &p0 = c.xyz[c.tri[f][0]], &p1 = c.xyz[c.tri[f][1]], &p2 = c.xyz[c.tri[f][2]];
    const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0;
    const double l1 = e1.norm();
    const Eigen::Vector3d u = e1 / l1;
    FlatTriangle& t = out[f];
    t.x = {Eigen::Vector2d(0, 0), Eigen::Vector2d(l1, 0), Eigen::Vector2d(e2.dot(u), e1.cross(e2).norm() / l1)};
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d a = t.x[k] - t.x[(k + 2) % 3], b = t.x[(k + 1) % 3] - t.x[(k + 2) % 3];
      const double cross = std::abs(a.x() * b.y() - a.y() * b.x());
      t.cot[k] = cross > 0 ? a.dot(b) / cross : 0.0;
    }
  }
  return out;
}

}  // namespace lm::atlas
