// Damping a warp toward the identity where the remapped layout fails and
// refinement cannot mend it (docs/remap.md): two charts pushed closer than
// the padding, a triangle already smaller than a texel that still turns
// over. Damping acts on the warp, not on single vertices: node n keeps the
// fraction kept[n] of its displacement, and every vertex, original or added
// by refinement, goes through the same damped warp. The fraction varies
// slowly enough that damping adds at most kDampingShearTexels of relative
// motion between neighbouring nodes, so it does not fold the small
// triangles that refinement made (a per-vertex damping did: neighbours at 1
// and 1/2 of a several-texel displacement turn a sub-texel triangle over).
// Fully damped (kept 0 everywhere), the warp is the identity and the layout
// is the input's.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "warp/warp_grid.h"

namespace lm::warp {

/// Texels of relative motion that damping may add between two neighbouring
/// nodes (on top of the warp's own, which it only scales down).
inline constexpr double kDampingShearTexels = 0.25;

/// Below this fraction a damped node gives up its displacement altogether.
inline constexpr double kLeastDamping = 1.0 / 16;

/// An axis-aligned box of old lightmap UVs (a failing triangle's bounds).
struct UvBox {
  Eigen::Vector2d lo, hi;
};

struct Damping {
  /// What a failure nearby multiplies a node's limit by (the limit falls to
  /// 0 once it would drop below kLeastDamping): ½ damps gently over more
  /// rounds, ¼ in fewer.
  double step = 0.5;
  /// Per node (WarpGrid::node_index): the fraction of its displacement the
  /// failures so far allow, 1, 1/2, 1/4, ... or 0.
  std::vector<double> limit;
  /// Per node: the fraction kept, the largest field under `limit` that
  /// changes by at most kDampingShearTexels / |displacement| per node step.
  std::vector<double> kept;
  /// Per node: the length of its displacement, texels.
  std::vector<double> displacement;
  /// The nodes whose `kept` the last damp_around lowered (a node lowered
  /// twice is listed twice): where the damped warp moved.
  std::vector<std::uint32_t> moved;
};

/// No damping: every node keeps its whole displacement.
Damping no_damping(const WarpGrid& warp);

/// Multiplies the limit of every node within one texel of a box by
/// damping.step (to 0 once it would fall below kLeastDamping) and spreads the new limits into `kept`
/// (from the nodes whose limit fell: the rest of `kept` is still right),
/// listing the nodes whose `kept` fell in damping.moved. Returns false when no such node had anything left to give up.
bool damp_around(Damping& damping, const WarpGrid& warp, const std::vector<UvBox>& boxes);

/// The warp with node n moved by kept[n] of its displacement.
WarpGrid damped_warp(const WarpGrid& warp, const Damping& damping);

/// Node n's displacement in damped_warp(warp, damping).
Eigen::Vector2d damped_displacement(const WarpGrid& warp, const Damping& damping, std::size_t n);

/// The fraction of the warp kept at old UV `uv` (bilinear in its cell).
double kept_at(const WarpGrid& warp, const Damping& damping, const Eigen::Vector2d& uv);

}  // namespace lm::warp
