// A chart with its parameterization: the unit the packer places. UVs are in
// chart space, metres (scaled so the chart's UV area equals its surface
// area), before packing; after packing they are atlas UVs in [0, 1].
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

namespace lm::atlas {

struct ChartUV {
  int mesh = -1;                                ///< index into Scene::meshes
  std::vector<int> faces;                       ///< rows of Mesh::F
  std::vector<std::array<int, 3>> corner_vertex;  ///< Mesh vertex at each corner of each face
  std::vector<std::array<int, 3>> tri;          ///< local vertex of each corner, counter-clockwise
  std::vector<Eigen::Vector3d> xyz;             ///< #local vertices: world positions, metres
  std::vector<Eigen::Vector2d> uv;              ///< #local vertices: chart (metres) or atlas UVs
  int page = 0;                                 ///< the lightmap page it is packed on

  double surface_area() const;  ///< m²
  double uv_area() const;       ///< signed, in the units of uv
};

/// The chart without its triangles `removed` (indices into tri, sorted),
/// one chart per piece left connected through shared vertices, in order
/// of their first triangle.
std::vector<ChartUV> without_triangles(const ChartUV& chart, const std::vector<int>& removed);

/// The convex hull of the chart's UVs, counter-clockwise.
std::vector<Eigen::Vector2d> uv_hull(const ChartUV& chart);

/// The area of uv_hull(chart), in the units of uv.
double uv_hull_area(const ChartUV& chart);

}  // namespace lm::atlas
