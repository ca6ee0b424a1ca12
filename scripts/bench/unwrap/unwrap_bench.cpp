// Unwrap benchmark on the shared meshes at a 1024² atlas with 2 texels of
// padding (issue 2's comparison with xatlas): wall and CPU time per run, plus the
// layout's coverage, L2 stretch and chart count as counters. The bunny is
// scaled ×10 as in the xatlas figures (ours does not depend on units).
// Run through run.py, which writes the comparison table.
#include <ctime>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "atlas/unwrap.h"
#include "scene/scene_io.h"

namespace {

namespace fs = std::filesystem;

void unwrap_mesh(benchmark::State& state, const std::string& name, double scale) {
  const fs::path path = fs::path(LM_SHARED_MESHES) / (name + ".obj");
  if (!fs::exists(path)) {
    state.SkipWithError(("missing " + path.string()).c_str());
    return;
  }
  lm::scene::Scene scene = lm::scene::read_scene(path.string());
  for (auto& mesh : scene.meshes) mesh.V *= scale;
  lm::atlas::UnwrapOptions options;
  options.pack.resolution = 1024;
  options.pack.padding = 2;
  lm::atlas::UnwrapReport report;
  // CPU seconds of every thread: a figure that a loaded machine inflates far less than wall time.
  const std::clock_t cpu_start = std::clock();
  for (auto _ : state) report = lm::atlas::unwrap(scene, options).report;
  state.counters["cpu_seconds"] = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  state.counters["coverage"] = report.coverage;
  state.counters["l2_stretch"] = report.l2_stretch;
  state.counters["linf_stretch"] = report.linf_stretch;
  state.counters["charts"] = report.charts;
  state.counters["seconds_charts"] = report.seconds_charts + report.seconds_parameterize;
  state.counters["seconds_pack"] = report.seconds_pack;
  state.counters["texels_per_unit"] = report.texels_per_unit;
  state.counters["pack_attempts"] = report.pack_attempts;
}

}  // namespace

int main(int argc, char** argv) {
  for (const auto& [name, scale] : {std::pair<const char*, double>{"teapot", 1}, {"spot", 1}, {"fandisk", 1},
                                    {"rocker-arm", 1}, {"stanford-bunny", 10}, {"beast", 1}})
    benchmark::RegisterBenchmark(("unwrap/" + std::string(name)).c_str(), unwrap_mesh, name, scale)
        ->Iterations(1)
        ->Unit(benchmark::kSecond)
        ->UseRealTime();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
