// Per-chart parameterization: orthographic projection onto the chart's
// mean plane when the chart is planar, otherwise LSCM (Lévy et al. 2002,
// lscm.h), and ARAP (Liu et al. 2008, arap.h) where it lowers the stretch. A
// map that is not one-to-one (injectivity.h) is never kept: the chart is
// split in two and each half is redone, down to single triangles, which
// always project.
#pragma once

#include <vector>

#include "atlas/chart_uv.h"
#include "atlas/surface.h"

namespace lm::atlas {

struct ParameterizeOptions {
  double planar_angle_deg = 1;        ///< project when every normal is this close to the mean
  double arap_above_stretch = 1.0005;  ///< try ARAP when LSCM's L2 stretch exceeds this
  int arap_iterations = 32;            ///< local/global steps at most (arap.h)
  double max_l2_stretch = 1.003;        ///< a chart mapped with more L2 stretch is split and redone
  double max_linf_stretch = 2;         ///< likewise for L∞ stretch
  /// A chart covering less than this share of its UVs' convex hull (a ring
  /// laid open, a long arc) is split too: the packer cannot use what it encloses.
  double min_hull_fill = 0.25;
};

/// How the charts were mapped (summed over charts).
struct ParameterizeStats {
  int planar = 0;
  int lscm = 0;
  int arap = 0;
  int splits = 0;

  void add(const ParameterizeStats& o) {
    planar += o.planar, lscm += o.lscm, arap += o.arap, splits += o.splits;
  }
};

/// Maps the chart made of TriMesh faces `faces` of `surface` (mesh index
/// `mesh` in the scene). Returns one chart, or several when it had to split;
/// every one is injective with counter-clockwise triangles and its UV area
/// equal to its surface area (chart-space metres).
std::vector<ChartUV> parameterize_chart(const Surface& surface, int mesh, const std::vector<int>& faces,
                                        const ParameterizeOptions& options, ParameterizeStats& stats);

}  // namespace lm::atlas
