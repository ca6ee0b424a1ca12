// compose: combine effect layers into the final lightmap, fill the gutter,
// blend UV seams, smooth, and write a half EXR plus an sRGB PNG preview.
#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/page_files.h"
#include "cli/run_tool.h"
#include "compose/dilate.h"
#include "compose/engine_scene.h"
#include "compose/layers.h"
#include "compose/preview.h"
#include "compose/seams.h"
#include "compose/smooth.h"
#include "compose/written_files.h"
#include "core/error.h"
#include "exr/exr_io.h"
#include "exr/png_io.h"
#include "scene/scene_io.h"
#include "warp/warp_grid.h"

namespace {

// Every option naming a lightmap or warp EXR takes one file per lightmap
// page, in page order (-o's count is the number of pages).
struct Args {
  std::vector<std::string> outputs, direct, indirect, ao, pngs, warps;
  std::string expression, seams, scene_out, glb, filter = "none", pixel_type = "half";
  int dilate = -1;  // -1: the scene's padding with --seams, else 2
  double exposure = 0.0;
  lm::compose::SeamOptions seam;
  lm::compose::SeamSearch search;
  bool is_angle_given = false;  // --seam-max-angle on the command line
};

int page_count(const Args& args) { return int(args.outputs.size()); }

// The layer options given, with their files (one per page).
std::vector<std::pair<std::string, const std::vector<std::string>*>> layer_options(const Args& args) {
  std::vector<std::pair<std::string, const std::vector<std::string>*>> given;
  for (const auto& [name, paths] : {std::pair{"direct", &args.direct}, {"indirect", &args.indirect}, {"ao", &args.ao}})
    if (!paths->empty()) given.emplace_back(name, paths);
  return given;
}

std::vector<lm::compose::Layer> read_layers(const Args& args, int page) {
  std::vector<lm::compose::Layer> layers;
  for (const auto& [name, paths] : layer_options(args)) {
    const std::string& path = (*paths)[std::size_t(page)];
    layers.push_back(lm::compose::make_layer(name, path, lm::exr::read_exr(path).image));
  }
  return layers;
}

// The formula over the layers given, warning about layers it leaves out.
lm::compose::Expression layer_expression(const Args& args) {
  std::vector<std::string> names;
  for (const auto& option : layer_options(args)) names.push_back(option.first);
  const std::string text = args.expression.empty() ? lm::compose::default_expression(names) : args.expression;
  lm::compose::Expression expression = lm::compose::Expression::parse(text, names);
  for (const std::string& name : names)
    if (std::find(expression.names().begin(), expression.names().end(), name) == expression.names().end())
      lm::cli::warn("layer \"" + name + "\" is not used by --expr \"" + text + "\"");
  return expression;
}

// The --seams scene (empty without it), with as many pages as -o names files.
lm::scene::Scene read_layout(const Args& args) {
  if (args.seams.empty()) return {};
  lm::scene::Scene scene = lm::scene::read_scene(args.seams);
  lm::cli::require_file_per_page(args.seams, scene.atlas.pages, "-o", args.outputs.size());
  return scene;
}

void warn_about_resolution(const Args& args, const lm::scene::Scene& scene, const lm::Image& image) {
  const int resolution = scene.atlas.resolution;
  if (resolution > 0 && (resolution != image.width || resolution != image.height))
    lm::cli::warn(args.seams + ": atlas resolution " + std::to_string(resolution) + " but the layers are " +
                  std::to_string(image.width) + "x" + std::to_string(image.height));
}

// Blends the UV seams of `scene`'s page in `image` and records what it did.
// The pipeline passes its layout as --seams on every run, and a boxy scene
// has only creases, which the default angle leaves alone: so "nothing to
// blend" is news only when the angle was asked for.
void blend_layout_seams(const Args& args, const lm::scene::Scene& scene, const lm::warp::WarpGrid* warp,
                        lm::Image& image, lm::exr::Attributes& attributes) {
  lm::compose::SeamSearch every_seam = args.search;
  every_seam.max_crease_deg = 180.0;
  std::vector<lm::compose::SeamEdge> seams = lm::compose::find_seams(scene, every_seam);
  const auto creases_begin = std::stable_partition(
      seams.begin(), seams.end(), [&](const lm::compose::SeamEdge& s) { return lm::compose::is_blended(s, args.search); });
  const std::size_t creases = std::size_t(seams.end() - creases_begin);
  seams.erase(creases_begin, seams.end());
  if (warp) seams = lm::compose::through_warp(seams, *warp, image.width, image.height);
  const lm::compose::SeamBlend blend = lm::compose::blend_seams(image, seams, args.seam);
  image = blend.image;
  char mismatch[64];
  std::snprintf(mismatch, sizeof mismatch, "%.6g -> %.6g", blend.report.mismatch_before, blend.report.mismatch_after);
  attributes["compose:seam_edges"] = std::to_string(blend.report.edges);
  attributes["compose:seam_creases"] = std::to_string(creases);
  attributes["compose:seam_mismatch"] = mismatch;
  if (seams.empty() && args.is_angle_given) {
    char angle[32];
    std::snprintf(angle, sizeof angle, "%g", args.search.max_crease_deg);
    const std::string page = page_count(args) > 1 ? " on lightmap page " + std::to_string(scene.page) : "";
    lm::cli::warn(args.seams + ": no UV seams" + page + " between faces meeting at " + angle + "° or less (" +
                  std::to_string(creases) + " sharper ones left alone; nothing to blend)");
  }
}

// Page `page` of the final lightmap: its layers combined, smoothed, the
// gutter filled and, with --seams (`scene` then on that page), its seams blended.
struct Page {
  lm::Image image;
  lm::exr::Attributes attributes;
  std::optional<lm::warp::WarpGrid> warp;
};

Page compose_page(const Args& args, int page, const lm::scene::Scene& scene, const lm::compose::Expression& expression) {
  using namespace lm::compose;
  const std::vector<Layer> layers = read_layers(args, page);
  std::vector<std::string> inputs;
  for (const Layer& layer : layers) inputs.push_back(layer.path);
  const Filter filter = args.filter == "box" ? Filter::Box : args.filter == "bilinear" ? Filter::Bilinear : Filter::None;
  Page out{smooth(combine_layers(layers, expression), filter), {}, std::nullopt};

  if (!args.seams.empty()) warn_about_resolution(args, scene, out.image), inputs.push_back(args.seams);
  if (!args.warps.empty()) {
    const std::string& path = args.warps[std::size_t(page)];
    out.warp = lm::warp::read_warp(path, out.image.width, out.image.height);
    inputs.push_back(path);
  }
  const int padding = scene.atlas.padding > 0 ? scene.atlas.padding : 2;
  const int dilation = args.dilate >= 0 ? args.dilate : padding;
  out.image = dilate(std::move(out.image), dilation);

  out.attributes = lm::cli::provenance("compose", inputs);
  if (page_count(args) > 1) out.attributes["compose:page"] = std::to_string(page);
  out.attributes["compose:expression"] = expression.to_string();
  out.attributes["compose:filter"] = filter_name(filter);
  out.attributes["compose:dilate"] = std::to_string(dilation);
  if (!args.seams.empty()) blend_layout_seams(args, scene, out.warp ? &*out.warp : nullptr, out.image, out.attributes);
  return out;
}

// The page's EXR and PNG preview; with a half EXR, `image` is clamped to
// the half range first, as the engine PNG made from it then is too.
void write_page(const Args& args, int page, lm::Image& image, const lm::exr::Attributes& attributes,
                lm::compose::WrittenFiles& written) {
  const bool is_half = args.pixel_type == "half";
  if (is_half)
    if (const std::size_t clamped = lm::compose::clamp_to_half_range(image))
      lm::cli::warn(args.outputs[std::size_t(page)] + ": " + std::to_string(clamped) +
                    " texel values above the half-float range were clamped to 65504");
  const std::string& output = args.outputs[std::size_t(page)];
  lm::exr::write_exr(output, image, attributes, is_half ? lm::exr::PixelType::Half : lm::exr::PixelType::Float);
  written.record(output);
  if (!args.pngs.empty()) {
    const std::string& png = args.pngs[std::size_t(page)];
    lm::exr::write_png(png, lm::compose::preview_image(image, args.exposure));
    written.record(png);
  }
}

// Composes and writes the pages one after the other (one page's texels in
// memory at a time), then the scene; a failure anywhere removes every file
// written, so a failed run leaves no output.
void run_compose(const Args& args) {
  using namespace lm::compose;
  const Expression expression = layer_expression(args);
  lm::scene::Scene scene = read_layout(args);
  const EngineSceneFiles scene_files{args.scene_out, args.glb};
  WrittenFiles written;
  std::vector<lm::scene::EngineLightmap> engine_pages;
  for (int page = 0; page < page_count(args); ++page) {
    if (!args.seams.empty()) lm::scene::select_page(scene, page, args.seams);
    Page composed = compose_page(args, page, scene, expression);
    write_page(args, page, composed.image, composed.attributes, written);
    if (args.scene_out.empty()) continue;
    const EnginePageFiles files{args.outputs[std::size_t(page)], args.pngs.empty() ? "" : args.pngs[std::size_t(page)],
                                args.warps.empty() ? "" : args.warps[std::size_t(page)],
                                composed.warp ? &*composed.warp : nullptr};
    engine_pages.push_back(engine_page(composed.image, files, scene_files, page, page_count(args), written));
  }
  if (!args.scene_out.empty()) write_engine_scene(std::move(scene), std::move(engine_pages), scene_files, written);
  written.keep();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Combine baked effect layers into a final lightmap: gutter fill, seam blending, smoothing, "
               "half EXR and PNG preview.\n"
               "Example: compose --direct pass1.exr --ao ao.exr --seams adaptive.gltf -o final.exr "
               "--png final.png --exposure -4"};
  Args args;
  app.add_option("-o,--output", args.outputs,
                 "Final lightmap EXR (R, G, B lux, A coverage); one per lightmap page, in page order (repeat -o)")
      ->required();
  app.add_option("--direct", args.direct, "Direct irradiance layer (EXR, lux), one per page");
  app.add_option("--indirect", args.indirect, "Indirect irradiance layer (EXR, lux), one per page");
  app.add_option("--ao", args.ao, "Ambient occlusion layer (EXR, unoccluded fraction in [0, 1]), one per page");
  app.add_option("--expr", args.expression,
                 "Formula over the layer names: + - * / ( ) numbers; x/0 = 0 "
                 "(default: (direct + indirect) * ao, without the layers not given)");
  app.add_option("--dilate", args.dilate, "Gutter fill, texels (default: the scene's padding with --seams, else 2)")
      ->check(CLI::Range(0, 4096));
  app.add_option("--seams", args.seams,
                 "Scene (glTF) whose UV seams to blend: the layout of every page (each page's seams blended on its own)");
  app.add_option("--seam-iterations", args.seam.iterations, "Most conjugate-gradient iterations of the seam blend")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  auto* max_angle = app.add_option("--seam-max-angle", args.search.max_crease_deg,
                                   "Blend only seams whose two faces meet at most at this angle, degrees (180 = all)")
                        ->check(CLI::Range(0.0, 180.0))
                        ->capture_default_str();
  app.add_option("--filter", args.filter, "Smoothing inside the charts")
      ->check(CLI::IsMember({"none", "bilinear", "box"}))
      ->capture_default_str();
  app.add_option("--pixel-type", args.pixel_type, "Output texel type")
      ->check(CLI::IsMember({"half", "float"}))
      ->capture_default_str();
  auto* png = app.add_option("--png", args.pngs, "8-bit sRGB preview PNG, one per page");
  auto* scene_out = app.add_option(
      "--scene-out", args.scene_out,
      "With --seams: write that scene again (.gltf, or .glb with every image inside), the lightmap referenced "
      "for engines (MOZ_lightmap, FB_materials_lightmap; <scene>-lightmap.png, with several pages "
      "<scene>-lightmap-<page>.png) and in asset.extras.lightmap")
      ->needs(app.get_option("--seams"));
  app.add_option("--glb", args.glb, "With --scene-out: the same scene also as one .glb, its images inside")
      ->needs(scene_out)
      ->check([](const std::string& path) {
        return path.size() > 4 && path.substr(path.size() - 4) == ".glb" ? "" : "--glb wants a .glb file name";
      });
  app.add_option("--warp", args.warps,
                 "Warp map (EXR) the layers were baked through, one per page: seams are followed through it, and "
                 "--scene-out writes a warp layout, TEXCOORD_1 kept and the map referenced (ADLM_lightmap_warp, "
                 "required; 16-bit PNG beside the scene)")
      ->needs(app.get_option("--seams"));
  app.add_option("--exposure", args.exposure, "Preview exposure, EV (value x 2^EV before sRGB)")
      ->needs(png)
      ->capture_default_str();
  app.callback([&] {
    if (args.direct.empty() && args.indirect.empty() && args.ao.empty())
      throw CLI::ValidationError("give at least one layer: --direct, --indirect or --ao");
    for (const auto& [name, paths] : layer_options(args))
      lm::cli::require_file_count("--" + name, paths->size(), args.outputs.size(), "outputs (-o)", false);
    lm::cli::require_file_count("--png", args.pngs.size(), args.outputs.size(), "outputs (-o)", true);
    lm::cli::require_file_count("--warp", args.warps.size(), args.outputs.size(), "outputs (-o)", true);
    // Standard output holds one EXR: the pages would run together in it.
    if (args.outputs.size() > 1 && std::count(args.outputs.begin(), args.outputs.end(), "-") > 0)
      throw CLI::ValidationError("-o", "'-' (standard output) holds one lightmap page, not " +
                                           std::to_string(args.outputs.size()));
    args.is_angle_given = max_angle->count() > 0;
  });
  return lm::cli::run_tool(app, argc, argv, [&] { run_compose(args); });
}
