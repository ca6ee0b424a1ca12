// The receivers of a scene as evaluate samples them: every receiver
// triangle in world space with its area, geometric normal and shading
// normals (CONVENTIONS.md "Scenes and meshes": emitters are lights, not
// receivers). Built from lm::scene::Scene alone, so that a scene without
// lightmap UVs (the ground truth) can be evaluated.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "scene/scene.h"

namespace lm::evaluate {

using Vector2d = Eigen::Vector2d;
using Vector3d = Eigen::Vector3d;

/// World-space triangles; triangle t has corners P[F[t][k]].
struct Surface {
  std::vector<Vector3d> P;            ///< #V world positions, metres
  std::vector<Vector3d> N;            ///< #V world unit shading normals (zero when absent)
  std::vector<Vector2d> UV;           ///< #V lightmap UVs (TEXCOORD_1), or empty when not asked
  std::vector<Eigen::Vector3i> F;     ///< #F corners, counter-clockwise = front
  std::vector<Vector3d> face_normal;  ///< #F unit geometric normals
  std::vector<double> area;           ///< #F areas, m²
  std::vector<int> mesh;              ///< #F index of the scene mesh

  int triangle_count() const { return int(F.size()); }
  /// World point at barycentrics (b1, b2) of triangle t.
  Vector3d point(int t, double b1, double b2) const;
  /// Unit shading normal at (b1, b2): the interpolated vertex normals, or the
  /// face normal when the mesh has none or they turn against the face.
  Vector3d normal(int t, double b1, double b2) const;
  /// Lightmap UV at (b1, b2) (requires UV).
  Vector2d uv(int t, double b1, double b2) const;
};

/// The non-degenerate receiver triangles of `scene` (emitters left out).
/// With `with_uvs`, receivers must carry TEXCOORD_1: throws
/// lm::Error(`path`, ...) naming the mesh when one has none.
Surface receiver_surface(const lm::scene::Scene& scene, const std::string& path, bool with_uvs);

}  // namespace lm::evaluate
