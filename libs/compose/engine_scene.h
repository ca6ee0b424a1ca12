// The files of `compose --scene-out` (docs/compose.md "What engines read"):
// the layout scene again, with each page of the finished lightmap as
// engines load it beside it (or inside a .glb) and, for a warp layout, each
// page's warp map.
#pragma once

#include <string>
#include <vector>

#include "compose/written_files.h"
#include "core/image.h"
#include "scene/scene.h"
#include "warp/warp_grid.h"

namespace lm::compose {

/// The scene files to write.
struct EngineSceneFiles {
  std::string scene;  ///< .gltf or .glb to write
  std::string glb;    ///< the same scene also as .glb; empty = none
};

/// The files compose wrote for one lightmap page.
struct EnginePageFiles {
  std::string lightmap;  ///< the finished EXR, recorded in asset.extras.lightmap
  std::string preview;   ///< its preview PNG; empty = none
  std::string warp;      ///< warp EXR of a warp layout; empty = mesh layout
  const warp::WarpGrid* warp_map = nullptr;  ///< that EXR as read (warp::read_warp, checked against the lightmap)
};

/// Page `page` of `pages` of the finished lightmap (R, G, B lux) as engines
/// load it beside `scene.scene`, its files written through `written`: the
/// 8-bit PNG (EngineImage) <scene>-lightmap.png, or <scene>-lightmap-<page>.png
/// when there are several pages, and for a warp layout the warp map as
/// <stem>.png beside its EXR (which is copied in as <scene>-warp.exr, or
/// <scene>-warp-<page>.exr, when it lies in another folder). URIs are
/// relative to the scene's folder. Throws lm::Error naming the file at fault.
scene::EngineLightmap engine_page(const Image& lightmap, const EnginePageFiles& files, const EngineSceneFiles& scene,
                                  int page, int pages, WrittenFiles& written);

/// Writes `layout` again as files.scene (and files.glb) with `pages` (one
/// per lightmap page, in page order: engine_page) referenced for engines: a
/// white material on every receiver without one, and a copy of a material
/// for every further page it is on (give_pages_own_materials). Throws
/// lm::Error naming the file at fault.
void write_engine_scene(scene::Scene layout, std::vector<scene::EngineLightmap> pages, const EngineSceneFiles& files,
                        WrittenFiles& written);

}  // namespace lm::compose
