#include "warp/lightmap_pages.h"

#include "core/error.h"
#include "exr/exr_io.h"

namespace lm::warp {

std::vector<LightmapPageFile> read_lightmap_pages(const std::vector<std::string>& lightmap_paths,
                                                  const std::vector<std::string>& warp_paths) {
  if (!warp_paths.empty() && warp_paths.size() != lightmap_paths.size()) {
    throw Error("internal error: " + std::to_string(warp_paths.size()) + " warp maps for " +
                std::to_string(lightmap_paths.size()) + " lightmap pages");
  }
  std::vector<LightmapPageFile> pages;
  for (std::size_t k = 0; k < lightmap_paths.size(); ++k) {
    LightmapPageFile page;
    page.path = lightmap_paths[k];
    page.lightmap = exr::read_exr(page.path).image;
    exr::require_channels(page.path, page.lightmap, {"R", "G", "B"});
    if (!warp_paths.empty()) page.warp = read_warp(warp_paths[k], page.lightmap.width, page.lightmap.height);
    pages.push_back(std::move(page));
  }
  return pages;
}

}  // namespace lm::warp
