// Whether a chart's parameterization is one-to-one, decided with CGAL's
// exact orientation predicates (Exact_predicates_inexact_constructions_kernel):
// every triangle counter-clockwise in (u, v), the angles around every
// interior vertex summing to one turn, and the border not crossing itself.
// Together these make a disk's map injective.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

namespace lm::atlas {

/// The border of a set of triangles: each half-edge (a, b) of a triangle
/// whose opposite (b, a) is in none, in triangle order. For a chart mapped
/// one-to-one these edges bound exactly the union of its UV triangles.
struct Border {
  std::vector<std::array<int, 2>> edges;
  bool manifold = true;  ///< false when some half-edge is in two triangles
};
Border chart_border(const std::vector<std::array<int, 3>>& tri);

/// Triangles whose UV orientation is not strictly counter-clockwise (u right, v up as numbers).
int flipped_triangles(const std::vector<std::array<int, 3>>& tri, const std::vector<Eigen::Vector2d>& uv);

/// True when the triangles form a topological disk: one border loop through
/// distinct vertices, Euler characteristic 1, every edge in at most two faces.
bool is_disk(const std::vector<std::array<int, 3>>& tri, int vertex_count);

/// True when two non-adjacent border edges of the chart intersect in UV
/// (exact predicate), or an interior vertex is wound more than once.
bool overlaps_itself(const std::vector<std::array<int, 3>>& tri, const std::vector<Eigen::Vector2d>& uv);

/// The first pair (i, j), i < j, of counter-clockwise triangles whose UV
/// interiors overlap, or {-1, -1}. Triangles may share vertices or edges, or
/// be a soup; touching is not overlapping. Exact: two triangles are apart
/// when the line of one of their six edges has the other triangle on its
/// outer side (closed). Candidate pairs come from a uniform grid.
std::array<int, 2> overlapping_triangles(const std::vector<std::array<int, 3>>& tri,
                                         const std::vector<Eigen::Vector2d>& uv);

}  // namespace lm::atlas
