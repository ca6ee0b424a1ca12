// Packed charts as the output file stores them: atlas UVs rounded to
// float32 (glTF's type for TEXCOORD_1), checked exactly with the layout
// check that every later stage applies (libs/check). The packer keeps the
// padding through that rounding (raster.h, footprint_epsilon); what the
// rounding can still do is collapse or turn over a triangle thinner than a
// float step of the atlas, or push it across a neighbour of its chart.
#pragma once

#include <vector>

#include "atlas/chart_uv.h"
#include "check/layout_check.h"

namespace lm::atlas {

/// Rounds every atlas UV of `charts` to float32 in place.
void round_as_stored(std::vector<ChartUV>& charts);

/// The layout check of the packed charts on `page` of resolution² texels,
/// each chart a chart of its own (its triangles counter-clockwise), at least
/// `padding` texels between charts. A report's mesh index is the chart's
/// index, its triangle index one of the chart's `tri`.
check::CheckReport check_charts(const std::vector<ChartUV>& charts, int resolution, double padding, int page = 0);

/// Per chart, the triangles a check found that the chart cannot keep:
/// flipped or zero-area ones, and of two overlapping triangles of one chart
/// the one with the smaller UV area. Sorted, each once.
std::vector<std::vector<int>> triangles_to_leave_out(const std::vector<ChartUV>& charts,
                                                     const check::CheckReport& report);

}  // namespace lm::atlas
