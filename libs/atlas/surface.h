// The surface a mesh's charts are grown on: the receiver triangles of one
// scene mesh in world space, welded by position into OpenMesh's half-edge
// structure (glTF splits vertices at normal and UV seams; charts must not
// stop there). Faces OpenMesh cannot add (non-manifold edges or vertices)
// get their own vertices and so become charts of their own; degenerate
// (zero-area) triangles are left out and counted.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "scene/openmesh_mesh.h"
#include "scene/scene.h"

namespace lm::atlas {

struct Surface {
  scene::TriMesh mesh;  ///< welded, world space (metres); face i is source face faces[i]
  std::vector<int> source_face;                ///< #faces: row of Mesh::F
  std::vector<std::array<int, 3>> corner;      ///< #faces: Mesh vertex at each TriMesh face corner (fv order)
  std::vector<Eigen::Vector3d> normal;         ///< #faces: unit face normal (world)
  std::vector<double> area;                    ///< #faces: m²
  int degenerate_triangles = 0;                ///< left out: zero or near-zero area
  int non_manifold_faces = 0;                  ///< added with their own vertices
};

/// OpenMesh reports refused faces on its own streams; libraries never print
/// (STYLE.md §9). Call before building surfaces, outside parallel code.
void silence_openmesh();

/// Builds the surface of `mesh` (world space through to_world, CCW front).
/// A triangle is degenerate when its area is below 1e-12 of its longest
/// edge squared (a scale-free test, so units do not matter).
Surface build_surface(const scene::Mesh& mesh);

}  // namespace lm::atlas
