// Charts of a UV layout: the connected pieces that the packer placed apart.
// Without given chart ids, a chart is a connected component of triangles
// through shared vertex indices (a vertex shared by two triangles has one
// UV, so they move together).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace lm::check {

using IndexMatrix = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// Chart id of every triangle of `F` (#F×3 vertex indices into `vertex_count`
/// vertices): connected components through shared vertices, numbered 0, 1, ...
/// in order of their first triangle.
std::vector<int> connected_charts(const IndexMatrix& F, Eigen::Index vertex_count);

/// Number of distinct ids in `charts` (ids are expected to be 0..n-1; the
/// result is the largest id + 1).
int chart_count(const std::vector<int>& charts);

/// True for every triangle with an edge on its chart's boundary: an edge not
/// shared by exactly two triangles of the same chart. Only such triangles can
/// be nearest to another chart, so the gutter test looks at them alone.
std::vector<char> chart_boundary_triangles(const IndexMatrix& F, const std::vector<int>& charts);

}  // namespace lm::check
