// Chart padding under a warp map. A shader that reads the lightmap through
// a warp (uv_lm = warp(uv1), then a bilinear lookup) sees every chart as
// the warp's image of its triangles: curved, since the warp is bilinear per
// cell and a straight edge through a cell becomes a quadratic arc. Two
// charts must stay at least `padding` texels apart (Chebyshev distance,
// docs/conventions.md "Lightmap texels") in the final lightmap, as the layout
// check asks of a mesh's own UVs: with padding ≥ 2 the texels a bilinear
// lookup on one chart can read (centres within one texel of it) are never
// read from another chart.
//
// Only chart borders can be nearest to another chart (the warp is a
// bijection, so the images of two charts that did not overlap do not
// overlap). Every border edge is cut at the warp's cell lines; within one
// cell its image is a quadratic Bézier arc, which lies inside the triangle
// of its three control points. The check measures those triangles, so a
// distance it accepts holds for the arcs themselves.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "check/layout_check.h"
#include "warp/warp_grid.h"

namespace lm::warp {

struct WarpedPaddingOptions {
  int width = 0;         ///< lightmap texels across (a warp cell is width / warp.width texels)
  int height = 0;        ///< lightmap texels down
  double padding = 2.0;  ///< texels required between different charts
  /// Texels by which a distance may fall short and still meet the padding
  /// (float32 nodes round by ~1e-7 texel; a 16-bit warp map by up to
  /// width / 65535 — the caller widens it for that form).
  double slack = check::kPaddingSlack;
};

/// Two charts' borders closer than the padding under the warp, and closer
/// than they were before it (a layout that already failed may not get worse).
struct TooCloseUnderWarp {
  check::TriangleRef a, b;     ///< the triangles of the two border edges, a < b
  double distance = 0;         ///< texels under the warp (of the arcs' control triangles)
  double before = 0;           ///< texels in the layout without the warp
  int cell_i = 0, cell_j = 0;  ///< the warp cell of a's piece
  Eigen::AlignedBox2d where;   ///< old lightmap UVs spanned by the two pieces
};

struct WarpedPaddingReport {
  std::size_t border_pieces = 0;           ///< border edges cut at cell lines
  std::vector<TooCloseUnderWarp> too_close;  ///< one per pair of triangles, sorted
  double min_distance = std::numeric_limits<double>::infinity();  ///< least distance measured between charts, texels

  bool is_valid() const { return too_close.empty(); }
  /// One line: "valid", or the count, the least distance and up to
  /// `max_listed` pairs with their warp cells.
  std::string describe(std::size_t max_listed = 4) const;
};

/// Checks that `warp` keeps the charts of `layout` (the atlas as it is,
/// without the warp) `options.padding` texels apart. Throws lm::Error when
/// options.width / height are not set.
WarpedPaddingReport check_warped_padding(const std::vector<check::UvMesh>& layout, const WarpGrid& warp,
                                         const WarpedPaddingOptions& options);

/// The same check for a warp that changes in places between calls, as
/// relax's damping rounds change it: the layout's borders are cut once, and
/// a call that is told which nodes moved since the last call measures again
/// only the pieces in the cells around them (a pair of pieces that both
/// stayed keeps its distance), with the report check_warped_padding gives.
class WarpedPaddingCheck {
 public:
  /// The borders of `layout` (copied) cut at the cells of a `cells_x` × `cells_y` warp lattice.
  WarpedPaddingCheck(const std::vector<check::UvMesh>& layout, int cells_x, int cells_y,
                     const WarpedPaddingOptions& options);
  ~WarpedPaddingCheck();
  WarpedPaddingCheck(const WarpedPaddingCheck&) = delete;
  WarpedPaddingCheck& operator=(const WarpedPaddingCheck&) = delete;

  /// Checks `warp`, a lattice of the size given at construction, measuring every piece.
  WarpedPaddingReport check(const WarpGrid& warp);
  /// Checks `warp`, whose nodes `moved` (WarpGrid::node_index) are all that
  /// changed since the last call (the first call measures every piece).
  WarpedPaddingReport check(const WarpGrid& warp, const std::vector<std::uint32_t>& moved);

  struct Piece;

 private:
  struct Pair {
    std::uint32_t a = 0, b = 0;  ///< pieces, a < b
    double distance = 0;         ///< texels, of their control triangles
  };
  const std::vector<char>& pieces_around(const WarpGrid& warp, const std::vector<std::uint32_t>& nodes);
  WarpedPaddingReport measure(const WarpGrid& warp, const std::vector<char>& moved);
  WarpedPaddingReport report() const;

  WarpedPaddingOptions options_;
  int cells_x_, cells_y_;
  std::vector<Piece> pieces_;
  std::vector<std::array<Eigen::Vector2d, 3>> warped_;  ///< per piece, its control triangle under the last warp
  std::vector<Pair> pairs_;                             ///< of different charts within the padding, sorted
  std::vector<std::size_t> cell_offsets_;               ///< pieces of cell c: cell_pieces_[offsets[c], offsets[c + 1])
  std::vector<std::uint32_t> cell_pieces_;
  bool measured_ = false;                               ///< whether a call measured every piece
  std::vector<char> moved_pieces_;                      ///< per piece, reused from call to call
};

}  // namespace lm::warp
