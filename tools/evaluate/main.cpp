// evaluate: the error of a baked lightmap against reference irradiance
// computed directly from the scene's lights, at N points spread by area over
// its receivers, overall and at light/shadow transitions, with the texel
// density of the layout there and, for a second layout, the ratios
// (docs/evaluate.md).
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/page_files.h"
#include "cli/run_tool.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "evaluate/evaluate.h"
#include "evaluate/report.h"
#include "scene/scene_io.h"
#include "warp/lightmap_pages.h"

namespace {

struct Args {
  std::string scene, mesh, json, csv;
  std::vector<std::string> lightmaps, warps;  ///< one per page of the layout
  std::vector<std::string> compare;           ///< MESH [LIGHTMAP...]
  std::vector<std::string> compare_warps;
  lm::evaluate::EvaluateOptions options;
};

// A layout read from disk: its mesh and, when given, a lightmap (and warp map) per page.
struct LoadedLayout {
  std::string mesh_path;
  lm::scene::Scene mesh;
  std::vector<lm::warp::LightmapPageFile> pages;  ///< empty: density only
};

// The layout at `mesh_path` with one lightmap (and warp map, if any) per page,
// `lightmap_option` naming where the lightmaps were given.
LoadedLayout load_layout(const std::string& mesh_path, const std::vector<std::string>& lightmap_paths,
                         const std::vector<std::string>& warp_paths, const std::string& lightmap_option) {
  LoadedLayout layout{mesh_path, lm::scene::read_scene(mesh_path), {}};
  if (lightmap_paths.empty()) return layout;
  lm::cli::require_file_per_page(mesh_path, layout.mesh.atlas.pages, lightmap_option, lightmap_paths.size());
  layout.pages = lm::warp::read_lightmap_pages(lightmap_paths, warp_paths);
  return layout;
}

// The layout's pages; without lightmaps, each `size` texels for the density.
lm::evaluate::LayoutInput input_of(const LoadedLayout& layout, const lm::evaluate::PageSize& size) {
  lm::evaluate::LayoutInput in{&layout.mesh, layout.mesh_path, {}};
  in.pages.assign(std::size_t(layout.mesh.atlas.pages), {nullptr, "", {size.width, size.height, nullptr}});
  for (std::size_t k = 0; k < layout.pages.size(); ++k) {
    const lm::warp::LightmapPageFile& page = layout.pages[k];
    in.pages[k] = {&page.lightmap, page.path,
                   {page.lightmap.width, page.lightmap.height, page.warp ? &*page.warp : nullptr}};
  }
  return in;
}

// Counts the command line alone shows are wrong (exit 2): a warp map per lightmap, or none.
void check_file_counts(const Args& args) {
  lm::cli::require_file_count("--warp", args.warps.size(), args.lightmaps.size(), "lightmaps", /*optional=*/true);
  const std::size_t compare_lightmaps = args.compare.empty() ? 0 : args.compare.size() - 1;
  lm::cli::require_file_count("--compare-warp", args.compare_warps.size(), compare_lightmaps, "--compare lightmaps",
                              /*optional=*/true);
}

void warn_far_points(const lm::evaluate::Evaluation& ev) {
  for (const lm::evaluate::LayoutResult& layout : ev.layouts) {
    if (layout.far_points == 0) continue;
    char text[160];
    std::snprintf(text, sizeof text, ": %d of %zu points lie off its surface (up to %.3g m); is it the same scene?",
                  layout.far_points, ev.points.size(), layout.max_distance);
    lm::cli::warn(layout.mesh_path + text);
  }
}

void run_evaluate(const Args& args) {
  const lm::scene::Scene scene = lm::scene::read_scene(args.scene);
  const LoadedLayout main = load_layout(args.mesh, args.lightmaps, args.warps, "lightmap");
  std::vector<lm::evaluate::LayoutInput> inputs{input_of(main, {})};

  LoadedLayout other;
  if (!args.compare.empty()) {
    other = load_layout(args.compare[0], {args.compare.begin() + 1, args.compare.end()}, args.compare_warps,
                        "--compare");
    // Without its lightmaps, a layout's density is taken at its recorded atlas size (else the first map's).
    const int size = other.mesh.atlas.resolution;
    const lm::Image& first = main.pages[0].lightmap;
    inputs.push_back(input_of(other, size > 0 ? lm::evaluate::PageSize{size, size}
                                              : lm::evaluate::PageSize{first.width, first.height}));
  }
  if (scene.lights.empty() && lm::evaluate::area_lights(scene).empty()) {
    lm::cli::warn(args.scene + ": the scene has no lights; the reference irradiance is 0 everywhere");
  }
  const lm::evaluate::Evaluation ev = lm::evaluate::evaluate(scene, args.scene, inputs, args.options);
  warn_far_points(ev);
  if (!args.json.empty()) lm::write_file_bytes(args.json, lm::evaluate::format_json(ev));
  if (!args.csv.empty()) lm::write_file_bytes(args.csv, lm::evaluate::format_csv(ev));
  // JSON or CSV on standard output replaces the table, so the output stays parseable.
  if (args.json != "-" && args.csv != "-") std::fputs(lm::evaluate::format_table(ev).c_str(), stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Measures a baked lightmap against reference irradiance computed directly from the scene's lights "
               "(RMSE, relative RMSE, mean and 99th-percentile error, overall and at light/shadow transitions) and "
               "the layout's texel density there; with --compare, the ratios between two layouts.\n"
               "Example: evaluate scenes/hard_shadow.gltf adaptive.gltf adaptive.exr "
               "--compare standard.gltf standard.exr --json result.json"};
  Args args;
  app.add_option("scene", args.scene, "The scene (.gltf/.glb): receivers, lights, occluders")->required();
  app.add_option("mesh", args.mesh, "The layout: the scene's receivers with lightmap UVs (TEXCOORD_1)")
      ->required();
  app.add_option("lightmap", args.lightmaps,
                 "The lightmap EXRs baked on that layout (R, G, B in lux), one per lightmap page in page order")
      ->required();
  app.add_option("--points", args.options.points, "N: points spread by area over the scene's receivers")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  app.add_option("--reference-samples", args.options.reference.area_samples,
                 "K: stratified shadow rays per emissive triangle per point")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  app.add_option("--transition-radius", args.options.reference.transition_radius,
                 "Metres around a point within which a change of visibility makes it a transition point "
                 "(0 = 0.5 % of the scene's bounding-box diagonal)")
      ->check(CLI::Range(0.0, 1e30))
      ->capture_default_str();
  app.add_option("--seed", args.options.reference.seed, "Random seed of the points and samples")
      ->capture_default_str();
  app.add_option("--worst", args.options.worst,
                 "In the JSON, the N points of largest error per layout with the texels their values came from")
      ->check(CLI::Range(0, 100000000))
      ->capture_default_str();
  app.add_option("--json", args.json, "Also write the results as JSON to FILE ('-' = standard output)");
  app.add_option("--csv", args.csv, "Write one row per point (position, reference, values, errors, densities) "
                                     "to FILE ('-' = standard output)");
  app.add_option("--warp", args.warps,
                 "The warp map the lightmap is read through (relax's EXR), as a shader does; repeated, one per page")
      ->allow_extra_args(false);
  app.add_option("--compare-warp", args.compare_warps,
                 "The warp map of the --compare layout's lightmap; repeated, one per page")
      ->allow_extra_args(false);
  app.add_option("--compare,--compare-layout", args.compare,
                 "A second layout MESH [LIGHTMAP...]: its errors and density, and first / second ratios; its "
                 "lightmaps one per page, or none for its density alone")
      ->expected(1, 1 + lm::scene::kMaxLightmapPages);
  app.callback([&] { check_file_counts(args); });
  return lm::cli::run_tool(app, argc, argv, [&] { run_evaluate(args); });
}
