// Seam blending (docs/method.md §1, "smoothing over the 3D model": values
// agree across UV seams). A seam is a mesh edge that lies in two charts: the
// same two world points have two different UV segments. On the surface, the
// renderer shows the bilinear lookup (docs/conventions.md "Lightmap texels")
// of one segment on one side and of the other segment on the other side
// (core/bilinear.h); when they differ, the seam shows as a line.
//
// find_seams welds the receivers' vertices by world position (a nanoflann
// k-d tree) and pairs the triangle edges that join the same welded points
// but carry different lightmap UVs. blend_seams walks every pair in steps
// of at most a quarter texel and makes the two bilinear lookups agree: it
// minimises  Σ_s (bilerp_a(s) − bilerp_b(s))² + Σ_i λ_i (x_i − x⁰_i)²  over
// the texels x_i of the lookups' footprints (Sylvan, "Removing UV seams",
// 2016, the least squares production bakers use), with a small λ in the
// gutter (free texels) and a larger one in the charts, so the fix lands in
// the gutter where it can. The normal equations are solved by conjugate
// gradients: Gauss–Seidel sweeps stall on unwrapped layouts (docs/compose.md).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "core/image.h"
#include "scene/scene.h"
#include "warp/warp_grid.h"

namespace lm::compose {

/// One seam: the same mesh edge in two charts. a0 and b0 are the lightmap
/// UVs of the same world point, a1 and b1 those of the edge's other end.
struct SeamEdge {
  Eigen::Vector2d a0, a1;
  Eigen::Vector2d b0, b1;
  double crease_deg = 0.0;  ///< angle between the normals of its two triangles
};

struct SeamSearch {
  /// Vertices closer than this × the scene's bounding-box diagonal are one world point.
  double weld_tolerance = 1e-6;
  /// Largest angle between the normals of the two triangles of a seam,
  /// degrees; 180 blends every seam. By default only smooth seams are
  /// blended, as Unity's seam stitching does: across a crease (a box's
  /// corner) the two faces really differ in irradiance, and blending them
  /// raised soft_shadow's RMSE from 0.063 to 0.145 lx (at 30°: 0.063).
  double max_crease_deg = 30.0;
};

/// Whether `search` blends `seam` (its crease is not sharper than asked).
bool is_blended(const SeamEdge& seam, const SeamSearch& search);

/// The seams of the receivers on `scene.page` (Scene::is_in_lightmap: two
/// pages are two images, so no seam joins them) that `search` blends. Only edges shared by exactly two triangles are paired
/// (non-manifold edges are skipped). Sorted, so the order depends on the
/// scene only.
std::vector<SeamEdge> find_seams(const scene::Scene& scene, const SeamSearch& search = {});

struct SeamOptions {
  int iterations = 500;         ///< most conjugate-gradient iterations
  double tolerance = 1e-8;      ///< relative residual at which the solve stops
  double step_texels = 0.25;    ///< largest step along an edge, texels
  double chart_weight = 1e-3;   ///< λ of chart texels (A > 0): how firmly they keep their value
  double gutter_weight = 1e-4;  ///< λ of gutter texels
};

struct SeamReport {
  std::size_t edges = 0;          ///< seam edges blended
  std::size_t samples = 0;        ///< points along them where the two lookups were compared
  std::size_t texels = 0;         ///< texels the blend may change
  double mismatch_before = 0.0;   ///< largest |bilerp_a − bilerp_b| over samples and channels
  double mismatch_after = 0.0;
};

struct SeamBlend {
  Image image;
  SeamReport report;
};

/// The seams as a shader reads them through a warp map (uv_lm = warp(uv1)):
/// each edge, curved by the warp, cut into straight pieces of about a
/// quarter texel of a `width` × `height` lightmap (an even step along the
/// edge, so the warp's stretch varies them a little), both sides at the same
/// points of the edge.
std::vector<SeamEdge> through_warp(const std::vector<SeamEdge>& seams, const warp::WarpGrid& warp, int width,
                                   int height);

/// Blends every channel but A of `lightmap` across `seams`; A is copied
/// unchanged. Deterministic (a sequential solve in one fixed texel order).
SeamBlend blend_seams(const Image& lightmap, const std::vector<SeamEdge>& seams, const SeamOptions& options = {});

/// Largest |bilerp_a − bilerp_b| over every seam, every channel but A, at
/// points at most `step_texels` apart along each edge (ends included).
double seam_mismatch(const Image& lightmap, const std::vector<SeamEdge>& seams, double step_texels = 0.5);

}  // namespace lm::compose
