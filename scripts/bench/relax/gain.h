// The transition gain of docs/relax.md §5, shared by the relax benchmarks:
// the cells whose energy is in the top 5 %, the area of every cell of a
// warp, and medians.
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "relax/relax.h"

namespace lm::relax::bench {

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

inline double mean_energy(const lm::relax::Gradient& g, std::size_t c) {
  return (g.north[c] + g.east[c] + g.south[c] + g.west[c]) / 4.0;
}

/// 1 for the chart cells whose energy is in the top 5%.
inline std::vector<std::uint8_t> top_cells(const lm::relax::Gradient& g) {
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t c = 0; c < g.chart.size(); ++c)
    if (g.chart[c]) order.push_back({mean_energy(g, c), c});
  std::sort(order.begin(), order.end());
  std::vector<std::uint8_t> top(g.chart.size(), 0);
  for (std::size_t k = order.size() * 95 / 100; k < order.size(); ++k) top[order[k].second] = 1;
  return top;
}

/// Area in texels of every cell of the warp.
inline std::vector<double> cell_areas(const lm::relax::RelaxResult& r) {
  const int W = r.width, H = r.height;
  auto at = [&](const std::vector<double>& w, int i, int j, int scale) {
    return w[std::size_t(j) * std::size_t(W + 1) + std::size_t(i)] * scale;
  };
  std::vector<double> areas(std::size_t(W) * std::size_t(H));
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const double dx02 = at(r.u, i + 1, j + 1, W) - at(r.u, i, j, W), dy02 = at(r.v, i + 1, j + 1, H) - at(r.v, i, j, H);
      const double dx13 = at(r.u, i, j + 1, W) - at(r.u, i + 1, j, W), dy13 = at(r.v, i, j + 1, H) - at(r.v, i + 1, j, H);
      areas[std::size_t(j) * std::size_t(W) + std::size_t(i)] = 0.5 * (dx02 * dy13 - dy02 * dx13);
    }
  return areas;
}

/// The median area (texels) of the top-5 % cells after relaxation (1 before).
inline double top_gain(const lm::relax::Gradient& g, const lm::relax::RelaxResult& r) {
  const std::vector<std::uint8_t> top = top_cells(g);
  const std::vector<double> areas = cell_areas(r);
  std::vector<double> a_top;
  for (std::size_t c = 0; c < areas.size(); ++c)
    if (top[c]) a_top.push_back(areas[c]);
  return median(a_top);
}

}  // namespace lm::relax::bench
