// Meshes in OpenMesh's half-edge structure, where topology matters (charts,
// seams, refinement), and the vertex operations that keep every attribute of
// a Mesh (normals, both UV sets, other_attributes) through vertex splits and
// edge refinement. The unwrapper splits vertices at seams; the remapper
// inserts vertices on edges; both go through these helpers so that no
// attribute is lost on the way back to glTF.
#pragma once

#include <array>
#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "scene/scene.h"

namespace lm::scene {

/// Double precision points and normals, 2D double texture coordinates (the lightmap UVs).
struct OpenMeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  using TexCoord2D = OpenMesh::Vec2d;
  VertexAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal |
                   OpenMesh::Attributes::TexCoord2D);
  HalfedgeAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::PrevHalfedge);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMeshTraits>;

/// Per-vertex int property: the Mesh vertex a TriMesh vertex came from (-1 = new).
inline constexpr const char* kSourceVertexProperty = "lm:source_vertex";
/// Per-face int property: the Mesh face (row of F) a TriMesh face came from (-1 = new).
inline constexpr const char* kSourceFaceProperty = "lm:source_face";

/// Which space a TriMesh's points and normals are in.
enum class Frame { Local, World };

/// Builds the half-edge mesh of `mesh`: TriMesh vertex i is Mesh vertex i and
/// face j is row j of F, in order, with the source properties set. Points and
/// normals are local or world (world_positions / world_normals, winding from
/// world_faces). Texcoords hold UV1 (zeros when the mesh has none). A face
/// that OpenMesh cannot add (a non-manifold edge or vertex) gets copies of
/// its three vertices, with the copies' source vertex set, so no face is lost.
TriMesh to_openmesh(const Mesh& mesh, Frame frame = Frame::Local);

/// The Mesh of a TriMesh made by to_openmesh from `source` (and maybe edited):
/// a vertex whose source vertex is s ≥ 0 copies every attribute of source
/// vertex s (position, normal, UV0, other_attributes exactly); a new vertex
/// (-1) takes its position and normal from the TriMesh (brought back to local
/// space for Frame::World) and zeros for UV0 and other attributes. UV1 always
/// comes from the TriMesh texcoords. Faces are the TriMesh's undeleted faces,
/// in order (the winding undone for mirrored World meshes). Name, material,
/// to_world and glTF origin come from `source`.
Mesh from_openmesh(const TriMesh& trimesh, const Mesh& source, Frame frame = Frame::Local);

/// The source vertex of every TriMesh vertex (#vertices, -1 = new).
std::vector<int> source_vertices(const TriMesh& trimesh);
/// The source face of every TriMesh face (#faces, -1 = new).
std::vector<int> source_faces(const TriMesh& trimesh);

/// A new vertex as a weighted blend of up to three vertices of a mesh
/// (weights sum to 1); unused slots have weight 0.
struct VertexBlend {
  std::array<int, 3> vertex{0, 0, 0};
  std::array<double, 3> weight{1, 0, 0};

  static VertexBlend copy(int v) { return {{v, v, v}, {1, 0, 0}}; }
  /// (1 - t)·a + t·b
  static VertexBlend between(int a, int b, double t) { return {{a, b, a}, {1 - t, t, 0}}; }
};

/// A mesh whose vertex i copies every attribute of source vertex
/// source_vertex[i] (a vertex split); faces `F` index the new vertices.
/// Name, material, to_world and glTF origin come from `source`.
Mesh with_vertices_from(const Mesh& source, const std::vector<int>& source_vertex, const MatrixX3i& F);

/// A mesh whose vertex i is the blend `vertices[i]` of source vertices:
/// positions, UV0, UV1 and other attributes blend linearly; normals (and
/// TANGENT's xyz) are renormalised; integer-like attributes (JOINTS_n) and
/// TANGENT's handedness come from the heaviest vertex. Faces `F` index the
/// new vertices.
Mesh with_blended_vertices(const Mesh& source, const std::vector<VertexBlend>& vertices, const MatrixX3i& F);

/// Appends the vertex (1 - t)·a + t·b to `mesh` (every attribute, as
/// with_blended_vertices) and returns its index. One resize per call: for
/// many new vertices build a VertexBlend list instead.
int interpolate(Mesh& mesh, int a, int b, double t);

}  // namespace lm::scene
