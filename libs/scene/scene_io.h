// Reading and writing scenes: glTF 2.0 (.gltf, .glb) through tinygltf, and
// OBJ, PLY, OFF, STL, OM through OpenMesh.
#pragma once

#include <string>

#include "scene/scene.h"

namespace lm::scene {

/// Reads a scene, choosing the format by extension ("-" reads a .glb from
/// standard input). Every node transform is applied through Mesh::to_world.
/// Throws lm::Error("<path>: <problem>") for a missing, malformed or empty
/// file, NaN or infinite positions, out-of-range indices.
Scene read_scene(const std::string& path);

/// Writes `scene` atomically, choosing the format by extension ("-" writes
/// .glb to standard output). For a scene read from glTF, everything a tool
/// did not change (nodes, materials, textures, unknown extensions, extras)
/// is written back as it was read; the meshes' attributes and indices are
/// written from Scene::meshes, and the atlas settings to asset.extras.lightmap.
void write_scene(const std::string& path, const Scene& scene);

}  // namespace lm::scene
