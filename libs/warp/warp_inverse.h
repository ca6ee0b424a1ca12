// The inverse of a warp (warp_grid.h): for a point of the warped square, the
// old lightmap UV that the warp sends there. A baker working in the warped
// layout needs it for every texel: the texel's centre in the warped
// lightmap, pulled back through the warp, is a point of the standard atlas,
// and so of the surface.
//
// The warp's cells are strictly convex (validate_warp), so they tile the
// unit square without overlap and each point lies in one cell (or on the
// border of a few); inside it the bilinear map is inverted in closed form
// and polished by Newton steps.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "warp/warp_grid.h"

namespace lm::warp {

/// (s, t) ∈ [0, 1]² with corners(s, t) = p, for the bilinear patch whose
/// corners are c[0] = (0, 0), c[1] = (1, 0), c[2] = (1, 1), c[3] = (0, 1);
/// outside [0, 1]² when p lies outside the (convex) quad. The root of the
/// patch's quadratic nearest to [0, 1] is taken, then two Newton steps.
Eigen::Vector2d inverse_bilinear(const Eigen::Vector2d (&c)[4], const Eigen::Vector2d& p);

class WarpInverse {
 public:
  /// Indexes the cells of `warp`, which must outlive this and be valid.
  explicit WarpInverse(const WarpGrid& warp);

  /// The old lightmap UV that `warp` sends to `warped` (∈ [0, 1]², clamped
  /// into it first). Points on a border between cells go to the cell of
  /// lowest index that holds them, so the answer does not depend on the
  /// order of the queries.
  Eigen::Vector2d map(const Eigen::Vector2d& warped) const;

 private:
  /// The cell (i, j) at `warped` and its parameters (s, t).
  struct Location {
    int i = 0, j = 0;
    Eigen::Vector2d st{0, 0};
  };
  Location locate(const Eigen::Vector2d& warped) const;
  /// The nodes of cell (i, j), counter-clockwise from (i, j).
  struct Quad {
    Eigen::Vector2d corner[4];
  };
  Quad corners(int i, int j) const;
  Eigen::Vector2d old_uv(const Location& location) const;

  const WarpGrid& warp_;
  std::vector<Eigen::Vector2d> nodes_;  ///< warp_.node(i, j) at warp_.node_index(i, j)
  int buckets_x_ = 0, buckets_y_ = 0;
  std::vector<int> offsets_;  ///< bucket b holds cells_[offsets_[b] .. offsets_[b + 1])
  std::vector<int> cells_;    ///< cell j·width + i, ascending within a bucket
};

}  // namespace lm::warp
