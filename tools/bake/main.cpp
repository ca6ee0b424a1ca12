// bake: lightmap irradiance (lux) of a glTF scene with lightmap UVs — direct
// light with hard and soft shadows, ambient occlusion or indirect bounces — as
// an EXR with R, G, B and the coverage in A (docs/conventions.md), optionally
// with its gutter filled (`--margin`, compose's fill, so that one process does
// what Blender's bake call with a margin does).
#include <unistd.h>

#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "bake/bake.h"
#include "check/scene_layout.h"
#include "cli/run_tool.h"
#include "compose/dilate.h"
#include "core/error.h"
#include "exr/exr_io.h"
#include "scene/scene_io.h"
#include "warp/warp_grid.h"
#include "warp/warped_padding.h"

namespace {

struct Args {
  std::string input, output, effect = "direct", warp;
  lm::bake::BakeOptions bake;
  int page = 0;
  int margin = 0;  ///< gutter texels to fill after the bake (0: the gutter stays 0, compose fills it)
  bool no_early_exit = false;
};

const char* effect_name(lm::bake::Effect effect) {
  switch (effect) {
    case lm::bake::Effect::Direct: return "direct";
    case lm::bake::Effect::Ao: return "ao";
    case lm::bake::Effect::Indirect: return "indirect";
  }
  return "?";
}

lm::exr::Attributes attributes(const Args& args, const lm::bake::BakeOptions& o, const lm::bake::BakeStats& s) {
  lm::exr::Attributes a = lm::cli::provenance("bake", args.warp.empty() ? std::vector<std::string>{args.input}
                                                                        : std::vector<std::string>{args.input, args.warp});
  auto put = [&a](const std::string& key, auto value) { a["bake:" + key] = std::to_string(value); };
  a["bake:effect"] = effect_name(o.effect);
  a["bake:units"] = o.effect == lm::bake::Effect::Ao ? "unoccluded fraction" : "lux";
  put("page", args.page);
  put("resolution", o.resolution);
  put("samples", o.samples);
  put("supersample", o.supersample);
  put("bounces", o.bounces);
  a["bake:ao_distance"] = std::to_string(o.ao_distance) + (o.ao_distance > 0 ? " m" : " (scene diagonal)");
  put("seed", o.seed);
  put("early_exit_samples", o.early_exit_samples);
  put("validity_rays", o.validity_rays);
  put("margin", args.margin);
  put("texels_covered", s.texels_covered);
  put("texels_invalid", s.texels_invalid);
  put("sample_points", s.sample_points);
  put("early_exit_points", s.early_exits);
  put("penumbra_points", s.penumbra_points);
  put("rays", s.rays());
  put("rays_shadow", s.rays_shadow);
  put("rays_validity", s.rays_validity);
  put("rays_ao", s.rays_ao);
  put("rays_indirect", s.rays_indirect);
  return a;
}

// The --warp map, checked against the atlas: it must fit the lightmap and
// keep the charts the atlas's padding apart as a shader sees them.
std::optional<lm::warp::WarpGrid> read_checked_warp(const Args& args, const lm::scene::Scene& scene, int resolution) {
  std::optional<lm::warp::WarpGrid> warp = lm::warp::read_optional_warp(args.warp, resolution, resolution);
  if (warp && scene.atlas.padding > 0) {
    const lm::warp::WarpedPaddingReport padding = lm::warp::check_warped_padding(
        lm::check::lightmap_layout(scene), *warp, {resolution, resolution, double(scene.atlas.padding)});
    if (!padding.is_valid()) throw lm::Error(args.warp, "does not keep the atlas's charts apart: " + padding.describe());
  }
  return warp;
}

void run_bake(Args& args) {
  lm::bake::BakeOptions options = args.bake;
  options.effect = args.effect == "ao" ? lm::bake::Effect::Ao
                   : args.effect == "indirect" ? lm::bake::Effect::Indirect
                                                : lm::bake::Effect::Direct;
  if (args.no_early_exit) options.early_exit_samples = 0;
  lm::scene::Scene scene = lm::scene::read_scene(args.input);
  lm::scene::select_page(scene, args.page, args.input);
  if (options.resolution == 0) options.resolution = scene.atlas.resolution;
  if (options.resolution == 0) {
    throw lm::Error(args.input, "no --resolution given and the scene records no atlas resolution (run unwrap)");
  }
  lm::bake::check_options(options, args.input);
  const std::optional<lm::warp::WarpGrid> warp = read_checked_warp(args, scene, options.resolution);
  options.warp = warp ? &*warp : nullptr;
  // Only indirect light reflects off surfaces: the other effects never decode a texture.
  const lm::bake::BakeScene prepared = lm::bake::prepare(
      scene, args.input, options.effect == lm::bake::Effect::Indirect ? lm::material::Textures::Coarse : lm::material::Textures::Ignored);
  for (const std::string& warning : prepared.geometry.albedo.warnings()) lm::cli::warn(warning);
  if (options.effect != lm::bake::Effect::Ao && prepared.lights.empty()) {
    lm::cli::warn(args.input + ": the scene has no lights (no KHR_lights_punctual light, no emissive "
                  "material); the lightmap is black");
  }
  lm::bake::BakeResult result;
  {
    lm::cli::Progress progress("bake");
    result = lm::bake::bake(prepared, options, args.input, [&progress](double f) { progress.update(f); });
  }
  if (args.margin > 0) result.lightmap = lm::compose::dilate(std::move(result.lightmap), args.margin);
  lm::exr::write_exr(args.output, result.lightmap, attributes(args, options, result.stats));
  if (!lm::cli::common_options().quiet && ::isatty(STDERR_FILENO)) {  // a summary, like progress
    std::fprintf(stderr, "bake: %s %dx%d, %llu texels, %llu rays in %.2f s (%.1f Mrays/s)\n",
                 effect_name(options.effect), options.resolution, options.resolution,
                 static_cast<unsigned long long>(result.stats.texels_covered),
                 static_cast<unsigned long long>(result.stats.rays()), result.stats.seconds,
                 result.stats.seconds > 0 ? double(result.stats.rays()) / result.stats.seconds * 1e-6 : 0.0);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Bakes a lightmap of a glTF scene into its lightmap UVs (TEXCOORD_1): irradiance in lux in R, G, B "
               "(or the ambient-occlusion fraction), coverage in A.\n"
               "Example: bake scenes/soft_shadow.gltf -o soft.exr --resolution 512 --samples 64"};
  Args args;
  app.add_option("input", args.input, "Scene (.gltf/.glb) with lightmap UVs and lights")->required();
  app.add_option("-o,--output", args.output, "Lightmap EXR to write")->required();
  app.add_option("--warp", args.warp,
                 "Warp map (EXR, from relax): bake the lightmap as a shader reads it through the warp, the atlas UVs "
                 "unchanged");
  lm::cli::add_page_option(app, args.page);
  app.add_option("--resolution", args.bake.resolution,
                 "Texels per side, 1 to 8192 (default: the atlas resolution recorded by unwrap)");
  app.add_option("--effect", args.effect, "What to bake")
      ->check(CLI::IsMember({"direct", "ao", "indirect"}))
      ->capture_default_str();
  app.add_option("--samples", args.bake.samples, "Area-light samples, AO rays or indirect paths per sample point")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  app.add_option("--supersample", args.bake.supersample, "K: bake K x K jittered points per texel and average")
      ->check(CLI::Range(1, lm::bake::kMaxSupersample))
      ->capture_default_str();
  app.add_option("--bounces", args.bake.bounces, "Diffuse bounces of --effect indirect")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--ao-distance", args.bake.ao_distance, "AO reach in metres (0 = the scene's diagonal)")
      ->check(CLI::Range(0.0, 1e30))
      ->capture_default_str();
  app.add_option("--seed", args.bake.seed, "Random seed")->capture_default_str();
  app.add_option("--margin", args.margin,
                 "Gutter texels to fill around the charts before writing, as compose --dilate does (0: leave them 0)")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  app.add_flag("--no-early-exit", args.no_early_exit,
               "Take every area-light sample even where the first ones agree (for comparisons)");
  return lm::cli::run_tool(app, argc, argv, [&] { run_bake(args); });
}
