// relax: the cellular automaton of docs/method.md §3. Reads a gradient EXR (R,
// G, B, A directional energy + mask), lets energy flow and the lattice deform
// until it settles, checks the result with exact predicates and writes the
// warp EXR ((W+1)×(H+1) nodes, channels u, v).
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/run_tool.h"
#include "core/error.h"
#include "exr/exr_io.h"
#include "exr/png_io.h"
#include "check/scene_layout.h"
#include "relax/relax.h"
#include "scene/scene_io.h"
#include "warp/warp_grid.h"

namespace {

struct Args {
  std::string input, output, frames, atlas, previous;
  int page = 0;
  lm::relax::RelaxOptions relax;
};

void add_options(CLI::App& app, Args& a) {
  lm::relax::RelaxOptions& o = a.relax;
  app.add_option("gradient", a.input, "Gradient EXR (R, G, B, A energy in [0, 1], mask)")->required();
  app.add_option("-o,--output", a.output, "Warp EXR ((W+1)x(H+1) nodes, channels u, v)")->required();
  app.add_option("--atlas", a.atlas,
                 "The atlas (unwrap's glTF) whose charts the warp must keep the padding apart as a shader sees them "
                 "through the warp map; where the springs' equilibrium would not, the warp is damped toward the layout "
                 "the pass was given");
  lm::cli::add_page_option(app, a.page)->needs(app.get_option("--atlas"));
  app.add_option("--previous", a.previous,
                 "The warp map the gradient's lightmap was baked through (a later pass, with --atlas): the result "
                 "is composed after it, one map from the atlas");
  app.add_option("--cell", o.cell, "Texels per lattice cell side (1, 2, 4, 8): a warp of (W/S+1) x (H/S+1) nodes")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--max-seconds", o.max_seconds,
                 "Time budget: past it, the best valid warp so far is written, with a warning (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--steps", o.max_steps, "Step budget, all levels together")->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--epsilon", o.epsilon, "Stop when the largest neighbour energy-density difference is below (energy per texel)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--tolerance", o.tolerance, "... and the largest node move of a step is below (texels)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--transfer", o.transfer, "Energy transfer coefficient k per step, in (0, 1/8]")
      ->check(CLI::Range(1e-9, 0.125))->capture_default_str();
  app.add_flag("--dynamic", o.dynamic, "Per-edge transfer coefficient at the local stability bound (fewer steps)");
  app.add_option("--gain", o.gain, "Compliance contrast: a cell of energy 1 is gain+1 times as compliant as a flat one")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--empty-mass", o.empty_mass, "Compliance of empty atlas space relative to a flat chart texel")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--padding", o.padding, "Gutter texels around charts whose width is kept")->check(CLI::Range(0, 16))->capture_default_str();
  app.add_option("--gutter-width", o.gutter_width, "Extent a gutter texel keeps across its gutter, texels")
      ->check(CLI::Range(lm::relax::kMinGutterWidth, 4.0))->capture_default_str();
  app.add_option("--min-scale", o.min_scale, "Smallest cell area, texels")->check(CLI::Range(1e-9, 1.0))->capture_default_str();
  app.add_option("--max-scale", o.max_scale, "Largest cell area, texels")->check(CLI::Range(1.0, 1e9))->capture_default_str();
  app.add_flag("--directional", o.directional, "Four energies per cell (R, G, B, A), each moving along its own axis");
  const std::map<std::string, lm::relax::Boundary> boundaries{
      {"same", lm::relax::Boundary::Same}, {"special", lm::relax::Boundary::Special}, {"ring", lm::relax::Boundary::Ring}};
  app.add_option("--boundary", o.boundary, "Border treatment: same | special | ring")
      ->transform(CLI::CheckedTransformer(boundaries, CLI::ignore_case))
      ->default_str("special");
  const std::map<std::string, lm::relax::Schedule> schedules{{"plain", lm::relax::Schedule::Plain},
                                                             {"multires", lm::relax::Schedule::Multires}};
  app.add_option("--schedule", o.schedule, "plain (reference: every cell, every step) | multires (equilibrium solved on a multigrid, then steps)")
      ->transform(CLI::CheckedTransformer(schedules, CLI::ignore_case))
      ->default_str("multires");
  app.add_option("--frames", a.frames, "Folder for PNG pictures of the lattice while it settles");
  app.add_option("--every", o.frame_every, "Write a frame every K steps (with --frames)")->check(CLI::PositiveNumber);
}

std::string str(double value) {
  std::ostringstream s;
  s.precision(17);
  s << value;
  return s.str();
}

// The --atlas layout a warp must keep valid (null without --atlas); its
// views point into `scene` and `previous`.
std::optional<lm::relax::AtlasLayout> atlas_layout(const Args& a, const lm::scene::Scene& scene,
                                                    const std::optional<lm::warp::WarpGrid>& previous,
                                                    const lm::relax::Gradient& gradient) {
  if (a.atlas.empty()) return std::nullopt;
  if (scene.atlas.resolution != gradient.width || scene.atlas.resolution != gradient.height)
    throw lm::Error(a.atlas, "atlas of " + std::to_string(scene.atlas.resolution) + "² texels, but the gradient " +
                                 a.input + " is " + std::to_string(gradient.width) + " x " +
                                 std::to_string(gradient.height));
  lm::relax::AtlasLayout layout;
  layout.meshes = lm::check::lightmap_layout(scene);
  layout.width = gradient.width;
  layout.height = gradient.height;
  layout.padding = scene.atlas.padding;
  layout.previous = previous ? &*previous : nullptr;
  return layout;
}

void warn_about(const lm::relax::RelaxResult& r, const Args& a) {
  if (r.kept_previous)
    lm::cli::warn("could not keep the atlas's charts apart (" + r.atlas_failure +
                  "): this pass keeps the layout it was given");
  if (r.out_of_time)
    lm::cli::warn("stopped at the time budget (--max-seconds " + str(a.relax.max_seconds) +
                  "): the warp is the best valid one so far");
  else if (!r.converged)
    lm::cli::warn("not settled within " + std::to_string(r.steps) + " steps (residual " + str(r.residual) +
                  ", largest move " + str(r.move) + " texels)");
}

void run_relax(Args& a) {
  if (!a.previous.empty() && a.atlas.empty()) throw lm::Error(a.previous, "--previous needs --atlas");
  const lm::exr::ExrFile in = lm::exr::read_exr(a.input);
  const lm::relax::Gradient gradient = lm::relax::gradient_from_image(in.image, a.input);
  lm::scene::Scene scene;
  if (!a.atlas.empty()) {
    scene = lm::scene::read_scene(a.atlas);
    lm::scene::select_page(scene, a.page, a.atlas);
  }
  const std::optional<lm::warp::WarpGrid> previous =
      lm::warp::read_optional_warp(a.previous, gradient.width, gradient.height);
  const std::optional<lm::relax::AtlasLayout> atlas = atlas_layout(a, scene, previous, gradient);
  lm::relax::check_cell_divides(gradient, a.relax.cell, a.input);
  if (!a.frames.empty()) {
    std::filesystem::create_directories(a.frames);
    if (a.relax.frame_every == 0) a.relax.frame_every = 100;
    a.relax.on_frame = [&](int step, const lm::Image& picture) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06d.png", step);
      lm::exr::write_png((std::filesystem::path(a.frames) / name).string(), picture);
    };
  } else {
    a.relax.frame_every = 0;
  }
  lm::cli::Progress progress("relax");
  a.relax.on_step = [&](int step, int budget) { progress.update(budget > 0 ? double(step) / budget : 1.0); };
  const lm::relax::RelaxResult r = lm::relax::relax(gradient, a.relax, atlas ? &*atlas : nullptr);
  lm::relax::validate(r, a.relax.boundary, a.input);
  lm::warp::validate_warp(r.warp, a.input);
  warn_about(r, a);
  std::vector<std::string> inputs{a.input};
  for (const std::string& path : {a.atlas, a.previous})
    if (!path.empty()) inputs.push_back(path);
  lm::exr::Attributes attributes = lm::cli::provenance("relax", inputs);
  attributes["relax:cell"] = std::to_string(a.relax.cell);
  attributes["relax:steps"] = std::to_string(r.steps);
  attributes["relax:solver_iterations"] = std::to_string(r.solver_iterations);
  attributes["relax:converged"] = r.converged ? "1" : "0";
  attributes["relax:residual"] = str(r.residual);
  attributes["relax:move"] = str(r.move);
  attributes["relax:energy_drift"] = str(r.energy_drift);
  attributes["relax:gutters_lowered"] = std::to_string(r.gutters_lowered);
  attributes["relax:least_gutter"] = str(r.least_gutter);
  attributes["relax:min_scale"] = str(r.min_scale);
  attributes["relax:max_scale"] = str(r.max_scale);
  if (atlas) {
    attributes["relax:atlas_rounds"] = std::to_string(r.atlas_rounds);
    attributes["relax:damped_nodes"] = std::to_string(r.damped_nodes);
    attributes["relax:kept_previous"] = r.kept_previous ? "1" : "0";
  }
  lm::exr::write_exr(a.output, lm::warp::warp_image(r.warp), attributes);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Relax the lightmap lattice on a gradient EXR: texels move toward light/shadow transitions.\n"
               "Example: relax gradient.exr -o warp.exr --gain 8 --boundary special --frames frames --every 50"};
  Args args;
  add_options(app, args);
  return lm::cli::run_tool(app, argc, argv, [&] { run_relax(args); });
}
