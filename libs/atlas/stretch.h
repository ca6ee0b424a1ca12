// Texture stretch of Sander, Snyder, Gortler and Hoppe, "Texture Mapping
// Progressive Meshes" (SIGGRAPH 2001): for the map from UV to surface, the
// singular values Γ ≥ γ of its Jacobian per triangle give L2 = √((Γ²+γ²)/2)
// and L∞ = Γ. Over a mesh, L2 is the surface-area-weighted RMS and L∞ the
// maximum, both normalised by √(ΣA_uv / ΣA_surface) so that any isometry
// scores 1 whatever the scale of the UVs.
#pragma once

#include <vector>

#include "atlas/chart_uv.h"

namespace lm::atlas {

/// Running sums over any set of triangles (add charts, then read).
struct StretchSums {
  double l2_squared_area = 0;  ///< Σ L2² · A_surface
  double surface_area = 0;     ///< Σ A_surface
  double uv_area = 0;          ///< Σ A_uv (positive triangles)
  double max_gamma = 0;        ///< max Γ
  int degenerate = 0;          ///< triangles with non-positive UV area (infinite stretch)

  void add(const ChartUV& chart);
  void add(const StretchSums& other);
  double l2() const;    ///< normalised area-weighted L2 stretch (1 = isometric)
  double linf() const;  ///< normalised L∞ stretch
};

StretchSums stretch(const ChartUV& chart);

}  // namespace lm::atlas
