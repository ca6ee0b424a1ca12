// What `unwrap --report` writes: chart counts, atlas coverage, Sander
// stretch, texel density spread, seam length and time per phase.
#pragma once

#include <string>
#include <vector>

#include "atlas/chart_uv.h"
#include "atlas/parameterize.h"
#include "atlas/triangle_kinds.h"

namespace lm::atlas {

struct UnwrapReport {
  int resolution = 0;
  int padding = 0;
  double texels_per_unit = 0;
  int charts = 0;
  int pages = 1;                 ///< lightmap pages (PackOptions::max_pages)
  int shrunk_charts = 0;         ///< charts larger than a page, packed below texels_per_unit (PackResult)
  double least_density = 0;      ///< the lowest density of a shrunk chart
  ParameterizeStats methods;
  int receiver_triangles = 0;
  TriangleCounts triangles;      ///< left out by kind, and layered apart (warnings)
  int pack_attempts = 0;         ///< packings tried, over every packing of the stored layout
  double coverage = 0;           ///< fraction of atlas texels whose centre is inside a chart triangle, every page
  std::vector<double> page_coverage;  ///< the same per page
  double l2_stretch = 1;         ///< Sander et al. 2001, area-weighted, normalised
  double linf_stretch = 1;
  double density_min = 0;        ///< texels per metre, per triangle (area-weighted extremes)
  double density_max = 0;
  double density_cv = 0;         ///< area-weighted standard deviation / mean of per-triangle density
  double seam_length = 0;        ///< metres of edges cut between two charts
  double seconds_charts = 0, seconds_parameterize = 0, seconds_pack = 0, seconds_total = 0;
};

/// Fills coverage, stretch, density and seam length from packed charts.
void measure_atlas(const std::vector<ChartUV>& charts, UnwrapReport& report);

/// Fraction of the texels of a resolution² page whose centre lies inside a
/// triangle of a chart on that page.
double coverage(const std::vector<ChartUV>& charts, int resolution, int page = 0);

/// The report as a JSON document.
std::string report_json(const UnwrapReport& report);

}  // namespace lm::atlas
