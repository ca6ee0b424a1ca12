#include "atlas/stored_layout.h"

#include <algorithm>
#include <cmath>

#include "core/float_store.h"

namespace lm::atlas {

void round_as_stored(std::vector<ChartUV>& charts) {
  for (ChartUV& c : charts)
    for (Eigen::Vector2d& uv : c.uv) uv = stored_as_float(uv);
}

check::CheckReport check_charts(const std::vector<ChartUV>& charts, int resolution, double padding, int page) {
  std::vector<check::UvMatrix> uv(charts.size());
  std::vector<check::IndexMatrix> F(charts.size());
  std::vector<std::vector<int>> one_chart(charts.size());
  std::vector<check::UvMesh> meshes(charts.size());
  for (size_t c = 0; c < charts.size(); ++c) {
    uv[c].resize(Eigen::Index(charts[c].uv.size()), 2);
    for (size_t v = 0; v < charts[c].uv.size(); ++v) uv[c].row(Eigen::Index(v)) = charts[c].uv[v].transpose();
    F[c].resize(Eigen::Index(charts[c].tri.size()), 3);
    for (size_t t = 0; t < charts[c].tri.size(); ++t)
      F[c].row(Eigen::Index(t)) << charts[c].tri[t][0], charts[c].tri[t][1], charts[c].tri[t][2];
    one_chart[c].assign(charts[c].tri.size(), 0);
    if (charts[c].page == page) meshes[c] = {&uv[c], &F[c], &one_chart[c]};
  }
  check::CheckOptions options;
  options.width = options.height = resolution;
  options.padding = padding;
  options.orientation = check::Orientation::CounterClockwise;
  return check::check_layout(meshes, options);
}

std::vector<std::vector<int>> triangles_to_leave_out(const std::vector<ChartUV>& charts,
                                                     const check::CheckReport& report) {
  std::vector<std::vector<int>> out(charts.size());
  for (const auto* list : {&report.flipped, &report.degenerate})
    for (const check::TriangleRef& t : *list) out[size_t(t.mesh)].push_back(t.triangle);
  auto uv_area = [&](const check::TriangleRef& t) {
    const ChartUV& c = charts[size_t(t.mesh)];
    const auto& tri = c.tri[size_t(t.triangle)];
    const Eigen::Vector2d e1 = c.uv[tri[1]] - c.uv[tri[0]], e2 = c.uv[tri[2]] - c.uv[tri[0]];
    return std::abs(e1.x() * e2.y() - e1.y() * e2.x());
  };
  auto listed = [&](const check::TriangleRef& t) {
    const auto& list = out[size_t(t.mesh)];
    return std::find(list.begin(), list.end(), t.triangle) != list.end();
  };
  std::vector<check::TriangleRef> smaller;
  for (const check::TrianglePair& p : report.overlapping) {
    // Between charts the padding rules overlaps out (the caller's check reports any);
    // with a flipped or zero-area triangle, leaving that one out settles it.
    if (p.a.mesh != p.b.mesh || listed(p.a) || listed(p.b)) continue;
    smaller.push_back(uv_area(p.b) < uv_area(p.a) ? p.b : p.a);
  }
  for (const check::TriangleRef& t : smaller) out[size_t(t.mesh)].push_back(t.triangle);
  for (auto& list : out) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return out;
}

}  // namespace lm::atlas
