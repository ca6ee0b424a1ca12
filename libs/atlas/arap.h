// As-rigid-as-possible chart flattening, local/global (Liu, Zhang, Xu,
// Gotsman and Gortler, "A Local/Global Approach to Mesh Parameterization",
// SGP 2008): each triangle's best rotation from its current UVs (local), then
// the UVs closest to those rotated triangles (global, a cotangent-Laplacian
// system). The system does not change between iterations, so it is factored
// once; an iteration costs one back-substitution.
#pragma once

#include <vector>

#include "atlas/chart_uv.h"

namespace lm::atlas {

/// ARAP UVs of a connected chart, starting from its current UVs (an
/// injective map, e.g. LSCM's, with counter-clockwise triangles and UV area
/// equal to surface area). Returns #xyz UVs in metres; empty when the
/// system cannot be factored. The result may flip triangles: check it.
std::vector<Eigen::Vector2d> arap_uvs(const ChartUV& chart, int iterations);

}  // namespace lm::atlas
