// Shared pieces of the stress suite (docs/stress.md): the outcome contract
// every stage must meet on a hostile input, independent checks of the files
// a stage writes, and the short/long form switch.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "../cli/tool_runner.h"
#include "core/image.h"
#include "scene/scene.h"

namespace lm::stress {

namespace fs = std::filesystem;

/// True when scripts/stress asked for the long form (LM_STRESS_LONG=1):
/// bigger atlases, more noise seeds.
bool is_long_form();
/// `short_value` in the short form (CI), `long_value` in the long form.
int sized(int short_value, int long_value);

/// The outcome contract: either exit 0 and `output` exists, or a clean
/// failure — exit 1, one line on stderr, and no `output` left behind.
/// Anything else (a crash, exit 0 without output, a partial file) fails the
/// test. Returns true when the stage succeeded.
bool succeeded_or_failed_cleanly(const test::ToolRun& run, const fs::path& output);

/// Runs `tool args -o output --quiet`, holds it to the outcome contract and,
/// when it succeeded, checks `output` with `validate`. True when the stage
/// succeeded and its output is valid.
bool stage(const std::string& tool, const std::string& args, const fs::path& output,
           void (*validate)(const fs::path&));

/// The files of one pipeline run, in a folder.
struct PipelineFiles {
  fs::path atlas, pass0, gradient, warp, adaptive, pass1, final_map;
};
PipelineFiles pipeline_files(const fs::path& dir);

/// unwrap → bake → wavelet → relax → remap → bake → compose at
/// `resolution`², with every output validated; returns how many of the seven
/// stages succeeded before the first clean failure. The options are
/// scripts/lightmap.mk's defaults (wavelet --gamma 0.5, relax --dynamic)
/// but for 8 samples and the d4 filter at every size; `relax_steps` > 0 caps
/// relax's step budget (relax --steps), for cases about the atlas's size
/// rather than about relax settling.
int run_pipeline(const fs::path& scene, const PipelineFiles& files, int resolution, int relax_steps = 0);

/// `path` double-quoted for the shell.
std::string quoted(const fs::path& path);

/// Reads an EXR the suite wrote. lm::exr::read_exr rejects NaN and infinite
/// texels, so a stage that wrote one fails the test here.
Image read_finite_exr(const fs::path& path);

/// Only checks that the EXR reads (finite texels).
void expect_finite_exr(const fs::path& path);
/// Checks a lightmap: coverage A only 0 or 1, R, G, B never negative.
void expect_valid_lightmap(const fs::path& path);
/// Checks a gradient: R, G, B, A in [0, 1], 0 where the mask is 0.
void expect_valid_gradient(const fs::path& path);
/// Checks a warp: every node in [0, 1]², every cell convex and counter-
/// clockwise (u right, v down): all four corner turns positive, in long double.
void expect_valid_warp(const fs::path& path);
/// Checks a scene's lightmap layout with the exact validator (lm::check):
/// no flipped, degenerate, overlapping or out-of-atlas triangle, padding kept.
void expect_valid_layout(const fs::path& scene);

/// Prints how relax ended on a warp it wrote (steps, settled or not, the
/// smallest and largest cell), from the warp's header: the long form's log
/// shows which cases run relax's whole budget.
void print_relax_outcome(const fs::path& warp);

/// Mean of channel R over the covered texels (A = 1) of a lightmap.
double mean_covered_irradiance(const Image& lightmap);

/// A copy of the glTF `scene` with every root node placed under one new node
/// scaled by `scale`, and point and spot intensities (candela) times scale²
/// so that the irradiance stays that of the original.
void write_scaled_scene(const fs::path& scene, double scale, const fs::path& out);

/// A shipped scene of scenes/ by file name.
fs::path shipped_scene(const std::string& name);

}  // namespace lm::stress
