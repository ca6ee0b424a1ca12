// Chart triangles laid flat one by one without distortion: each surface
// triangle's 2D copy and the cotangents of its angles, the terms in which
// the flattening energies (LSCM, lscm.h; ARAP, arap.h) are written.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "atlas/chart_uv.h"

namespace lm::atlas {

struct FlatTriangle {
  std::array<Eigen::Vector2d, 3> x;  ///< 2D copy of the surface triangle (metres), counter-clockwise
  std::array<double, 3> cot;         ///< cotangent of the angle opposite edge (k, k+1); negative when obtuse
};

/// One FlatTriangle per triangle of `chart` (its xyz; UVs are not read).
/// Triangles must not be degenerate (the surface leaves those out).
std::vector<FlatTriangle> flat_triangles(const ChartUV& chart);

}  // namespace lm::atlas
