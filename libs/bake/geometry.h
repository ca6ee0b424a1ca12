// The scene as the baker sees it: every triangle of every mesh in world
// space (lm::trace::world_triangles), with its lightmap UVs, shading normals
// and material terms (CONVENTIONS.md "Scenes and meshes"). Built once from
// lm::scene::Scene; triangle t here is primitive t of the trace scene.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "scene/scene.h"
#include "trace/world_triangles.h"

namespace lm::bake {

using Vector2d = Eigen::Vector2d;
using Vector3d = Eigen::Vector3d;

/// The world triangles (trace::world_triangles) with the baker's material terms.
struct Geometry : lm::trace::WorldTriangles {
  std::vector<Vector3d> albedo;       ///< #F diffuse albedo
  std::vector<Vector3d> emission;     ///< #F radiance, nits (zero for receivers)
  std::vector<char> double_sided;     ///< #F material is double sided
  std::vector<char> receiver;         ///< #F gets lightmap texels
  Vector3d lower{0, 0, 0}, upper{0, 0, 0};  ///< bounding box, metres
};

/// Flattens `scene` into world-space triangles. Every receiver mesh must
/// have lightmap UVs in [0, 1]; throws lm::Error(`path`, ...) naming the mesh
/// when one has none ("run unwrap first"), has UVs outside [0, 1] or
/// non-finite positions.
Geometry flatten_scene(const lm::scene::Scene& scene, const std::string& path);

}  // namespace lm::bake
