// The evaluation of one or two lightmap layouts against reference
// irradiance (docs/evaluate.md): sample points on the scene's receivers
// (sampling.h), reference light at each (reference.h), the lightmap's value
// there (lookup.h), and statistics overall, at transition points and
// elsewhere (metrics.h), with the texel density of each layout.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"
#include "evaluate/lookup.h"
#include "evaluate/memory.h"
#include "evaluate/metrics.h"
#include "evaluate/reference.h"
#include "scene/scene.h"

namespace lm::evaluate {

/// A point further than this fraction of the scene's diagonal from a layout's
/// surface was not found on it: the layout is probably of another scene.
inline constexpr double kFarFraction = 1e-4;

struct EvaluateOptions {
  /// N: points on the receivers. The RMSE at transitions rests on the few
  /// per cent of points near a shadow edge: on room.glb at 512² its ratio
  /// moved between 0.66x and 1.13x over point sets of 20 000 and settles
  /// (0.77-0.80x) from 80 000 on (docs/evaluate.md, step 5).
  int points = 160000;
  int worst = 0;       ///< per layout with a lightmap, keep this many points of largest error
  ReferenceOptions reference;
};

/// One lightmap page of a layout to evaluate: its lightmap (without one only
/// the texel density is measured, at sampling's size) and how it is read.
struct PageInput {
  const Image* lightmap = nullptr;  ///< R, G, B required; null = density only
  std::string lightmap_path;
  PageSampling sampling;  ///< the lightmap's size, when there is one, and its warp map
};

/// A layout to evaluate: a mesh with TEXCOORD_1 and its lightmap pages, a
/// point on a mesh of page k read from page k (scene::Mesh::lightmap_page).
struct LayoutInput {
  const lm::scene::Scene* mesh = nullptr;
  std::string mesh_path;
  /// One per page of mesh->atlas, in page order; all with a lightmap or none.
  std::vector<PageInput> pages;
};

/// A point of large error on one layout: where the layout found it and
/// which texels its value came from.
struct WorstPoint {
  int point = -1;       ///< index into Evaluation::points
  double error = 0;     ///< lux (point_error)
  LayoutPoint located;  ///< its triangle, UV and distance on the layout
  std::array<TexelRead, 4> texels;
};

/// The size of a lightmap page, texels.
struct PageSize {
  int width = 0, height = 0;
};

struct LayoutResult {
  std::string mesh_path;
  std::vector<std::string> lightmap_paths;  ///< by page; empty strings for a density-only layout
  std::vector<PageSize> page_sizes;         ///< by page, the size its densities are taken at
  bool has_errors = false;  ///< false for a density-only layout
  ErrorStats all, transition, elsewhere;
  double density_transition = 0;  ///< mean texels/m² at transition points
  double density_elsewhere = 0;   ///< mean texels/m² at the other points
  double density_all = 0;
  double max_distance = 0;  ///< metres, largest gap between a point and the layout's surface
  int far_points = 0;       ///< points further than kFarFraction × scene diagonal from it
  std::vector<Eigen::Vector3d> value;  ///< per point, lux (empty without a lightmap)
  std::vector<double> density;         ///< per point, texels/m²
  std::vector<WorstPoint> worst;       ///< EvaluateOptions::worst of them, largest error first
  LayoutMemory memory;                 ///< texels, warp nodes, vertices and indices it holds, all pages
};

struct Evaluation {
  std::string scene_path;
  EvaluateOptions options;
  double transition_radius = 0;  ///< metres, as used
  double scene_diagonal = 0;     ///< metres
  int transition_count = 0;
  std::vector<SurfacePoint> points;
  std::vector<Eigen::Vector3d> reference;  ///< per point, lux
  std::vector<char> is_transition;         ///< per point
  std::vector<LayoutResult> layouts;       ///< in the order given
};

/// Evaluates every layout on the same points. Throws lm::Error naming the
/// file for a scene without receivers, a layout without TEXCOORD_1 or with
/// pages other than its atlas's, or a lightmap without R, G, B.
Evaluation evaluate(const lm::scene::Scene& scene, const std::string& scene_path,
                    const std::vector<LayoutInput>& layouts, const EvaluateOptions& options);

}  // namespace lm::evaluate
