// Least squares conformal maps (Lévy, Petitjean, Ray and Maillot, SIGGRAPH
// 2002), written as the Dirichlet energy minus the UV area (Desbrun, Meyer
// and Alliez 2002; Mullen et al. 2008): a quadratic energy that is zero
// exactly for conformal maps, minimised with two vertices pinned (which
// fixes the similarity it does not see) by one sparse LDLᵀ solve.
#pragma once

#include <array>
#include <vector>

#include "atlas/chart_uv.h"

namespace lm::atlas {

/// Two border vertices of `chart` far apart (the farthest from the first
/// border vertex, then the farthest from that one): good pins for LSCM.
/// The chart must have a border.
std::array<int, 2> far_border_vertices(const ChartUV& chart);

/// LSCM UVs of a chart that is a topological disk, with `pinned[0]` at
/// (0, 0) and `pinned[1]` at (d, 0), d their distance on the surface's
/// chord. Returns #xyz UVs in metres; empty when the system cannot be
/// solved. The map may flip triangles: check it.
std::vector<Eigen::Vector2d> lscm_uvs(const ChartUV& chart, const std::array<int, 2>& pinned);

}  // namespace lm::atlas
