// unwrap: lightmap UVs (TEXCOORD_1) for every receiver triangle of a scene,
// in one shared atlas at one texel density.
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "atlas/unwrap.h"
#include "cli/run_tool.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "scene/scene_io.h"

namespace {

struct Args {
  std::string input, output, report;
  lm::atlas::UnwrapOptions unwrap;
};

void add_options(CLI::App& app, Args& a) {
  app.add_option("scene", a.input, "Input scene (.gltf, .glb, .obj, .ply, .off, .stl)")->required();
  app.add_option("-o,--output", a.output, "Output scene (.gltf or .glb; '-' = .glb to stdout)")->required();
  app.add_option("--resolution", a.unwrap.pack.resolution, "Atlas (every page's) texels per side")
      ->check(CLI::Range(1, 32768))
      ->capture_default_str();
  app.add_option("--texels-per-unit", a.unwrap.pack.texels_per_unit,
                 "Texels per metre (0 = the largest density that fits one page); where the charts do not fit one "
                 "page, more pages")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--max-pages", a.unwrap.pack.max_pages, "Most lightmap pages at --texels-per-unit")
      ->check(CLI::Range(1, lm::scene::kMaxLightmapPages))
      ->capture_default_str();
  app.add_option("--padding", a.unwrap.pack.padding, "Empty texels between charts")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  app.add_option("--max-chart-angle", a.unwrap.charts.max_chart_angle_deg,
                 "Largest angle between a face normal and its chart's mean normal, degrees")
      ->check(CLI::Range(1.0, 89.0))
      ->capture_default_str();
  app.add_flag("--keep-uv", a.unwrap.keep_uv, "Keep the charts of TEXCOORD_1 (else TEXCOORD_0) and only repack them");
  app.add_option("--report", a.report, "Write a JSON report (charts, coverage, stretch, density, seams, times)");
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// One line per kind, with its count (docs/unwrap.md "Degenerate input").
void warn_about(const lm::atlas::UnwrapReport& r) {
  const lm::atlas::TriangleCounts& t = r.triangles;
  auto warn = [](int count, const std::string& what) {
    if (count > 0) lm::cli::warn(std::to_string(count) + " " + what);
  };
  warn(t.zero_area, "zero-area triangles left out");
  warn(t.sliver, "sliver triangles (thinner than their float32 positions resolve) left out");
  warn(t.sliver_in_uv, "sliver triangles (thinner than float32 UVs resolve at this resolution) left out");
  warn(t.duplicate, "duplicated triangles (same corners and winding as another) left out");
  warn(t.non_manifold, "triangles on non-manifold edges or vertices charted apart");
  if (r.shrunk_charts > 0)
    lm::cli::warn(std::to_string(r.shrunk_charts) + " charts larger than a page packed at a lower density (down to " +
                  number(r.least_density) + " texels per unit)");
}

// unwrap writes every receiver's TEXCOORD_1: a base colour texture looked
// up on that set would be drawn through the lightmap UVs. One line per material.
void warn_about_textures_on_texcoord1(const std::string& path, const lm::scene::Scene& scene) {
  std::vector<char> warned(scene.materials.size(), 0);
  for (const lm::scene::Mesh& mesh : scene.meshes) {
    if (mesh.material < 0 || !scene.is_receiver(mesh) || warned[std::size_t(mesh.material)]) continue;
    const lm::scene::Material& m = scene.materials[std::size_t(mesh.material)];
    if (!m.base_color_texture.is_set() || m.base_color_texture.texcoord != 1) continue;
    warned[std::size_t(mesh.material)] = 1;
    lm::cli::warn(path + ": material \"" + m.name + "\" samples its base colour texture on TEXCOORD_1, which now holds the " +
                  "lightmap UVs: engines will draw it scrambled (move it to TEXCOORD_0)");
  }
}

void run_unwrap(const Args& a) {
  const lm::scene::Scene scene = lm::scene::read_scene(a.input);
  for (const std::string& warning : scene.warnings) lm::cli::warn(a.input + ": " + warning);
  warn_about_textures_on_texcoord1(a.input, scene);
  lm::atlas::UnwrapResult result;
  try {
    result = lm::atlas::unwrap(scene, a.unwrap);
  } catch (const lm::Error& e) {
    throw lm::Error(a.input, e.what());
  }
  warn_about(result.report);
  if (result.report.pages > 1)
    lm::cli::warn(a.input + ": " + std::to_string(result.report.pages) + " lightmap pages of " +
                  std::to_string(a.unwrap.pack.resolution) + "² at " + number(result.report.texels_per_unit) +
                  " texels per unit (bake, relax and remap take --page)");
  lm::scene::write_scene(a.output, result.scene);
  if (!a.report.empty()) lm::write_file_bytes(a.report, lm::atlas::report_json(result.report));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Lightmap UVs (TEXCOORD_1) for every receiver of a scene, packed in one atlas.\n"
               "Example: unwrap scenes/demo.gltf -o demo-unwrapped.gltf --resolution 1024 --report unwrap.json"};
  Args args;
  add_options(app, args);
  return lm::cli::run_tool(app, argc, argv, [&] { run_unwrap(args); });
}
