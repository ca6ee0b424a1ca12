// The original glTF a Scene was read from, kept so that write_scene can
// write back, unchanged, everything a tool did not change (internal to
// lm_scene: only gltf_read.cpp and gltf_write.cpp include it).
#pragma once

#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/scene.h"

namespace lm::scene {

using Json = nlohmann::ordered_json;

struct GltfDocument {
  Json json;                         ///< the document as read (key order kept)
  std::vector<std::string> buffers;  ///< bytes of each buffer, as loaded
  std::string base_dir;              ///< folder of the source file (relative image URIs)
  /// (node, mesh, primitive) of every primitive read into Scene::meshes.
  std::set<std::tuple<int, int, int>> read_primitives;
  std::set<int> read_nodes;                ///< nodes visited from the active scene
  std::vector<Material> read_materials;    ///< Scene::materials as read
  size_t read_light_count = 0;             ///< Scene::lights as read
};

/// Reads a .gltf or .glb held in `bytes` (`path` names it in errors and
/// locates external buffers and images).
Scene read_gltf(const std::string& path, const std::string& bytes);

/// The glTF (.glb when `binary`, else .gltf with an embedded buffer) of
/// `scene`, as bytes; `out_dir` is where it will live (relative image URIs).
std::string gltf_bytes(const Scene& scene, bool binary, const std::string& out_dir);

}  // namespace lm::scene
