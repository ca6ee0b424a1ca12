#include "check/uv_predicates.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace lm::check {

// The distance along the segment is convex and piecewise linear in t, so
// its minimum is at an end or where |dx(t)| = |dy(t)|.
double point_segment_linf(const Uv& p, const Uv& a, const Uv& b) {
  const Uv d = b - a;
  const Uv w = p - a;
  auto at = [&](double t) {
    const Uv r = w - t * d;
    return std::max(std::abs(r.x()), std::abs(r.y()));
  };
  double best = std::min(at(0.0), at(1.0));
  // w.x - t d.x = ±(w.y - t d.y)  =>  t = (w.x ∓ w.y) / (d.x ∓ d.y)
  for (double s : {1.0, -1.0}) {
    const double den = d.x() - s * d.y();
    if (den != 0.0) {
      const double t = (w.x() - s * w.y()) / den;
      if (t > 0.0 && t < 1.0) best = std::min(best, at(t));
    }
  }
  return best;
}

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;

Point point(const Uv& p) { return Point(p.x(), p.y()); }

int sign_of(const Point& p, const Point& q, const Point& r) {
  return static_cast<int>(CGAL::orientation(p, q, r));
}

// Does some edge line of `a` (interior on side `sa`) leave all of `b` on
// the closed far side?
bool an_edge_of_a_separates(const std::array<Point, 3>& a, int sa, const std::array<Point, 3>& b) {
  for (int e = 0; e < 3; ++e) {
    const Point& p = a[e];
    const Point& q = a[(e + 1) % 3];
    bool separates = true;
    for (const Point& r : b) {
      // A shared corner lies on the line: skip the (exact, slow) collinear case.
      if (r == p || r == q) continue;
      if (sign_of(p, q, r) == sa) {
        separates = false;
        break;
      }
    }
    if (separates) return true;
  }
  return false;
}

bool point_in_closed_triangle(const Point& p, const std::array<Point, 3>& t, int st) {
  for (int e = 0; e < 3; ++e) {
    if (sign_of(t[e], t[(e + 1) % 3], p) == -st) return false;
  }
  return true;
}

double point_triangle_linf(const Uv& p, const UvTriangle& t, const std::array<Point, 3>& tp, int st) {
  if (st != 0 && point_in_closed_triangle(point(p), tp, st)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (int e = 0; e < 3; ++e) best = std::min(best, point_segment_linf(p, t[e], t[(e + 1) % 3]));
  return best;
}

}  // namespace

int orientation(const UvTriangle& t) { return sign_of(point(t[0]), point(t[1]), point(t[2])); }

bool interiors_overlap(const UvTriangle& a, const UvTriangle& b) {
  const std::array<Point, 3> pa{point(a[0]), point(a[1]), point(a[2])};
  const std::array<Point, 3> pb{point(b[0]), point(b[1]), point(b[2])};
  const int sa = sign_of(pa[0], pa[1], pa[2]);
  const int sb = sign_of(pb[0], pb[1], pb[2]);
  if (sa == 0 || sb == 0) return false;
  return !an_edge_of_a_separates(pa, sa, pb) && !an_edge_of_a_separates(pb, sb, pa);
}

bool folds_over_shared_edge(const Uv& p, const Uv& q, const Uv& a, const Uv& b) {
  return sign_of(point(p), point(q), point(a)) == sign_of(point(p), point(q), point(b));
}

double linf_distance(const UvTriangle& a, const UvTriangle& b, double sx, double sy) {
  UvTriangle as, bs;
  for (int i = 0; i < 3; ++i) {
    as[std::size_t(i)] = Uv(a[std::size_t(i)].x() * sx, a[std::size_t(i)].y() * sy);
    bs[std::size_t(i)] = Uv(b[std::size_t(i)].x() * sx, b[std::size_t(i)].y() * sy);
  }
  const std::array<Point, 3> pa{point(as[0]), point(as[1]), point(as[2])};
  const std::array<Point, 3> pb{point(bs[0]), point(bs[1]), point(bs[2])};
  const int sa = sign_of(pa[0], pa[1], pa[2]);
  const int sb = sign_of(pb[0], pb[1], pb[2]);
  if (sa != 0 && sb != 0 && interiors_overlap(as, bs)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (const Uv& p : as) best = std::min(best, point_triangle_linf(p, bs, pb, sb));
  for (const Uv& p : bs) best = std::min(best, point_triangle_linf(p, as, pa, sa));
  return best;
}

}  // namespace lm::check
