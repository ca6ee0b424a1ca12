#include "warp/remap.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "warp/refine.h"

namespace lm::warp {
namespace {

using scene::MatrixX2d;

std::vector<check::UvMesh> lightmap_views(const scene::Scene& s) {
  std::vector<check::UvMesh> views(s.meshes.size());
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    if (s.meshes[i].has_lightmap_uvs()) views[i] = check::UvMesh{&s.meshes[i].UV1, &s.meshes[i].F, nullptr};
  }
  return views;
}

MatrixX2d mapped(const WarpGrid& warp, const MatrixX2d& uv) {
  MatrixX2d out(uv.rows(), 2);
  tbb::parallel_for(Eigen::Index(0), uv.rows(), [&](Eigen::Index v) {
    out.row(v) = warp.map(uv.row(v).transpose()).transpose();
  });
  return out;
}

double area(const MatrixX2d& uv, const scene::MatrixX3i& F, Eigen::Index f) {
  const Eigen::Vector2d a = uv.row(F(f, 0)), b = uv.row(F(f, 1)), c = uv.row(F(f, 2));
  return 0.5 * std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

DensityChange density_change(const scene::Scene& s, const std::vector<MatrixX2d>& old) {
  std::vector<double> ratios;
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    const scene::Mesh& m = s.meshes[i];
    if (!m.has_lightmap_uvs()) continue;
    for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
      const double before = area(old[i], m.F, f);
      if (before > 0) ratios.push_back(area(m.UV1, m.F, f) / before);
    }
  }
  DensityChange d;
  if (ratios.empty()) return d;
  const auto mid = ratios.begin() + std::ptrdiff_t(ratios.size() / 2);
  std::nth_element(ratios.begin(), mid, ratios.end());
  d.median = *mid;
  const auto [lo, hi] = std::minmax_element(ratios.begin(), ratios.end());
  d.min = *lo;
  d.max = *hi;
  return d;
}

// The vertices of every triangle the check named, per mesh.
std::vector<std::vector<char>> offending_vertices(const scene::Scene& s, const check::CheckReport& r) {
  std::vector<std::vector<char>> marks(s.meshes.size());
  auto mark = [&](const check::TriangleRef& t) {
    auto& m = marks[std::size_t(t.mesh)];
    const scene::Mesh& mesh = s.meshes[std::size_t(t.mesh)];
    if (m.empty()) m.assign(std::size_t(mesh.V.rows()), 0);
    for (int k = 0; k < 3; ++k) m[std::size_t(mesh.F(t.triangle, k))] = 1;
  };
  for (const auto* list : {&r.flipped, &r.degenerate, &r.outside}) {
    for (const auto& t : *list) mark(t);
  }
  for (const auto* list : {&r.overlapping, &r.too_close}) {
    for (const auto& p : *list) {
      mark(p.a);
      mark(p.b);
    }
  }
  return marks;
}

// Rounds of splitting the triangles the check names.
constexpr int kValidationRounds = 6;

// Per mesh, the triangles that more splits can mend: flipped, degenerate and
// overlapping ones (a squeezed gutter or a UV outside [0, 1] they cannot).
std::vector<std::vector<int>> failing_triangles(const scene::Scene& s, const check::CheckReport& r) {
  std::vector<std::vector<int>> faces(s.meshes.size());
  for (const auto* list : {&r.flipped, &r.degenerate}) {
    for (const auto& t : *list) faces[std::size_t(t.mesh)].push_back(t.triangle);
  }
  for (const auto& p : r.overlapping) {
    faces[std::size_t(p.a.mesh)].push_back(p.a.triangle);
    faces[std::size_t(p.b.mesh)].push_back(p.b.triangle);
  }
  for (auto& f : faces) {
    std::sort(f.begin(), f.end());
    f.erase(std::unique(f.begin(), f.end()), f.end());
  }
  return faces;
}

// --no-refine: each round halves the warp at the vertices of the triangles
// that fail, down to none (the old layout there), until the layout validates.
check::CheckReport damp_until_valid(scene::Scene& s, const std::vector<MatrixX2d>& old, const RemapOptions& options,
                                    const check::CheckOptions& check_options, RemapReport& report) {
  std::vector<MatrixX2d> target(s.meshes.size());
  std::vector<std::vector<double>> alpha(s.meshes.size());
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    if (!s.meshes[i].has_lightmap_uvs()) continue;
    target[i] = s.meshes[i].UV1;
    alpha[i].assign(std::size_t(s.meshes[i].V.rows()), 1.0);
  }
  check::CheckReport r = check::check_layout(lightmap_views(s), check_options);
  for (int round = 0; round < options.max_damping_rounds && !r.is_valid(); ++round) {
    const auto marks = offending_vertices(s, r);
    bool changed = false;
    for (std::size_t i = 0; i < marks.size(); ++i) {
      for (std::size_t v = 0; v < marks[i].size(); ++v) {
        double& a = alpha[i][v];
        if (!marks[i][v] || a == 0.0) continue;
        if (a == 1.0) ++report.vertices_damped;
        a = a <= 1.0 / 32 ? 0.0 : 0.5 * a;
        const auto row = Eigen::Index(v);
        s.meshes[i].UV1.row(row) =
            a == 0.0 ? old[i].row(row) : (old[i].row(row) + a * (target[i].row(row) - old[i].row(row))).eval();
        report.min_damping = std::min(report.min_damping, a);
        changed = true;
      }
    }
    if (!changed) break;  // the failing triangles are back at the old layout
    ++report.damping_rounds;
    r = check::check_layout(lightmap_views(s), check_options);
  }
  return r;
}

}  // namespace

RemapResult remap_scene(const scene::Scene& scene, const WarpGrid& warp, const RemapOptions& options) {
  RemapResult result;
  result.scene = scene;
  scene::Scene& s = result.scene;
  RemapReport& report = result.report;
  report.refine = options.refine;
  report.tolerance = options.tolerance;
  report.width = warp.width;
  report.height = warp.height;
  report.padding = scene.atlas.padding;
  report.max_displacement_texels = max_displacement_texels(warp);

  std::vector<MatrixX2d> old(s.meshes.size());
  RefineOptions refine_options;
  refine_options.tolerance = options.tolerance;
  refine_options.max_rounds = options.max_refine_rounds;
  std::size_t input_triangles = 0;
  for (const scene::Mesh& mesh : scene.meshes) input_triangles += std::size_t(mesh.F.rows());
  // Refinement stops growing past 64× the input (and 4M more): a warp that
  // needs more is rejected by the validation instead of filling the memory.
  refine_options.max_triangles = 64 * input_triangles + (std::size_t(1) << 22);
  // Refines mesh i (its UV1 the old layout), then maps it.
  auto refine_and_map = [&](std::size_t i, const std::vector<int>& forced) {
    scene::Mesh& mesh = s.meshes[i];
    if (options.refine) {
      RefineResult refined = refine_for_warp(mesh, warp, refine_options, forced);
      if (refined.splits > 0) mesh = std::move(refined.mesh);
      report.refine_rounds += refined.rounds;
    }
    old[i] = mesh.UV1;
    mesh.UV1 = mapped(warp, mesh.UV1);
  };
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    report.vertices_in += std::size_t(s.meshes[i].V.rows());
    report.triangles_in += std::size_t(s.meshes[i].F.rows());
    if (!s.meshes[i].has_lightmap_uvs()) continue;
    ++report.meshes_remapped;
    refine_and_map(i, {});
  }

  check::CheckOptions check_options;
  check_options.width = warp.width;
  check_options.height = warp.height;
  check_options.padding = scene.atlas.padding;
  if (options.refine) {
    report.validation = check::check_layout(lightmap_views(s), check_options);
    // Triangles the check still names (flipped, folded over a neighbour) split
    // all their edges; the warp is a bijection, so fine enough triangles follow it.
    for (int round = 0; round < kValidationRounds && !report.validation.is_valid(); ++round) {
      const auto forced = failing_triangles(s, report.validation);
      bool any = false;
      for (std::size_t i = 0; i < forced.size(); ++i) {
        if (forced[i].empty()) continue;
        any = true;
        s.meshes[i].UV1 = old[i];
        refine_and_map(i, forced[i]);
      }
      if (!any) break;
      report.validation = check::check_layout(lightmap_views(s), check_options);
    }
  } else {
    report.validation = damp_until_valid(s, old, options, check_options, report);
  }
  for (const scene::Mesh& mesh : s.meshes) {
    report.vertices_out += std::size_t(mesh.V.rows());
    report.triangles_out += std::size_t(mesh.F.rows());
  }
  report.triangles_added = report.triangles_out - report.triangles_in;
  if (!report.validation.is_valid()) {
    const check::CheckReport input = check::check_layout(lightmap_views(scene), check_options);
    std::string message = "remapped lightmap layout fails validation: " + report.validation.describe();
    if (!input.is_valid()) message += " (the input layout already fails: " + input.describe() + ")";
    throw Error(scene.source_path, message);
  }
  report.density = density_change(s, old);
  return result;
}

std::string report_json(const RemapReport& r) {
  using nlohmann::json;
  const check::CheckReport& v = r.validation;
  json j;
  j["vertices"] = {{"in", r.vertices_in}, {"out", r.vertices_out}};
  j["triangles"] = {{"in", r.triangles_in}, {"out", r.triangles_out}, {"added", r.triangles_added}};
  j["meshes_remapped"] = r.meshes_remapped;
  j["refine"] = {{"enabled", r.refine}, {"tolerance_texels", r.tolerance}, {"rounds", r.refine_rounds}};
  j["damping"] = {{"rounds", r.damping_rounds}, {"vertices_damped", r.vertices_damped}, {"min_factor", r.min_damping}};
  j["warp"] = {{"width", r.width}, {"height", r.height}, {"max_displacement_texels", r.max_displacement_texels}};
  j["texel_density_change"] = {{"min", r.density.min}, {"median", r.density.median}, {"max", r.density.max}};
  j["validation"] = {{"valid", v.is_valid()},
                     {"triangles", v.triangle_count},
                     {"charts", v.chart_count},
                     {"padding_texels", r.padding},
                     {"flipped", v.flipped.size()},
                     {"zero_area", v.degenerate.size()},
                     {"outside_unit_square", v.outside.size()},
                     {"overlapping_pairs", v.overlapping.size()},
                     {"too_close_pairs", v.too_close.size()}};
  return j.dump(2) + "\n";
}

}  // namespace lm::warp
