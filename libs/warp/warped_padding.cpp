#include "warp/warped_padding.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <tbb/parallel_for.h>

#include "check/charts.h"
#include "check/uv_predicates.h"
#include "core/error.h"

namespace lm::warp {
namespace {

using Eigen::Vector2d;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;

}  // namespace

// A border edge's piece within one warp cell: its ends and middle in lattice
// units, its own straight segment (as a triangle of three collinear points)
// in final lightmap texels, and where it came from.
struct WarpedPaddingCheck::Piece {
  std::array<Vector2d, 3> lattice;  ///< start, middle, end
  std::array<Vector2d, 3> before;
  check::TriangleRef triangle;
  int chart = 0;  ///< unique across meshes
  int cell_i = 0, cell_j = 0;
};

namespace {

using Piece = WarpedPaddingCheck::Piece;

// Edges of the chart borders of one mesh: an edge not shared by exactly two
// triangles of its chart. Returned as (triangle, corner) pairs: the edge
// from corner k to corner k+1.
std::vector<std::pair<int, int>> border_edges(const check::IndexMatrix& F, const std::vector<int>& charts) {
  struct Use {
    int lo, hi, chart, triangle, corner;
  };
  std::vector<Use> uses;
  uses.reserve(std::size_t(F.rows()) * 3);
  for (int t = 0; t < int(F.rows()); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = F(t, k), b = F(t, (k + 1) % 3);
      uses.push_back({std::min(a, b), std::max(a, b), charts[std::size_t(t)], t, k});
    }
  std::sort(uses.begin(), uses.end(), [](const Use& x, const Use& y) {
    return std::tie(x.lo, x.hi, x.chart, x.triangle) < std::tie(y.lo, y.hi, y.chart, y.triangle);
  });
  std::vector<std::pair<int, int>> edges;
  for (std::size_t begin = 0; begin < uses.size();) {
    std::size_t end = begin;
    while (end < uses.size() && uses[end].lo == uses[begin].lo && uses[end].hi == uses[begin].hi &&
           uses[end].chart == uses[begin].chart)
      ++end;
    if (end - begin != 2)
      for (std::size_t k = begin; k < end; ++k) edges.emplace_back(uses[k].triangle, uses[k].corner);
    begin = end;
  }
  std::sort(edges.begin(), edges.end());
  return edges;
}

// Where the segment p → q (lattice units) crosses a cell line, as parameters
// in (0, 1), with 0 and 1, ascending.
std::vector<double> cell_breaks(const Vector2d& p, const Vector2d& q) {
  std::vector<double> breaks{0.0, 1.0};
  for (int axis = 0; axis < 2; ++axis) {
    const double a = p[axis], b = q[axis];
    if (a == b) continue;
    for (double line = std::ceil(std::min(a, b)); line < std::max(a, b); line += 1.0) {
      const double t = (line - a) / (b - a);
      if (t > 0 && t < 1) breaks.push_back(t);
    }
  }
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  return breaks;
}

// Cuts the edge a → b (old UVs) at the cell lines of a `cells` lattice into pieces.
void add_pieces(const Vector2d& cells, const WarpedPaddingOptions& o, const Vector2d& a, const Vector2d& b,
                check::TriangleRef triangle, int chart, std::vector<Piece>& out) {
  const Vector2d texels(o.width, o.height);
  const Vector2d p = a.cwiseProduct(cells), q = b.cwiseProduct(cells);
  const std::vector<double> breaks = cell_breaks(p, q);
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double t0 = breaks[k], t1 = breaks[k + 1], tm = 0.5 * (t0 + t1);
    const Vector2d x0 = p + t0 * (q - p), x1 = p + t1 * (q - p), xm = p + tm * (q - p);
    Piece piece;
    piece.lattice = {x0, xm, x1};
    const Vector2d u0 = x0.cwiseQuotient(cells), u1 = x1.cwiseQuotient(cells), um = xm.cwiseQuotient(cells);
    piece.before = {u0.cwiseProduct(texels), um.cwiseProduct(texels), u1.cwiseProduct(texels)};
    piece.triangle = triangle;
    piece.chart = chart;
    piece.cell_i = std::clamp(int(std::floor(xm.x())), 0, int(cells.x()) - 1);
    piece.cell_j = std::clamp(int(std::floor(xm.y())), 0, int(cells.y()) - 1);
    out.push_back(piece);
  }
}

std::vector<Piece> border_pieces(const std::vector<check::UvMesh>& layout, const Vector2d& cells,
                                 const WarpedPaddingOptions& o) {
  std::vector<Piece> pieces;
  int first_chart = 0;
  for (std::size_t m = 0; m < layout.size(); ++m) {
    const check::UvMesh& mesh = layout[m];
    if (!mesh.UV) continue;
    // glTF's split copies of a vertex move together: one vertex to the charts and their borders.
    const check::IndexMatrix F = mesh.V ? check::welded_faces(*mesh.F, *mesh.UV, *mesh.V) : *mesh.F;
    const std::vector<int> charts = mesh.charts ? *mesh.charts : check::connected_charts(F, mesh.UV->rows());
    for (const auto& [t, k] : border_edges(F, charts)) {
      const Vector2d a = mesh.UV->row(F(t, k)).transpose(), b = mesh.UV->row(F(t, (k + 1) % 3)).transpose();
      add_pieces(cells, o, a, b, {int(m), t}, first_chart + charts[std::size_t(t)], pieces);
    }
    first_chart += check::chart_count(charts);
  }
  return pieces;
}

// The image of `piece` under `warp`, a quadratic arc through the images of
// its start, middle and end, as its control triangle: w0, 2 wm − (w0 + w1) / 2,
// w1 (final lightmap texels).
std::array<Vector2d, 3> control_triangle(const Piece& piece, const WarpGrid& warp, const Vector2d& texels) {
  const int i = piece.cell_i, j = piece.cell_j;
  const Vector2d w0 = warp.in_cell(i, j, piece.lattice[0]), wm = warp.in_cell(i, j, piece.lattice[1]),
                 w1 = warp.in_cell(i, j, piece.lattice[2]);
  return {w0.cwiseProduct(texels), (2 * wm - 0.5 * (w0 + w1)).cwiseProduct(texels), w1.cwiseProduct(texels)};
}

// The convex hull of three points as CGAL sees it: a triangle, a segment or a point.
struct Convex {
  explicit Convex(const std::array<Vector2d, 3>& p) {
    for (int k = 0; k < 3; ++k) v[k] = Point(p[std::size_t(k)].x(), p[std::size_t(k)].y());
    if (CGAL::orientation(v[0], v[1], v[2]) != CGAL::COLLINEAR) {
      kind = 3;
      return;
    }
    // Collinear: the two points farthest apart span the others.
    double best = -1;
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b)
        if (const double d = CGAL::to_double(CGAL::squared_distance(v[a], v[b])); d > best) {
          best = d;
          ends = {a, b};
        }
    kind = best > 0 ? 2 : 1;
  }
  std::array<Point, 3> v;
  std::array<int, 2> ends{0, 0};
  int kind = 1;  ///< 3 triangle, 2 segment, 1 point
  Kernel::Triangle_2 triangle() const { return {v[0], v[1], v[2]}; }
  Kernel::Segment_2 segment() const { return {v[std::size_t(ends[0])], v[std::size_t(ends[1])]}; }
};

bool intersect(const Convex& a, const Convex& b) {
  if (a.kind < b.kind) return intersect(b, a);
  if (a.kind == 3) {
    if (b.kind == 3) return CGAL::do_intersect(a.triangle(), b.triangle());
    if (b.kind == 2) return CGAL::do_intersect(a.triangle(), b.segment());
    return CGAL::do_intersect(a.triangle(), b.v[0]);
  }
  if (a.kind == 2) {
    if (b.kind == 2) return CGAL::do_intersect(a.segment(), b.segment());
    return CGAL::do_intersect(a.segment(), b.v[0]);
  }
  return a.v[0] == b.v[0];
}

// Chebyshev distance between the hulls of two point triples: 0 when they
// intersect, else the least distance of a corner of one to an edge of the
// other (the nearest pair of two disjoint convex polygons has a corner).
double hull_distance(const std::array<Vector2d, 3>& a, const std::array<Vector2d, 3>& b) {
  if (intersect(Convex(a), Convex(b))) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k)
    for (int e = 0; e < 3; ++e) {
      best = std::min(best, check::point_segment_linf(a[std::size_t(k)], b[std::size_t(e)], b[std::size_t((e + 1) % 3)]));
      best = std::min(best, check::point_segment_linf(b[std::size_t(k)], a[std::size_t(e)], a[std::size_t((e + 1) % 3)]));
    }
  return best;
}

// A grid of buckets over the lightmap, each listing the pieces whose boxes,
// grown by half the padding, touch it: two pieces within the padding of
// each other share a bucket.
class PieceGrid {
 public:
  PieceGrid(const std::vector<std::array<Vector2d, 3>>& warped, double padding, int width, int height)
      : bucket_(std::max(4.0, padding)), nx_(int(std::ceil(width / bucket_)) + 1), ny_(int(std::ceil(height / bucket_)) + 1),
        half_(0.5 * padding) {
    std::vector<std::vector<std::uint32_t>> lists(std::size_t(nx_) * std::size_t(ny_));
    for (std::size_t k = 0; k < warped.size(); ++k)
      for_buckets(warped[k], [&](std::size_t b) { lists[b].push_back(std::uint32_t(k)); });
    offsets_.push_back(0);
    for (const auto& list : lists) {
      pieces_.insert(pieces_.end(), list.begin(), list.end());
      offsets_.push_back(pieces_.size());
    }
  }
  /// f(piece) for every piece sharing a bucket with `triangle`'s grown box (a piece may come more than once).
  template <class F>
  void near(const std::array<Vector2d, 3>& triangle, F&& f) const {
    for_buckets(triangle, [&](std::size_t b) {
      for (std::size_t k = offsets_[b]; k < offsets_[b + 1]; ++k) f(pieces_[k]);
    });
  }

 private:
  template <class F>
  void for_buckets(const std::array<Vector2d, 3>& t, F&& f) const {
    const Vector2d lo = t[0].cwiseMin(t[1]).cwiseMin(t[2]).array() - half_;
    const Vector2d hi = t[0].cwiseMax(t[1]).cwiseMax(t[2]).array() + half_;
    auto bucket = [&](double x, int n) { return std::clamp(int(std::floor(x / bucket_)), 0, n - 1); };
    for (int y = bucket(lo.y(), ny_); y <= bucket(hi.y(), ny_); ++y)
      for (int x = bucket(lo.x(), nx_); x <= bucket(hi.x(), nx_); ++x) f(std::size_t(y) * std::size_t(nx_) + std::size_t(x));
  }
  double bucket_;
  int nx_, ny_;
  double half_;
  std::vector<std::size_t> offsets_;
  std::vector<std::uint32_t> pieces_;
};

// Whether the boxes of two control triangles come within `padding` of each other.
bool boxes_within(const std::array<Vector2d, 3>& a, const std::array<Vector2d, 3>& b, double padding) {
  const Vector2d alo = a[0].cwiseMin(a[1]).cwiseMin(a[2]), ahi = a[0].cwiseMax(a[1]).cwiseMax(a[2]);
  const Vector2d blo = b[0].cwiseMin(b[1]).cwiseMin(b[2]), bhi = b[0].cwiseMax(b[1]).cwiseMax(b[2]);
  return alo.x() <= bhi.x() + padding && blo.x() <= ahi.x() + padding && alo.y() <= bhi.y() + padding &&
         blo.y() <= ahi.y() + padding;
}

std::string texels_text(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

}  // namespace

std::string WarpedPaddingReport::describe(std::size_t max_listed) const {
  if (is_valid()) return "valid";
  double least = std::numeric_limits<double>::infinity();
  for (const TooCloseUnderWarp& p : too_close) least = std::min(least, p.distance);
  std::ostringstream s;
  s << too_close.size() << " pairs of chart borders closer than the padding under the warp (least "
    << texels_text(least) << " texels";
  for (std::size_t k = 0; k < std::min(max_listed, too_close.size()); ++k) {
    const TooCloseUnderWarp& p = too_close[k];
    s << (k == 0 ? ": " : ", ") << "mesh " << p.a.mesh << " triangle " << p.a.triangle << " / mesh " << p.b.mesh
      << " triangle " << p.b.triangle << " in warp cell (" << p.cell_i << ", " << p.cell_j << ")";
  }
  s << (too_close.size() > max_listed ? ", ...)" : ")");
  return s.str();
}

WarpedPaddingCheck::WarpedPaddingCheck(const std::vector<check::UvMesh>& layout, int cells_x, int cells_y,
                                       const WarpedPaddingOptions& options)
    : options_(options), cells_x_(cells_x), cells_y_(cells_y) {
  if (options.width <= 0 || options.height <= 0) throw Error("internal error: a warped padding check needs the lightmap's size");
  pieces_ = border_pieces(layout, Vector2d(cells_x, cells_y), options);
  // The pieces of each cell, for the cells around moved nodes.
  const std::size_t cells = std::size_t(cells_x) * std::size_t(cells_y);
  cell_offsets_.assign(cells + 1, 0);
  auto cell_of = [&](const Piece& p) { return std::size_t(p.cell_j) * std::size_t(cells_x) + std::size_t(p.cell_i); };
  for (const Piece& p : pieces_) ++cell_offsets_[cell_of(p) + 1];
  for (std::size_t c = 0; c < cells; ++c) cell_offsets_[c + 1] += cell_offsets_[c];
  cell_pieces_.resize(pieces_.size());
  std::vector<std::size_t> next(cell_offsets_.begin(), cell_offsets_.end() - 1);
  for (std::size_t k = 0; k < pieces_.size(); ++k) cell_pieces_[next[cell_of(pieces_[k])]++] = std::uint32_t(k);
}

WarpedPaddingCheck::~WarpedPaddingCheck() = default;

const std::vector<char>& WarpedPaddingCheck::pieces_around(const WarpGrid& warp, const std::vector<std::uint32_t>& nodes) {
  std::vector<char>& moved = moved_pieces_;
  moved.assign(pieces_.size(), 0);
  for (const std::uint32_t n : nodes)
    warp.for_cells_at_node(n, [&](int i, int j) {
      const std::size_t c = std::size_t(j) * std::size_t(cells_x_) + std::size_t(i);
      for (std::size_t k = cell_offsets_[c]; k < cell_offsets_[c + 1]; ++k) moved[cell_pieces_[k]] = 1;
    });
  return moved;
}

WarpedPaddingReport WarpedPaddingCheck::check(const WarpGrid& warp) {
  return measure(warp, std::vector<char>(pieces_.size(), 1));
}

WarpedPaddingReport WarpedPaddingCheck::check(const WarpGrid& warp, const std::vector<std::uint32_t>& moved) {
  return measured_ ? measure(warp, pieces_around(warp, moved)) : check(warp);
}

WarpedPaddingReport WarpedPaddingCheck::measure(const WarpGrid& warp, const std::vector<char>& moved) {
  if (warp.width != cells_x_ || warp.height != cells_y_) throw Error("internal error: the warp's lattice differs from the one the padding check was built for");
  const Vector2d texels(options_.width, options_.height);
  warped_.resize(pieces_.size());
  tbb::parallel_for(std::size_t(0), pieces_.size(), [&](std::size_t k) {
    if (moved[k]) warped_[k] = control_triangle(pieces_[k], warp, texels);
  });
  // Pairs of two pieces that stayed keep their distance; the others are measured again.
  pairs_.erase(std::remove_if(pairs_.begin(), pairs_.end(), [&](const Pair& p) { return moved[p.a] || moved[p.b]; }),
               pairs_.end());
  const PieceGrid grid(warped_, options_.padding, options_.width, options_.height);
  std::vector<std::vector<Pair>> found(pieces_.size());
  tbb::parallel_for(std::size_t(0), pieces_.size(), [&](std::size_t a) {
    if (!moved[a]) return;
    std::vector<std::uint32_t> near;
    grid.near(warped_[a], [&](std::uint32_t b) {
      if (pieces_[b].chart != pieces_[a].chart && (!moved[b] || b > a)) near.push_back(b);
    });
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    for (const std::uint32_t b : near)
      if (boxes_within(warped_[a], warped_[b], options_.padding))
        found[a].push_back(Pair{std::min(std::uint32_t(a), b), std::max(std::uint32_t(a), b),
                                hull_distance(warped_[a], warped_[b])});
  });
  for (const auto& list : found) pairs_.insert(pairs_.end(), list.begin(), list.end());
  std::sort(pairs_.begin(), pairs_.end(), [](const Pair& x, const Pair& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  measured_ = true;
  return report();
}

WarpedPaddingReport WarpedPaddingCheck::report() const {
  WarpedPaddingReport report;
  report.border_pieces = pieces_.size();
  // The closest pieces of each pair of triangles speak for it.
  std::map<std::pair<check::TriangleRef, check::TriangleRef>, TooCloseUnderWarp> worst;
  for (const Pair& pair : pairs_) {
    report.min_distance = std::min(report.min_distance, pair.distance);
    if (pair.distance >= options_.padding - options_.slack) continue;
    const Piece& a = pieces_[pair.a];
    const Piece& b = pieces_[pair.b];
    const double before = hull_distance(a.before, b.before);
    if (pair.distance >= before - options_.slack) continue;
    const bool swap = b.triangle < a.triangle;
    const Piece& first = swap ? b : a;
    const Piece& second = swap ? a : b;
    auto [it, added] = worst.try_emplace({first.triangle, second.triangle});
    TooCloseUnderWarp& entry = it->second;
    if (added || pair.distance < entry.distance) {
      entry.a = first.triangle;
      entry.b = second.triangle;
      entry.distance = pair.distance;
      entry.before = before;
      entry.cell_i = first.cell_i;
      entry.cell_j = first.cell_j;
    }
    const Vector2d texels(options_.width, options_.height);
    for (const Piece* p : {&a, &b})
      for (const Vector2d& x : p->before) entry.where.extend(x.cwiseQuotient(texels));
  }
  for (auto& [key, entry] : worst) report.too_close.push_back(entry);
  return report;
}

WarpedPaddingReport check_warped_padding(const std::vector<check::UvMesh>& layout, const WarpGrid& warp,
                                         const WarpedPaddingOptions& options) {
  return WarpedPaddingCheck(layout, warp.width, warp.height, options).check(warp);
}

}  // namespace lm::warp
