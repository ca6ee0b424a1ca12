#include "atlas/unwrap.h"

#include <chrono>
#include <map>

#include <tbb/parallel_for.h>

#include "atlas/keep_uv.h"
#include "atlas/surface.h"
#include "core/error.h"
#include "scene/openmesh_mesh.h"

namespace lm::atlas {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Charts of every receiver mesh, parameterized; per-chart work runs in parallel into fixed slots.
std::vector<ChartUV> chart_and_map(const scene::Scene& scene, const UnwrapOptions& o, UnwrapReport& r) {
  const auto start = Clock::now();
  std::vector<int> receivers;
  for (size_t m = 0; m < scene.meshes.size(); ++m)
    if (scene.is_receiver(scene.meshes[m]) && scene.meshes[m].triangle_count() > 0) receivers.push_back(int(m));
  silence_openmesh();
  std::vector<Surface> surfaces(receivers.size());
  std::vector<std::vector<std::vector<int>>> grown(receivers.size());
  tbb::parallel_for(size_t(0), receivers.size(), [&](size_t i) {
    surfaces[i] = build_surface(scene.meshes[receivers[i]]);
    grown[i] = grow_charts(surfaces[i], o.charts);
  });
  struct Job {
    size_t surface;
    const std::vector<int>* faces;
  };
  std::vector<Job> jobs;
  for (size_t i = 0; i < receivers.size(); ++i) {
    r.degenerate_triangles += surfaces[i].degenerate_triangles;
    r.non_manifold_faces += surfaces[i].non_manifold_faces;
    r.receiver_triangles += int(scene.meshes[receivers[i]].triangle_count());
    for (const auto& faces : grown[i]) jobs.push_back({i, &faces});
  }
  r.seconds_charts = seconds_since(start);
  const auto mapped_start = Clock::now();
  std::vector<std::vector<ChartUV>> mapped(jobs.size());
  std::vector<ParameterizeStats> stats(jobs.size());
  tbb::parallel_for(size_t(0), jobs.size(), [&](size_t j) {
    mapped[j] = parameterize_chart(surfaces[jobs[j].surface], receivers[jobs[j].surface], *jobs[j].faces,
                                   o.parameterize, stats[j]);
  }, tbb::simple_partitioner());
  std::vector<ChartUV> charts;
  for (size_t j = 0; j < jobs.size(); ++j) {
    r.methods.add(stats[j]);
    for (auto& c : mapped[j]) charts.push_back(std::move(c));
  }
  r.seconds_parameterize = seconds_since(mapped_start);
  return charts;
}

std::vector<ChartUV> kept_charts(const scene::Scene& scene, UnwrapReport& r) {
  std::vector<ChartUV> charts;
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    if (!scene.is_receiver(scene.meshes[m]) || scene.meshes[m].triangle_count() == 0) continue;
    KeptCharts kept = charts_from_uvs(scene, int(m));
    r.degenerate_triangles += kept.degenerate_triangles;
    r.receiver_triangles += int(scene.meshes[m].triangle_count());
    for (auto& c : kept.charts) charts.push_back(std::move(c));
  }
  return charts;
}

// Splits the vertices of a mesh at seams: vertex v in chart c becomes its
// own vertex (v, c), every attribute copied, with the chart's atlas UV.
// Faces in no chart (degenerate, zero area) are left out of the mesh: they
// cover nothing, and a zero-area UV triangle would be a flipped one.
scene::Mesh split_at_seams(const scene::Mesh& mesh, const std::vector<const ChartUV*>& charts) {
  const Eigen::Index nf = mesh.triangle_count();
  std::vector<int> chart_of_face(nf, -1);
  std::vector<std::array<std::pair<int, Eigen::Vector2d>, 3>> corner_uv(nf);
  for (size_t c = 0; c < charts.size(); ++c)
    for (size_t i = 0; i < charts[c]->faces.size(); ++i) {
      const int f = charts[c]->faces[i];
      chart_of_face[f] = int(c);
      for (int k = 0; k < 3; ++k) corner_uv[f][k] = {charts[c]->corner_vertex[i][k], charts[c]->uv[charts[c]->tri[i][k]]};
    }
  std::map<std::pair<int, int>, int> index;
  std::vector<int> source;
  std::vector<Eigen::Vector2d> uv;
  scene::MatrixX3i F(nf, 3);
  Eigen::Index rows = 0;
  auto vertex = [&](int v, int key, const Eigen::Vector2d& p) {
    auto [it, added] = index.emplace(std::make_pair(v, key), int(source.size()));
    if (added) source.push_back(v), uv.push_back(p);
    return it->second;
  };
  for (Eigen::Index f = 0; f < nf; ++f) {
    if (chart_of_face[f] < 0) continue;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k);
      Eigen::Vector2d p = Eigen::Vector2d::Zero();
      for (const auto& [cv, cuv] : corner_uv[f])
        if (cv == v) p = cuv;
      F(rows, k) = vertex(v, chart_of_face[f], p);
    }
    ++rows;
  }
  F.conservativeResize(rows, 3);
  scene::Mesh out = scene::with_vertices_from(mesh, source, F);
  out.UV1.resize(Eigen::Index(uv.size()), 2);
  for (size_t v = 0; v < uv.size(); ++v) out.UV1.row(Eigen::Index(v)) = uv[v].transpose();
  return out;
}

}  // namespace

UnwrapResult unwrap(const scene::Scene& scene, const UnwrapOptions& o) {
  const auto start = Clock::now();
  UnwrapResult result;
  UnwrapReport& r = result.report;
  r.resolution = o.pack.resolution;
  r.padding = o.pack.padding;
  result.charts = o.keep_uv ? kept_charts(scene, r) : chart_and_map(scene, o, r);
  if (result.charts.empty()) throw Error("no receiver triangles to unwrap");
  r.charts = int(result.charts.size());
  const auto pack_start = Clock::now();
  const PackResult packed = pack_charts(result.charts, o.pack);
  r.texels_per_unit = packed.texels_per_unit;
  r.pack_attempts = packed.attempts;
  r.seconds_pack = seconds_since(pack_start);

  result.scene = scene;
  std::vector<std::vector<const ChartUV*>> by_mesh(scene.meshes.size());
  for (const ChartUV& c : result.charts) by_mesh[c.mesh].push_back(&c);
  tbb::parallel_for(size_t(0), scene.meshes.size(), [&](size_t m) {
    scene::Mesh& mesh = result.scene.meshes[m];
    if (!by_mesh[m].empty())
      mesh = split_at_seams(scene.meshes[m], by_mesh[m]);
    else if (!scene.is_receiver(mesh))
      mesh.UV1.resize(0, 2);
  });
  result.scene.atlas.resolution = o.pack.resolution;
  result.scene.atlas.padding = o.pack.padding;
  result.scene.atlas.texels_per_unit = packed.texels_per_unit;
  r.seconds_total = seconds_since(start);
  measure_atlas(result.charts, r);
  return result;
}

}  // namespace lm::atlas
