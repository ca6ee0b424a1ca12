#include "atlas/chart_uv.h"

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

}  // namespace lm::atlas
