#include "bake/rasterize.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <tbb/parallel_for.h>

#include "warp/image_cover.h"

namespace lm::bake {

using Eigen::Vector2d;

namespace {

// The separating axis test of a convex polygon against texel squares, with
// what depends only on the polygon computed once: the closed texel square
// [x, x+1]×[y, y+1] and the polygon overlap with positive area, or the
// polygon's interior crosses the square, unless the polygon's box or its
// extent along an edge's normal (a two-point polygon has one edge) leaves
// the square's.
class ConvexTexelTest {
 public:
  /// The polygon p[0 .. n) in texel units, counter-clockwise or clockwise;
  /// one or two points for a degenerate one.
  ConvexTexelTest(const Vector2d* p, std::size_t n) : lo_(p[0]), hi_(p[0]) {
    for (std::size_t k = 1; k < n; ++k) lo_ = lo_.cwiseMin(p[k]), hi_ = hi_.cwiseMax(p[k]);
    for (std::size_t i = 0; i + (n > 2 ? 0 : 1) < n; ++i) {
      const Vector2d e = p[(i + 1) % n] - p[i];
      Axis a{Vector2d(-e.y(), e.x()), std::numeric_limits<double>::infinity(), 0, 0};
      if (a.normal.squaredNorm() == 0.0) continue;
      a.hi = -a.lo;
      for (std::size_t k = 0; k < n; ++k) a.lo = std::min(a.lo, a.normal.dot(p[k])), a.hi = std::max(a.hi, a.normal.dot(p[k]));
      a.half = 0.5 * (std::abs(a.normal.x()) + std::abs(a.normal.y()));
      axes_.push_back(a);
    }
  }

  bool overlaps(int x, int y) const {
    const Vector2d lo(x, y), hi(x + 1, y + 1);
    if (hi_.x() <= lo.x() || lo_.x() >= hi.x() || hi_.y() <= lo.y() || lo_.y() >= hi.y()) return false;
    for (const Axis& a : axes_) {
      const double centre = a.normal.dot(0.5 * (lo + hi));
      if (a.hi <= centre - a.half || a.lo >= centre + a.half) return false;
    }
    return true;
  }

  /// The polygon's box.
  const Vector2d& lo() const { return lo_; }
  const Vector2d& hi() const { return hi_; }

 private:
  struct Axis {
    Vector2d normal;  ///< an edge turned by 90°
    double lo, hi;    ///< the polygon's extent along it
    double half;      ///< half a texel square's extent along it
  };
  Vector2d lo_, hi_;
  std::vector<Axis> axes_;
};

}  // namespace

bool triangle_overlaps_texel(const Vector2d& a, const Vector2d& b, const Vector2d& c, int x, int y) {
  const Vector2d v[3] = {a, b, c};
  return ConvexTexelTest(v, 3).overlaps(x, y);
}

namespace {

// The x extent and y extent of triangle (a, b, c) clipped to the slab y ∈ [y0, y0 + 1].
bool slab_extent(const Vector2d (&v)[3], double y0, double& lo, double& hi, double& height) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  double ylo = lo, yhi = -lo;
  auto add = [&](double x, double y) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    ylo = std::min(ylo, y);
    yhi = std::max(yhi, y);
  };
  for (int i = 0; i < 3; ++i) {
    const Vector2d& p = v[i];
    const Vector2d& q = v[(i + 1) % 3];
    if (p.y() >= y0 && p.y() <= y0 + 1) add(p.x(), p.y());
    for (double line : {y0, y0 + 1}) {
      if ((p.y() - line) * (q.y() - line) < 0) add(p.x() + (q.x() - p.x()) * (line - p.y()) / (q.y() - p.y()), line);
    }
  }
  height = yhi - ylo;
  return lo <= hi;
}

// Calls visit(texel) for every texel of rows [row_begin, row_end) of a
// width-texel lightmap that the triangle v (texel units) overlaps.
template <typename Visit>
void visit_overlaps(const Vector2d (&v)[3], int width, int row_begin, int row_end, Visit visit) {
  const ConvexTexelTest triangle(v, 3);
  const Vector2d lo = triangle.lo(), hi = triangle.hi();
  const int y0 = std::max(row_begin, int(std::floor(lo.y())) - 1);
  const int y1 = std::min(row_end - 1, int(std::floor(hi.y())));
  for (int y = y0; y <= y1; ++y) {
    double xlo, xhi, slab_height;
    if (!slab_extent(v, y, xlo, xhi, slab_height)) continue;
    const int x0 = std::max(0, int(std::floor(xlo)) - 1), x1 = std::min(width - 1, int(std::floor(xhi)));
    for (int x = x0; x <= x1; ++x) {
      // Columns strictly inside the slab's span overlap when the slab piece has height;
      // the ends (and flat pieces) take the exact test.
      const bool inside = slab_height > 0 && x > xlo && x + 1 < xhi;
      if (inside || triangle.overlaps(x, y)) visit(y * width + x);
    }
  }
}

// Receiver triangle t of `g` in texel units.
void texel_triangle(const Geometry& g, int t, int width, int height, Vector2d (&v)[3]) {
  const Vector2d scale(width, height);
  const Eigen::Vector3i& f = g.F[std::size_t(t)];
  for (int k = 0; k < 3; ++k) v[k] = g.UV[std::size_t(f[k])].cwiseProduct(scale);
}

constexpr int kBandRows = TexelCover::kBandRows;

// Receiver triangles by band of kBandRows texel rows whose rows they may
// touch (the rows visit_overlaps would look at), in ascending order.
std::vector<std::vector<int>> triangles_by_band(const Geometry& g, int height) {
  std::vector<std::vector<int>> bands(std::size_t((height + kBandRows - 1) / kBandRows));
  for (int t = 0; t < g.triangle_count(); ++t) {
    if (!g.receiver[std::size_t(t)]) continue;
    const Eigen::Vector3i& f = g.F[std::size_t(t)];
    const double lo = std::min({g.UV[std::size_t(f[0])].y(), g.UV[std::size_t(f[1])].y(), g.UV[std::size_t(f[2])].y()});
    const double hi = std::max({g.UV[std::size_t(f[0])].y(), g.UV[std::size_t(f[1])].y(), g.UV[std::size_t(f[2])].y()});
    const int y0 = std::max(0, int(std::floor(lo * height)) - 1), y1 = std::min(height - 1, int(std::floor(hi * height)));
    for (int b = y0 / kBandRows; b <= y1 / kBandRows && y0 <= y1; ++b) bands[std::size_t(b)].push_back(t);
  }
  return bands;
}

// The cover of the band starting at `row_begin` from its candidate
// triangles: overlaps(t, row_begin, row_end, emit) calls emit(texel) for the
// band's texels triangle t overlaps; they are gathered in visiting order
// (triangles ascending), then sorted by texel with a counting sort, which
// keeps each texel's list ascending.
template <typename Overlaps>
TexelCover::Band rasterize_band(const std::vector<int>& candidates, int width, int height, int row_begin,
                                Overlaps overlaps) {
  const int row_end = std::min(height, row_begin + kBandRows);
  const int first_texel = row_begin * width;
  std::vector<std::pair<int, int>> found;  // (texel of the band, triangle)
  for (int t : candidates) overlaps(t, row_begin, row_end, [&](int texel) { found.emplace_back(texel - first_texel, t); });
  TexelCover::Band band;
  band.offsets.assign(std::size_t((row_end - row_begin) * width) + 1, 0);
  for (const auto& [texel, tri] : found) ++band.offsets[std::size_t(texel) + 1];
  std::partial_sum(band.offsets.begin(), band.offsets.end(), band.offsets.begin());
  band.triangles.resize(found.size());
  std::vector<int> next(band.offsets.begin(), band.offsets.end() - 1);
  for (const auto& [texel, tri] : found) band.triangles[std::size_t(next[std::size_t(texel)]++)] = tri;
  return band;
}

// Whether every warp cell under the UV box of triangle t is at rest.
bool is_at_rest_under(const Geometry& g, int t, const warp::WarpGrid& warp) {
  Vector2d v[3];
  texel_triangle(g, t, warp.width, warp.height, v);
  const Vector2d lo = v[0].cwiseMin(v[1]).cwiseMin(v[2]), hi = v[0].cwiseMax(v[1]).cwiseMax(v[2]);
  for (int j = std::max(0, int(std::floor(lo.y()))); j <= std::min(warp.height - 1, int(std::floor(hi.y()))); ++j)
    for (int i = std::max(0, int(std::floor(lo.x()))); i <= std::min(warp.width - 1, int(std::floor(hi.x()))); ++i)
      if (!warp.is_at_rest(i, j)) return false;
  return true;
}

// The distinct texels among `found` ((x, y), repeated where pieces meet) as
// ascending indices y·width + x: marked within each row's span of x, so the
// cost follows the rows the texels lie in, not their box (a sliver across
// the lightmap has a large one).
std::vector<int> distinct_texels(const std::vector<Eigen::Vector2i>& found, int width) {
  std::vector<int> texels;
  if (found.empty()) return texels;
  int y0 = found[0].y(), y1 = y0;
  for (const Eigen::Vector2i& p : found) y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
  std::vector<int> x0(std::size_t(y1 - y0 + 1), std::numeric_limits<int>::max()), x1(x0.size(), -1);
  for (const Eigen::Vector2i& p : found) {
    const auto row = std::size_t(p.y() - y0);
    x0[row] = std::min(x0[row], p.x()), x1[row] = std::max(x1[row], p.x());
  }
  std::vector<std::size_t> start(x0.size() + 1, 0);  // row r's marks at [start[r], start[r + 1])
  for (std::size_t r = 0; r < x0.size(); ++r) start[r + 1] = start[r] + std::size_t(std::max(0, x1[r] - x0[r] + 1));
  std::vector<char> marked(start.back(), 0);
  for (const Eigen::Vector2i& p : found) {
    const auto row = std::size_t(p.y() - y0);
    marked[start[row] + std::size_t(p.x() - x0[row])] = 1;
  }
  for (std::size_t r = 0; r < x0.size(); ++r)
    for (std::size_t k = start[r]; k < start[r + 1]; ++k)
      if (marked[k]) texels.push_back((y0 + int(r)) * width + x0[r] + int(k - start[r]));
  return texels;
}

// The texels the warp's image of receiver triangle t overlaps, ascending:
// those its convex pieces overlap.
std::vector<int> warped_texels(const Geometry& g, int t, int width, int height, const warp::WarpGrid& warp) {
  std::vector<int> texels;
  if (is_at_rest_under(g, t, warp)) {
    Vector2d v[3];
    texel_triangle(g, t, width, height, v);
    visit_overlaps(v, width, 0, height, [&](int texel) { texels.push_back(texel); });
    return texels;
  }
  const Eigen::Vector3i& f = g.F[std::size_t(t)];
  const Vector2d scale(width, height);
  std::vector<Vector2d> piece;
  std::vector<Eigen::Vector2i> found;
  warp::for_each_image_piece(warp, g.UV[std::size_t(f[0])], g.UV[std::size_t(f[1])], g.UV[std::size_t(f[2])],
                             [&](const std::vector<Vector2d>& hull) {
                               piece.clear();
                               for (const Vector2d& v : hull) piece.push_back(v.cwiseProduct(scale));
                               const ConvexTexelTest test(piece.data(), piece.size());
                               const Vector2d lo = test.lo(), hi = test.hi();
                               for (int y = std::max(0, int(std::floor(lo.y())) - 1); y <= std::min(height - 1, int(std::floor(hi.y()))); ++y)
                                 for (int x = std::max(0, int(std::floor(lo.x())) - 1); x <= std::min(width - 1, int(std::floor(hi.x()))); ++x)
                                   if (test.overlaps(x, y)) found.emplace_back(x, y);
                             });
  return distinct_texels(found, width);
}

// Barycentrics (b1, b2) of the point of triangle t nearest to `q` in UV
// space, and the squared UV distance (0 inside).
double nearest_barycentrics(const Geometry& g, int t, const Vector2d& q, Vector2d& bary) {
  const Eigen::Vector3i& f = g.F[std::size_t(t)];
  const Vector2d v[3] = {g.UV[std::size_t(f[0])], g.UV[std::size_t(f[1])], g.UV[std::size_t(f[2])]};
  const Vector2d e1 = v[1] - v[0], e2 = v[2] - v[0], d = q - v[0];
  const double det = e1.x() * e2.y() - e1.y() * e2.x();
  if (std::abs(det) > 1e-30) {
    const double b1 = (d.x() * e2.y() - d.y() * e2.x()) / det;
    const double b2 = (e1.x() * d.y() - e1.y() * d.x()) / det;
    if (b1 >= 0 && b2 >= 0 && b1 + b2 <= 1) {
      bary = {b1, b2};
      return 0.0;
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const Vector2d e = v[j] - v[i];
    const double length2 = e.squaredNorm();
    const double s = length2 > 0 ? std::clamp((q - v[i]).dot(e) / length2, 0.0, 1.0) : 0.0;
    const double dist2 = (v[i] + s * e - q).squaredNorm();
    if (dist2 < best) {
      best = dist2;
      double w[3] = {0, 0, 0};
      w[i] = 1 - s;
      w[j] = s;
      bary = {w[1], w[2]};
    }
  }
  return best;
}

// Barycentrics (b1, b2) of triangle t moved `inset` metres from `bary` towards the centroid, at most a third of the way.
Vector2d inset_barycentrics(const Geometry& g, int t, const Vector2d& bary, double inset) {
  const Vector2d centroid(1.0 / 3, 1.0 / 3);
  const double distance = (g.point(t, centroid.x(), centroid.y()) - g.point(t, bary.x(), bary.y())).norm();
  const double s = distance > 0 ? std::min(inset / distance, 1.0 / 3) : 0.0;
  return bary + s * (centroid - bary);
}

}  // namespace

TexelCover rasterize(const Geometry& geometry, int width, int height) {
  TexelCover cover;
  cover.width = width;
  cover.height = height;
  const std::vector<std::vector<int>> candidates = triangles_by_band(geometry, height);
  cover.bands.resize(candidates.size());
  tbb::parallel_for(std::size_t(0), candidates.size(), [&](std::size_t b) {
    cover.bands[b] = rasterize_band(candidates[b], width, height, int(b) * kBandRows,
                                    [&](int t, int row_begin, int row_end, const auto& emit) {
                                      Vector2d v[3];
                                      texel_triangle(geometry, t, width, height, v);
                                      visit_overlaps(v, width, row_begin, row_end, emit);
                                    });
  });
  return cover;
}

TexelCover rasterize(const Geometry& geometry, int width, int height, const warp::WarpGrid& warp) {
  TexelCover cover;
  cover.width = width;
  cover.height = height;
  cover.inverse = std::make_shared<warp::WarpInverse>(warp);
  // Each triangle's texels first (the pieces of a triangle cross many bands), then the bands.
  std::vector<std::vector<int>> texels(std::size_t(geometry.triangle_count()));
  tbb::parallel_for(0, geometry.triangle_count(), [&](int t) {
    if (geometry.receiver[std::size_t(t)]) texels[std::size_t(t)] = warped_texels(geometry, t, width, height, warp);
  });
  std::vector<std::vector<int>> candidates(std::size_t((height + kBandRows - 1) / kBandRows));
  for (int t = 0; t < geometry.triangle_count(); ++t) {
    const std::vector<int>& own = texels[std::size_t(t)];
    if (own.empty()) continue;
    for (int b = own.front() / width / kBandRows; b <= own.back() / width / kBandRows; ++b)
      candidates[std::size_t(b)].push_back(t);
  }
  cover.bands.resize(candidates.size());
  tbb::parallel_for(std::size_t(0), candidates.size(), [&](std::size_t b) {
    cover.bands[b] = rasterize_band(candidates[b], width, height, int(b) * kBandRows,
                                    [&](int t, int row_begin, int row_end, const auto& emit) {
                                      const std::vector<int>& own = texels[std::size_t(t)];
                                      const auto first = std::lower_bound(own.begin(), own.end(), row_begin * width);
                                      const auto last = std::lower_bound(first, own.end(), row_end * width);
                                      std::for_each(first, last, emit);
                                    });
  });
  return cover;
}

SurfacePoint surface_point(const Geometry& geometry, const TexelCover& cover, int texel, const Vector2d& uv,
                           double inset) {
  SurfacePoint sp;
  double best = std::numeric_limits<double>::infinity();
  Vector2d best_bary(0, 0);
  const Vector2d atlas_uv = cover.inverse ? cover.inverse->map(uv) : uv;
  const auto [first, last] = cover.triangles_of(texel);
  for (const int* it = first; it != last; ++it) {
    const int t = *it;
    Vector2d bary;
    const double dist2 = nearest_barycentrics(geometry, t, atlas_uv, bary);
    if (dist2 < best) {
      best = dist2;
      best_bary = bary;
      sp.triangle = t;
      if (dist2 == 0.0) break;  // inside: the first containing triangle wins
    }
  }
  if (sp.triangle < 0) return sp;
  if (best > 0.0) best_bary = inset_barycentrics(geometry, sp.triangle, best_bary, inset);
  sp.p = geometry.point(sp.triangle, best_bary.x(), best_bary.y());
  sp.ng = geometry.face_normal[std::size_t(sp.triangle)];
  sp.n = geometry.normal(sp.triangle, best_bary.x(), best_bary.y());
  return sp;
}

}  // namespace lm::bake
