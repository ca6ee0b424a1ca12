// Test helpers: the exact layout check (libs/check) on packed charts and on
// unwrapped scenes.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "atlas/chart_uv.h"
#include "check/layout_check.h"
#include "check/scene_layout.h"
#include "scene/scene.h"

namespace lm::atlas::test {

/// Every chart as its own mesh (charts of different meshes are different charts).
inline check::CheckReport check_charts(const std::vector<ChartUV>& charts, int resolution, int padding) {
  std::vector<check::UvMatrix> uv(charts.size());
  std::vector<check::IndexMatrix> F(charts.size());
  std::vector<check::UvMesh> meshes;
  for (size_t c = 0; c < charts.size(); ++c) {
    uv[c].resize(Eigen::Index(charts[c].uv.size()), 2);
    for (size_t v = 0; v < charts[c].uv.size(); ++v) uv[c].row(Eigen::Index(v)) = charts[c].uv[v].transpose();
    F[c].resize(Eigen::Index(charts[c].tri.size()), 3);
    for (size_t t = 0; t < charts[c].tri.size(); ++t)
      F[c].row(Eigen::Index(t)) << charts[c].tri[t][0], charts[c].tri[t][1], charts[c].tri[t][2];
  }
  for (size_t c = 0; c < charts.size(); ++c) meshes.push_back({&uv[c], &F[c], nullptr});
  check::CheckOptions options;
  options.width = options.height = resolution;
  options.padding = padding;
  options.orientation = check::Orientation::CounterClockwise;
  return check::check_layout(meshes, options);
}

/// Charts of a mesh as UV space sees them: triangles connected through
/// vertices equal in position and lightmap UV (a mesh may keep two vertices
/// at one point, e.g. for two normals, that still move together).
inline std::vector<int> uv_charts(const scene::Mesh& m) {
  std::map<std::array<double, 5>, int> weld;
  std::vector<int> welded(m.V.rows());
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    welded[v] = weld.emplace(std::array<double, 5>{m.V(v, 0), m.V(v, 1), m.V(v, 2), m.UV1(v, 0), m.UV1(v, 1)},
                             int(weld.size()))
                    .first->second;
  check::IndexMatrix F(m.F.rows(), 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) F(f, k) = welded[m.F(f, k)];
  return check::connected_charts(F, Eigen::Index(weld.size()));
}

/// The scene's lightmap layout as recorded by unwrap (resolution, padding).
inline check::CheckReport check_scene(const scene::Scene& scene) {
  check::CheckOptions options = check::atlas_check_options(scene.atlas);
  options.orientation = check::Orientation::ChartMajority;
  std::vector<check::UvMesh> layout = check::lightmap_layout(scene);
  std::vector<std::vector<int>> charts(scene.meshes.size());
  for (size_t i = 0; i < layout.size(); ++i)
    if (layout[i].UV) {
      charts[i] = uv_charts(scene.meshes[i]);
      layout[i].charts = &charts[i];
    }
  return check::check_layout(layout, options);
}

}  // namespace lm::atlas::test
