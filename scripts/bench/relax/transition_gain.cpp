// The transition gain of docs/relax.md: on a synthetic lightmap with shadow
// edges, the median cell area (texels) of the cells whose energy is in the
// top 5%, before (1) and after relaxation, and the median area of the other
// cells, for several stiffness contrasts (--gain) and transfer settings.
#include <algorithm>
#include <cstdio>
#include <vector>

#include "relax/relax.h"
#include "relax/synthetic.h"

namespace {

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main() {
  const int n = 256;
  for (bool charts : {false, true}) {
    const lm::relax::Gradient g = lm::relax::synthetic::shadow_edges(n, n, charts);
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t c = 0; c < g.chart.size(); ++c)
      if (g.chart[c]) order.push_back({(g.north[c] + g.east[c] + g.south[c] + g.west[c]) / 4.0, c});
    std::sort(order.begin(), order.end());
    std::vector<std::uint8_t> top(g.chart.size(), 0), flat(g.chart.size(), 0);
    for (std::size_t k = 0; k < order.size(); ++k) (k >= order.size() * 95 / 100 ? top : flat)[order[k].second] = 1;
    std::printf("%dx%d shadow edges%s\n", n, n, charts ? ", 4 charts + gutters + empty band" : "");
    std::printf("| gain | directional | top-5%% median area | other chart cells median | max area | steps |\n|---|---|---|---|---|---|\n");
    for (double gain : {2.0, 4.0, 8.0, 16.0, 32.0})
      for (bool directional : {false, true}) {
        lm::relax::RelaxOptions o;
        o.gain = gain;
        o.directional = directional;
        const lm::relax::RelaxResult r = lm::relax::relax(g, o);
        std::vector<double> a_top, a_flat;
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i) {
            auto at = [&](int a, int b, const std::vector<double>& w) { return w[std::size_t(b) * (n + 1) + std::size_t(a)] * n; };
            const double x0 = at(i, j, r.u), y0 = at(i, j, r.v), x1 = at(i + 1, j, r.u), y1 = at(i + 1, j, r.v);
            const double x2 = at(i + 1, j + 1, r.u), y2 = at(i + 1, j + 1, r.v), x3 = at(i, j + 1, r.u), y3 = at(i, j + 1, r.v);
            (void)x1, (void)y1, (void)x3, (void)y3;
            const double area = 0.5 * ((x2 - x0) * (y3 - y1) - (y2 - y0) * (x3 - x1));
            const std::size_t c = std::size_t(j) * n + std::size_t(i);
            if (top[c]) a_top.push_back(area);
            if (flat[c]) a_flat.push_back(area);
          }
        std::printf("| %g | %s | %.2f | %.2f | %.2f | %d |\n", gain, directional ? "yes" : "no", median(a_top), median(a_flat),
                    r.max_scale, r.steps);
      }
  }
}
