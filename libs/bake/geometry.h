// The scene as the baker sees it: every triangle of every mesh in world
// space, with its lightmap UVs, shading normals and material terms
// (CONVENTIONS.md "Scenes and meshes"). Built once from lm::scene::Scene;
// triangle t here is primitive t of the trace scene.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "scene/scene.h"

namespace lm::bake {

using Vector2d = Eigen::Vector2d;
using Vector3d = Eigen::Vector3d;

struct Geometry {
  std::vector<Vector3d> P;   ///< #V world positions, metres
  std::vector<Vector3d> N;   ///< #V world unit shading normals
  std::vector<Vector2d> UV;  ///< #V lightmap UVs (TEXCOORD_1); zero for non-receivers
  std::vector<Eigen::Vector3i> F;  ///< #F triangles into P, counter-clockwise = front
  std::vector<Vector3d> face_normal;  ///< #F unit geometric normals (zero when degenerate)
  std::vector<double> area;           ///< #F areas, m²
  std::vector<int> mesh;              ///< #F index of the scene mesh
  std::vector<Vector3d> albedo;       ///< #F diffuse albedo
  std::vector<Vector3d> emission;     ///< #F radiance, nits (zero for receivers)
  std::vector<char> double_sided;     ///< #F material is double sided
  std::vector<char> receiver;         ///< #F gets lightmap texels
  Vector3d lower{0, 0, 0}, upper{0, 0, 0};  ///< bounding box, metres

  int triangle_count() const { return int(F.size()); }
  /// World point at barycentrics (b1, b2) of triangle t.
  Vector3d point(int t, double b1, double b2) const;
  /// Unit shading normal at barycentrics (b1, b2) of triangle t.
  Vector3d normal(int t, double b1, double b2) const;
};

/// Flattens `scene` into world-space triangles. Every receiver mesh must
/// have lightmap UVs in [0, 1]; throws lm::Error(`path`, ...) naming the mesh
/// when one has none ("run unwrap first"), has UVs outside [0, 1] or
/// non-finite positions.
Geometry flatten_scene(const lm::scene::Scene& scene, const std::string& path);

}  // namespace lm::bake
