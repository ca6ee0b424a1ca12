#include "compose/engine_lightmap.h"

#include <algorithm>
#include <map>
#include <utility>

#include "core/error.h"
#include "exr/png_io.h"

namespace lm::compose {

EngineImage engine_image(const Image& lightmap) {
  float largest = 0.0f;
  for (const char* name : {"R", "G", "B"})
    for (const float v : lightmap.channel(name).texels) largest = std::max(largest, v);
  EngineImage out;
  out.intensity = largest > 0.0f ? double(largest) : 1.0;
  out.picture = exr::srgb_picture(lightmap, 1.0 / out.intensity);
  return out;
}

int give_receivers_materials(scene::Scene& scene) {
  int given = 0;
  int white = -1;
  for (scene::Mesh& mesh : scene.meshes) {
    if (mesh.material >= 0 || !scene.is_lightmapped(mesh)) continue;
    if (white < 0) {
      scene.materials.push_back(scene::Material{"lightmapped", {1, 1, 1}, {0, 0, 0}, false, {}});
      white = int(scene.materials.size()) - 1;
    }
    mesh.material = white;
    ++given;
  }
  return given;
}

int give_pages_own_materials(scene::Scene& scene) {
  std::map<int, int> lowest_page;  // of each material on receivers
  for (const scene::Mesh& mesh : scene.meshes)
    if (scene.is_lightmapped(mesh) && mesh.material >= 0) {
      const auto [it, is_new] = lowest_page.emplace(mesh.material, mesh.lightmap_page);
      if (!is_new) it->second = std::min(it->second, mesh.lightmap_page);
    }
  std::map<std::pair<int, int>, int> copy_for;  // (material, page) -> its copy
  for (scene::Mesh& mesh : scene.meshes) {
    if (!scene.is_lightmapped(mesh) || mesh.material < 0 || mesh.lightmap_page == lowest_page[mesh.material]) continue;
    const auto [it, is_new] = copy_for.emplace(std::pair{mesh.material, mesh.lightmap_page}, 0);
    if (is_new) {
      scene::Material copy = scene.materials[std::size_t(mesh.material)];
      if (copy.copy_of < 0) copy.copy_of = mesh.material;
      scene.materials.push_back(copy);
      it->second = int(scene.materials.size()) - 1;
    }
    mesh.material = it->second;
  }
  return int(copy_for.size());
}

}  // namespace lm::compose
