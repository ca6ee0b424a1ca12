// remap: applies the warp that `relax` computed to the scene's lightmap UVs
// (docs/method.md §3 "New UVs"). Every vertex's TEXCOORD_1 goes through the
// warp once; where the warp bends triangles the mesh is refined (or, with
// --no-refine, the warp damped); the new layout is validated with exact
// predicates and only a valid one is written.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/run_tool.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "scene/scene_io.h"
#include "remap/remap.h"
#include "warp/warp_grid.h"

namespace {

struct Args {
  std::string mesh, warp, output, report;
  int page = 0;
  bool no_refine = false;
  std::optional<std::size_t> max_added_bytes;  ///< unset: lm::remap::default_added_bytes
  lm::remap::RemapOptions remap;
};

void add_options(CLI::App& app, Args& a) {
  app.add_option("mesh", a.mesh, "Scene with lightmap UVs (TEXCOORD_1), as written by unwrap")->required();
  app.add_option("warp", a.warp, "Warp EXR from relax ((W+1)x(H+1) nodes, channels u, v)")->required();
  app.add_option("-o,--output", a.output, "Output scene with the remapped lightmap UVs")->required();
  lm::cli::add_page_option(app, a.page);
  app.add_flag("--no-refine", a.no_refine,
               "Keep the triangles as they are; only damp the warp locally where the layout would not validate "
               "(by default the mesh is refined where the warp bends it, and damped only where splitting cannot help)");
  app.add_option("--tolerance", a.remap.tolerance,
                 "Texels a triangle's straight image may depart from the warp before it is refined")
      ->check(CLI::Range(1e-3, 1e3))
      ->capture_default_str();
  app.add_option("--max-added-bytes", a.max_added_bytes,
                 "Bytes refinement may add to the meshes (vertex stride x vertices + 4 x indices); past it the "
                 "warp is damped (default: a quarter of the atlas's RGBA16F lightmap bytes; 0 = no limit)");
  app.add_option("--report", a.report, "Write a JSON report (counts, texel density change, validation)");
}

void run_remap(Args& a) {
  lm::scene::Scene scene = lm::scene::read_scene(a.mesh);
  bool has_uvs = false;
  for (const auto& m : scene.meshes) has_uvs |= m.has_lightmap_uvs();
  if (!has_uvs)
    throw lm::Error(a.mesh, "no mesh has lightmap UVs (" + lm::scene::lightmap_uv_name(scene) + "): run unwrap first");
  // Only the page's meshes move; the others are written back as they are.
  lm::scene::select_page(scene, a.page, a.mesh);
  const int resolution = scene.atlas.resolution;
  if (resolution <= 0) lm::cli::warn(a.mesh + ": no atlas resolution recorded; taking the warp's, no gutter check");
  const lm::warp::WarpGrid warp = lm::warp::read_warp(a.warp, resolution, resolution);
  if (resolution > 0 && lm::warp::cell_texels(warp, resolution, resolution, a.warp) != 1)
    throw lm::Error(a.warp, "remap follows a warp of one cell per texel (relax --cell 1); this one has " +
                                std::to_string(resolution / warp.width) + " texels a cell");
  a.remap.refine = !a.no_refine;
  a.remap.max_added_bytes = a.max_added_bytes ? *a.max_added_bytes : lm::remap::default_added_bytes(resolution);
  const lm::remap::RemapResult result = lm::remap::remap_scene(scene, warp, a.remap);
  if (result.report.vertices_damped > 0) {
    lm::cli::warn("warp damped at " + std::to_string(result.report.vertices_damped) +
                  " vertices to keep the layout valid" +
                  (a.no_refine ? " (run without --no-refine to follow it instead)"
                               : " (charts closer than the padding, or triangles under an eighth of a texel that would turn over)"));
  }
  if (!result.report.kept_standard.empty()) {
    std::string names;
    for (const std::string& name : result.report.kept_standard) names += (names.empty() ? "" : ", ") + name;
    lm::cli::warn(std::to_string(result.report.kept_standard.size()) +
                  " meshes could not follow the warp validly and keep the standard layout: " + names);
  }
  lm::scene::write_scene(a.output, result.scene);
  if (!a.report.empty()) lm::write_file_bytes(a.report, lm::remap::report_json(result.report));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Apply a relaxed warp to a scene's lightmap UVs, refining where it bends triangles; "
               "the new layout is validated (no flip, overlap, UV outside [0, 1] or squeezed gutter).\n"
               "Example: remap scene.gltf warp.exr -o remapped.gltf --tolerance 0.5 --report remap.json"};
  Args args;
  add_options(app, args);
  return lm::cli::run_tool(app, argc, argv, [&] { run_remap(args); });
}
