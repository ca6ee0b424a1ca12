// Chart packing: every chart at one texel density (texels per metre), its
// footprint rasterized conservatively (raster.h) and grown by the padding,
// placed largest first at the first free spot in row order (a bitmap
// first-fit over texel rows; row free counts skip full rows at once),
// trying 90° steps of both the chart's own orientation and its minimal-area
// bounding box (PackOptions::quarter_turns), and keeping the placement that
// reaches least far down (occupancy.h answers where a footprint fits). With
// no density given, the largest density that fits the atlas is searched to
// within 1%, each packing that fits guessing the next density from how far
// down it got.
#pragma once

#include <vector>

#include "atlas/chart_uv.h"

namespace lm::atlas {

struct PackOptions {
  int resolution = 1024;       ///< atlas texels per side
  int padding = 2;             ///< empty texels between the footprints of two charts
  double texels_per_unit = 0;  ///< texels per metre; 0 = the largest that fits
  /// 90° steps tried in each of the two frames (1–4): 2 tries 0° and 90°; 4
  /// adds 180° and 270°, which fits ~1–3% more coverage for twice the time.
  int quarter_turns = 2;
  /// Pages of resolution² texels at most: with texels_per_unit given and the
  /// charts too many for one atlas, each mesh goes on the first page that
  /// holds all its charts (largest mesh first), a new page opens when none
  /// does, and a mesh no page holds whole is split chart by chart (a chart
  /// no page holds at that density is scaled down until one does: PackResult
  /// counts them). Without texels_per_unit there is one page.
  int max_pages = 64;
};

struct PackResult {
  double texels_per_unit = 0;
  int attempts = 0;  ///< packings tried
  int pages = 1;     ///< pages used (ChartUV::page)
  /// Charts larger than a page at texels_per_unit, packed at a lower density
  /// (the largest, in 5% steps, that fits a page); the least such density.
  int shrunk_charts = 0;
  double least_density = 0;
};

/// Packs `charts` (chart-space UVs in metres) in place: their UVs become
/// atlas UVs in [0, 1] on their page. Throws lm::Error (no file name; the caller adds it)
/// when the charts cannot fit at the given density, or at any density.
PackResult pack_charts(std::vector<ChartUV>& charts, const PackOptions& options);

}  // namespace lm::atlas
