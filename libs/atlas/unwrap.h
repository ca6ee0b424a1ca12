// The unwrapper: lightmap UVs (TEXCOORD_1) for every receiver triangle of a
// scene in one shared atlas (docs/conventions.md "Scenes and meshes"). Charts
// (grow_charts.h) are parameterized (parameterize.h) in parallel and packed at
// one texel density (pack.h), on several pages when one cannot hold them;
// vertices are split where a seam runs through them, every attribute copied,
// and a mesh whose charts span pages becomes one mesh per page. Emitters get
// no lightmap UVs.
#pragma once

#include <vector>

#include "atlas/chart_uv.h"
#include "atlas/grow_charts.h"
#include "atlas/pack.h"
#include "atlas/parameterize.h"
#include "atlas/report.h"
#include "scene/scene.h"

namespace lm::atlas {

struct UnwrapOptions {
  PackOptions pack;
  ChartOptions charts;
  ParameterizeOptions parameterize;
  bool keep_uv = false;  ///< repack the existing UVs (TEXCOORD_1, else TEXCOORD_0) instead of charting
};

struct UnwrapResult {
  scene::Scene scene;          ///< the input with new TEXCOORD_1 and the atlas settings
  std::vector<ChartUV> charts;  ///< the packed charts, atlas UVs
  UnwrapReport report;
};

/// Unwraps `scene`. Throws lm::Error (without a file name; the caller adds
/// it) when there is nothing to unwrap or the atlas cannot hold the charts.
UnwrapResult unwrap(const scene::Scene& scene, const UnwrapOptions& options);

}  // namespace lm::atlas
