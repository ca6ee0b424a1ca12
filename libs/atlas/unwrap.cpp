#include "atlas/unwrap.h"

#include <chrono>
#include <map>

#include <tbb/parallel_for.h>

#include "atlas/keep_uv.h"
#include "atlas/stored_layout.h"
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
    r.triangles.add(surfaces[i].counts);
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
    r.triangles.add(kept.counts);
    r.receiver_triangles += int(scene.meshes[m].triangle_count());
    for (auto& c : kept.charts) charts.push_back(std::move(c));
  }
  return charts;
}

// Packs the charts (chart space) and rounds their atlas UVs as the file
// stores them. Triangles the stored layout cannot keep (stored_layout.h:
// thinner than a float step of the atlas) are left out, their charts split
// into the pieces that stay connected, and the rest is packed again, so the
// layout returned is the one written and it passes the check.
std::vector<ChartUV> pack_as_stored(std::vector<ChartUV> charts, const PackOptions& o, UnwrapReport& r) {
  for (;;) {
    if (charts.empty()) throw Error("every receiver triangle is thinner than the atlas resolves");
    std::vector<ChartUV> packed = charts;
    const PackResult p = pack_charts(packed, o);
    r.texels_per_unit = p.texels_per_unit;
    r.pack_attempts += p.attempts;
    r.pages = p.pages;
    r.shrunk_charts = p.shrunk_charts;
    r.least_density = p.least_density;
    round_as_stored(packed);
    // The packer keeps the padding exactly (raster.h): checked without the slack the check allows.
    std::vector<std::vector<int>> left_out(charts.size());
    std::string failure;
    for (int page = 0; page < p.pages; ++page) {
      const check::CheckReport check = check_charts(packed, o.resolution, o.padding + check::kPaddingSlack, page);
      if (check.is_valid()) continue;
      failure = check.describe();
      const std::vector<std::vector<int>> on_page = triangles_to_leave_out(packed, check);
      for (size_t i = 0; i < charts.size(); ++i) left_out[i].insert(left_out[i].end(), on_page[i].begin(), on_page[i].end());
    }
    if (failure.empty()) return packed;
    std::vector<ChartUV> kept;
    int removed = 0;
    for (size_t i = 0; i < charts.size(); ++i) {
      if (left_out[i].empty()) {
        kept.push_back(std::move(charts[i]));
        continue;
      }
      removed += int(left_out[i].size());
      for (ChartUV& piece : without_triangles(charts[i], left_out[i])) kept.push_back(std::move(piece));
    }
    if (removed == 0) throw Error("internal error: the packed layout fails its check: " + failure);
    r.triangles.sliver_in_uv += removed;
    charts = std::move(kept);
  }
}

// Splits the vertices of a mesh at seams: vertex v in chart c becomes its
// own vertex (v, c), every attribute copied, with the chart's atlas UV. The
// charts are on one page, the mesh's.
// Faces in no chart (left out: triangle_kinds.h, or too thin for float32
// UVs) are not written: they cover no surface of their own, and degenerate
// UVs would fail the layout check.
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
  if (!charts.empty()) out.lightmap_page = charts.front()->page;
  out.UV1.resize(Eigen::Index(uv.size()), 2);
  for (size_t v = 0; v < uv.size(); ++v) out.UV1.row(Eigen::Index(v)) = uv[v].transpose();
  return out;
}

// The meshes with their lightmap UVs: a receiver split at its seams, one
// mesh per page its charts are on (the first in its place, the others
// appended and named after their page: a primitive is drawn with one
// lightmap), emitters without TEXCOORD_1.
std::vector<scene::Mesh> meshes_with_lightmap_uvs(const scene::Scene& scene, const std::vector<ChartUV>& charts) {
  std::vector<std::map<int, std::vector<const ChartUV*>>> by_mesh_page(scene.meshes.size());
  for (const ChartUV& c : charts) by_mesh_page[c.mesh][c.page].push_back(&c);
  std::vector<std::vector<scene::Mesh>> pieces(scene.meshes.size());
  tbb::parallel_for(size_t(0), scene.meshes.size(), [&](size_t m) {
    const scene::Mesh& mesh = scene.meshes[m];
    // A receiver every triangle of which was left out keeps none: degenerate UVs are never written.
    if (scene.is_receiver(mesh) && mesh.triangle_count() > 0 && by_mesh_page[m].empty())
      pieces[m].push_back(split_at_seams(mesh, {}));
    for (const auto& [page, on_page] : by_mesh_page[m]) {
      pieces[m].push_back(split_at_seams(mesh, on_page));
      // The pieces after the first become primitives of their own: named apart in files and messages.
      if (pieces[m].size() > 1) pieces[m].back().name += " (lightmap page " + std::to_string(page) + ")";
    }
    if (!scene.is_receiver(mesh) || mesh.triangle_count() == 0) {
      pieces[m].push_back(mesh);
      if (!scene.is_receiver(mesh)) pieces[m].back().UV1.resize(0, 2);
    }
  });
  std::vector<scene::Mesh> meshes;
  for (auto& p : pieces) meshes.push_back(std::move(p.front()));
  for (auto& p : pieces)
    for (std::size_t k = 1; k < p.size(); ++k) meshes.push_back(std::move(p[k]));
  return meshes;
}

}  // namespace

UnwrapResult unwrap(const scene::Scene& scene, const UnwrapOptions& o) {
  const auto start = Clock::now();
  UnwrapResult result;
  UnwrapReport& r = result.report;
  r.resolution = o.pack.resolution;
  r.padding = o.pack.padding;
  std::vector<ChartUV> charts = o.keep_uv ? kept_charts(scene, r) : chart_and_map(scene, o, r);
  if (r.receiver_triangles == 0) throw Error("no receiver triangles to unwrap");
  if (charts.empty())
    throw Error("all " + std::to_string(r.receiver_triangles) + " receiver triangles are degenerate (zero-area: " +
                std::to_string(r.triangles.zero_area) + ", slivers: " + std::to_string(r.triangles.sliver) + ")");
  const auto pack_start = Clock::now();
  result.charts = pack_as_stored(std::move(charts), o.pack, r);
  r.charts = int(result.charts.size());
  r.seconds_pack = seconds_since(pack_start);

  result.scene = scene;
  result.scene.meshes = meshes_with_lightmap_uvs(scene, result.charts);
  result.scene.atlas.resolution = o.pack.resolution;
  result.scene.atlas.padding = o.pack.padding;
  result.scene.atlas.texels_per_unit = r.texels_per_unit;
  result.scene.atlas.pages = r.pages;
  r.seconds_total = seconds_since(start);
  measure_atlas(result.charts, r);
  return result;
}

}  // namespace lm::atlas
