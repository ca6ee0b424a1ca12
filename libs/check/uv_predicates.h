// Predicates on pairs of UV triangles used by the layout check
// (layout_check.h). Overlap is decided with CGAL's exact orientation
// predicate (Exact_predicates_inexact_constructions_kernel): two triangles
// overlap when their interiors intersect, so triangles that only share a
// vertex or an edge, or touch along a boundary, never do.
#pragma once

#include <array>

#include <Eigen/Core>

namespace lm::check {

using Uv = Eigen::Vector2d;
using UvTriangle = std::array<Uv, 3>;

/// Sign of the UV triangle's orientation, exact: +1 counter-clockwise in the
/// (u, v) plane (u to the right, v up, as the formula reads; in the glTF image
/// with v growing down it appears clockwise), -1 clockwise, 0 degenerate.
int orientation(const UvTriangle& t);

/// True when the interiors of two non-degenerate triangles intersect (exact,
/// separating-axis test over the six edge lines). Degenerate triangles have
/// no interior: false.
bool interiors_overlap(const UvTriangle& a, const UvTriangle& b);

/// For two non-degenerate triangles sharing the edge (p, q), with third
/// corners a and b: their interiors overlap exactly when a and b lie on the
/// same side of the edge (exact).
bool folds_over_shared_edge(const Uv& p, const Uv& q, const Uv& a, const Uv& b);

/// Chebyshev (L∞) distance from point p to the segment [a, b].
double point_segment_linf(const Uv& p, const Uv& a, const Uv& b);

/// Chebyshev (L∞) distance between two closed triangles after scaling u by
/// `sx` and v by `sy` (texels per unit UV), 0 when they intersect. Computed
/// in double precision: the closest pair of two convex polygons always has
/// a vertex of one of them, so it is the least vertex-to-triangle distance.
double linf_distance(const UvTriangle& a, const UvTriangle& b, double sx, double sy);

}  // namespace lm::check
