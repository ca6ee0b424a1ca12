// The check run after every relaxation: exact orientation predicates
// (CGAL's filtered exact kernel) on the very floats the warp EXR stores.
#include <cmath>
#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "core/error.h"
#include "core/float_store.h"
#include "relax/relax.h"

namespace lm::relax {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;

std::string at(int i, int j) { return "(" + std::to_string(i) + ", " + std::to_string(j) + ")"; }

}  // namespace

void validate(const RelaxResult& r, Boundary boundary, const std::string& path) {
  const int W = r.width, H = r.height;
  auto n = [&](int i, int j) { return std::size_t(j) * std::size_t(W + 1) + std::size_t(i); };
  auto fu = [&](int i, int j) { return stored_as_float(r.u[n(i, j)]); };
  auto fv = [&](int i, int j) { return stored_as_float(r.v[n(i, j)]); };
  auto fail = [&](const std::string& what) { throw Error(path, "relaxed warp fails validation: " + what); };
  for (int j = 0; j <= H; ++j)
    for (int i = 0; i <= W; ++i) {
      const double u = fu(i, j), v = fv(i, j);
      if (!(u >= 0.0 && u <= 1.0 && v >= 0.0 && v <= 1.0)) fail("node " + at(i, j) + " outside [0, 1]^2");
      const bool lr = i == 0 || i == W, tb = j == 0 || j == H;
      if (lr && tb && (u != double(i / W) || v != double(j / H))) fail("corner node " + at(i, j) + " moved");
      if (boundary != Boundary::Same) {
        if (lr && u != double(i / W)) fail("border node " + at(i, j) + " left the border");
        if (tb && v != double(j / H)) fail("border node " + at(i, j) + " left the border");
      }
    }
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const Point p[4] = {Point(fu(i, j), fv(i, j)), Point(fu(i + 1, j), fv(i + 1, j)),
                          Point(fu(i + 1, j + 1), fv(i + 1, j + 1)), Point(fu(i, j + 1), fv(i, j + 1))};
      for (int k = 0; k < 4; ++k)
        if (CGAL::orientation(p[k], p[(k + 1) & 3], p[(k + 2) & 3]) != CGAL::LEFT_TURN)
          fail("cell " + at(i, j) + " is not strictly convex and positively oriented");
      const std::size_t c = std::size_t(j) * std::size_t(W) + std::size_t(i);
      auto length = [&](int a, int b) {
        return std::hypot((p[b].x() - p[a].x()) * W, (p[b].y() - p[a].y()) * H);
      };
      if (std::min(length(0, 1), length(3, 2)) < r.gutter_h[c]) fail("gutter cell " + at(i, j) + " lost its width");
      if (std::min(length(0, 3), length(1, 2)) < r.gutter_v[c]) fail("gutter cell " + at(i, j) + " lost its height");
    }
}

}  // namespace lm::relax
