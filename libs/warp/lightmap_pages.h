// Lightmap pages as the tools that see the whole scene at once read them
// (evaluate, preview): one lightmap EXR per page of the atlas, in page order
// (scene::AtlasInfo::pages), each with the warp map it is read through when
// the layout has warp maps.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/image.h"
#include "warp/warp_grid.h"

namespace lm::warp {

struct LightmapPageFile {
  std::string path;              ///< the lightmap EXR
  Image lightmap;                ///< its channels, R, G, B among them
  std::optional<WarpGrid> warp;  ///< the warp map it is read through; none without one
};

/// Reads every `lightmap_paths[k]`, which must hold R, G, B, and, when
/// `warp_paths` is not empty (it is then as long), `warp_paths[k]`, which must
/// be made for that lightmap's size (read_warp). Throws lm::Error naming the file.
std::vector<LightmapPageFile> read_lightmap_pages(const std::vector<std::string>& lightmap_paths,
                                                  const std::vector<std::string>& warp_paths);

}  // namespace lm::warp
