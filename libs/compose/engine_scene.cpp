#include "compose/engine_scene.h"

#include <filesystem>
#include <utility>

#include "compose/engine_lightmap.h"
#include "core/atomic_write.h"
#include "exr/exr_io.h"
#include "exr/png_io.h"
#include "scene/scene_io.h"

namespace lm::compose {
namespace {

namespace fs = std::filesystem;

// What tells a page's files apart: "" with one page, "-<page>" with several.
std::string page_suffix(int page, int pages) { return pages > 1 ? "-" + std::to_string(page) : ""; }

// The warp map beside the scene: the EXR where it is when it already lies
// in the scene's folder, else copied in as <scene>-warp<suffix>.exr; the
// 16-bit PNG next to it under the same stem.
scene::WarpMap warp_beside_scene(const EnginePageFiles& files, const std::string& scene_path, const std::string& suffix,
                                 WrittenFiles& written) {
  const Image picture = warp::warp_png_image(*files.warp_map);
  const fs::path folder = fs::absolute(scene_path).parent_path();
  fs::path exr_path = fs::absolute(files.warp);
  if (exr_path.parent_path().lexically_normal() != folder.lexically_normal()) {
    exr_path = folder / (fs::path(scene_path).stem().string() + "-warp" + suffix + ".exr");
    written.bytes(exr_path.string(), read_file_bytes(files.warp));
  }
  scene::WarpMap warp;
  warp.exr = exr_path.filename().string();
  warp.png.uri = exr_path.stem().string() + ".png";
  warp.png.bytes = exr::png_bytes(warp.png.uri, picture, exr::PngDepth::Sixteen);
  warp.width = files.warp_map->width + 1;
  warp.height = files.warp_map->height + 1;
  written.bytes((folder / warp.png.uri).string(), warp.png.bytes);
  return warp;
}

}  // namespace

scene::EngineLightmap engine_page(const Image& lightmap, const EnginePageFiles& files, const EngineSceneFiles& scene,
                                  int page, int pages, WrittenFiles& written) {
  const fs::path folder = fs::absolute(scene.scene).parent_path();
  const auto relative = [&](const std::string& path) { return fs::absolute(path).lexically_relative(folder).generic_string(); };
  const std::string suffix = page_suffix(page, pages);
  const EngineImage engine = engine_image(lightmap);
  scene::EngineLightmap out;
  out.png.uri = fs::path(scene.scene).stem().string() + "-lightmap" + suffix + ".png";
  out.png.bytes = exr::png_bytes(out.png.uri, engine.picture);
  out.intensity = engine.intensity;
  out.image = relative(files.lightmap);
  if (!files.preview.empty()) out.preview = relative(files.preview);
  written.bytes((folder / out.png.uri).string(), out.png.bytes);
  if (files.warp_map) out.warp = warp_beside_scene(files, scene.scene, suffix, written);
  return out;
}

void write_engine_scene(scene::Scene layout, std::vector<scene::EngineLightmap> pages, const EngineSceneFiles& files,
                        WrittenFiles& written) {
  give_receivers_materials(layout);
  give_pages_own_materials(layout);
  layout.engine_lightmaps = std::move(pages);
  scene::write_scene(files.scene, layout);
  written.record(files.scene);
  if (!files.glb.empty()) {
    scene::write_scene(files.glb, layout);
    written.record(files.glb);
  }
}

}  // namespace lm::compose
