#include "scene/openmesh_mesh.h"

#include <OpenMesh/Core/System/omstream.hh>
#include <cassert>

namespace lm::scene {
namespace {

// Libraries never print: OpenMesh reports refused faces on omerr.
// Every time: OpenMesh's OM writer turns its log stream back on.
void silence_openmesh() {
  ::omerr().disable();
  ::omlog().disable();
  ::omout().disable();
}

template <class Handle>
Handle property_handle(const TriMesh& trimesh, const char* name) {
  Handle handle;
  trimesh.get_property_handle(handle, name);
  return handle;
}

bool is_integer_attribute(const std::string& name) { return name.rfind("JOINTS_", 0) == 0; }

int heaviest(const VertexBlend& blend) {
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (blend.weight[k] > blend.weight[best]) best = k;
  return blend.vertex[best];
}

template <class Matrix>
Matrix blend_rows(const Matrix& source, const std::vector<VertexBlend>& vertices) {
  Matrix out(static_cast<Eigen::Index>(vertices.size()), source.cols());
  for (size_t i = 0; i < vertices.size(); ++i) {
    const VertexBlend& b = vertices[i];
    out.row(static_cast<Eigen::Index>(i)) = b.weight[0] * source.row(b.vertex[0]);
    for (int k = 1; k < 3; ++k)
      if (b.weight[k] != 0.0) out.row(static_cast<Eigen::Index>(i)) += b.weight[k] * source.row(b.vertex[k]);
  }
  return out;
}

template <class Matrix>
Matrix heaviest_rows(const Matrix& source, const std::vector<VertexBlend>& vertices) {
  Matrix out(static_cast<Eigen::Index>(vertices.size()), source.cols());
  for (size_t i = 0; i < vertices.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = source.row(heaviest(vertices[i]));
  return out;
}

template <class Matrix>
void normalize_rows(Matrix& M, Eigen::Index columns) {
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    const double length = M.row(r).head(columns).norm();
    if (length > 0) M.row(r).head(columns) /= length;
  }
}

Mesh with_same_origin(const Mesh& source) {
  Mesh out;
  out.name = source.name;
  out.material = source.material;
  out.lightmap_page = source.lightmap_page;
  out.to_world = source.to_world;
  out.gltf_node = source.gltf_node;
  out.gltf_mesh = source.gltf_mesh;
  out.gltf_primitive = source.gltf_primitive;
  return out;
}

// Adds face `f`, duplicating its corners when OpenMesh refuses it (non-manifold).
void add_face_or_split(TriMesh& trimesh, const std::array<int, 3>& corners, int f,
                       OpenMesh::VPropHandleT<int> source_vertex, OpenMesh::FPropHandleT<int> source_face) {
  std::array<TriMesh::VertexHandle, 3> v;
  for (int k = 0; k < 3; ++k) v[k] = trimesh.vertex_handle(static_cast<unsigned>(corners[k]));
  TriMesh::FaceHandle face = trimesh.add_face(v[0], v[1], v[2]);
  if (!face.is_valid()) {
    for (int k = 0; k < 3; ++k) {
      // Copies first: add_vertex may reallocate the arrays these would refer into.
      const TriMesh::Point point = trimesh.point(v[k]);
      const TriMesh::Normal normal = trimesh.normal(v[k]);
      const TriMesh::TexCoord2D uv = trimesh.texcoord2D(v[k]);
      const TriMesh::VertexHandle copy = trimesh.add_vertex(point);
      trimesh.set_normal(copy, normal);
      trimesh.set_texcoord2D(copy, uv);
      trimesh.property(source_vertex, copy) = trimesh.property(source_vertex, v[k]);
      v[k] = copy;
    }
    face = trimesh.add_face(v[0], v[1], v[2]);
  }
  assert(face.is_valid());
  trimesh.property(source_face, face) = f;
}

}  // namespace

TriMesh to_openmesh(const Mesh& mesh, Frame frame) {
  silence_openmesh();
  TriMesh trimesh;
  OpenMesh::VPropHandleT<int> source_vertex;
  OpenMesh::FPropHandleT<int> source_face;
  trimesh.add_property(source_vertex, kSourceVertexProperty);
  trimesh.add_property(source_face, kSourceFaceProperty);

  const bool world = frame == Frame::World;
  const MatrixX3d V = world ? world_positions(mesh) : mesh.V;
  const MatrixX3d N = world ? world_normals(mesh) : mesh.N;
  const MatrixX3i F = world ? world_faces(mesh) : mesh.F;
  const bool has_normals = N.rows() == V.rows();
  const bool has_uv1 = mesh.UV1.rows() == V.rows();
  trimesh.reserve(static_cast<size_t>(V.rows()), static_cast<size_t>(3 * F.rows()), static_cast<size_t>(F.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const TriMesh::VertexHandle v = trimesh.add_vertex(TriMesh::Point(V(i, 0), V(i, 1), V(i, 2)));
    trimesh.set_normal(v, has_normals ? TriMesh::Normal(N(i, 0), N(i, 1), N(i, 2)) : TriMesh::Normal(0, 0, 0));
    trimesh.set_texcoord2D(v, has_uv1 ? TriMesh::TexCoord2D(mesh.UV1(i, 0), mesh.UV1(i, 1)) : TriMesh::TexCoord2D(0, 0));
    trimesh.property(source_vertex, v) = static_cast<int>(i);
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    add_face_or_split(trimesh, {F(f, 0), F(f, 1), F(f, 2)}, static_cast<int>(f), source_vertex, source_face);
  // Face normals only to make the missing vertex normals: refinement never
  // reads them, and computing them was an eighth of building its mesh.
  if (!has_normals) {
    trimesh.update_face_normals();
    trimesh.update_vertex_normals();
  }
  return trimesh;
}

std::vector<int> source_vertices(const TriMesh& trimesh) {
  const auto handle = property_handle<OpenMesh::VPropHandleT<int>>(trimesh, kSourceVertexProperty);
  std::vector<int> out(trimesh.n_vertices(), -1);
  if (!handle.is_valid()) return out;
  for (const auto v : trimesh.all_vertices()) out[static_cast<size_t>(v.idx())] = trimesh.property(handle, v);
  return out;
}

std::vector<int> source_faces(const TriMesh& trimesh) {
  const auto handle = property_handle<OpenMesh::FPropHandleT<int>>(trimesh, kSourceFaceProperty);
  std::vector<int> out(trimesh.n_faces(), -1);
  if (!handle.is_valid()) return out;
  for (const auto f : trimesh.all_faces()) out[static_cast<size_t>(f.idx())] = trimesh.property(handle, f);
  return out;
}

Mesh from_openmesh(const TriMesh& trimesh, const Mesh& source, Frame frame) {
  const std::vector<int> sources = source_vertices(trimesh);
  // Keep only vertices that an undeleted face uses, in TriMesh order.
  std::vector<int> new_index(trimesh.n_vertices(), -1);
  for (const auto f : trimesh.faces())
    for (const auto v : trimesh.fv_range(f)) new_index[static_cast<size_t>(v.idx())] = 0;
  std::vector<int> kept;
  for (size_t v = 0; v < new_index.size(); ++v)
    if (new_index[v] == 0) {
      new_index[v] = static_cast<int>(kept.size());
      kept.push_back(static_cast<int>(v));
    }
  std::vector<std::array<int, 3>> faces;
  faces.reserve(trimesh.n_faces());
  for (const auto f : trimesh.faces()) {
    std::array<int, 3> face{};
    size_t k = 0;
    for (const auto v : trimesh.fv_range(f))
      if (k < 3) face[k++] = new_index[static_cast<size_t>(v.idx())];
    faces.push_back(face);
  }
  const bool world = frame == Frame::World;
  const bool swap = world && is_mirrored(source);
  MatrixX3i F(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) {
    const auto& c = faces[f];
    F.row(static_cast<Eigen::Index>(f)) << c[0], swap ? c[2] : c[1], swap ? c[1] : c[2];
  }

  std::vector<int> copy_from(kept.size());
  for (size_t i = 0; i < kept.size(); ++i) copy_from[i] = std::max(0, sources[static_cast<size_t>(kept[i])]);
  Mesh out = source.V.rows() > 0 ? with_vertices_from(source, copy_from, F) : with_same_origin(source);
  out.F = F;

  const Eigen::Affine3d to_local = source.to_world.inverse();
  const Eigen::Matrix3d normal_to_local = source.to_world.linear().transpose();
  out.UV1.resize(static_cast<Eigen::Index>(kept.size()), 2);
  if (out.V.rows() != static_cast<Eigen::Index>(kept.size())) out.V.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i) {
    const auto v = trimesh.vertex_handle(static_cast<unsigned>(kept[i]));
    const auto r = static_cast<Eigen::Index>(i);
    const auto uv = trimesh.texcoord2D(v);
    out.UV1.row(r) << uv[0], uv[1];
    if (sources[static_cast<size_t>(kept[i])] >= 0 && source.V.rows() > 0) continue;
    const auto p = trimesh.point(v);
    Eigen::Vector3d position(p[0], p[1], p[2]);
    if (world) position = to_local * position;
    out.V.row(r) = position.transpose();
    if (out.N.rows() == out.V.rows()) {
      const auto n = trimesh.normal(v);
      Eigen::Vector3d normal(n[0], n[1], n[2]);
      if (world) normal = (normal_to_local * normal).normalized();
      out.N.row(r) = normal.transpose();
    }
    if (out.UV0.rows() == out.V.rows()) out.UV0.row(r).setZero();
    for (auto& [name, values] : out.other_attributes) values.row(r).setZero();
  }
  return out;
}

Mesh with_vertices_from(const Mesh& source, const std::vector<int>& source_vertex, const MatrixX3i& F) {
  std::vector<VertexBlend> blends;
  blends.reserve(source_vertex.size());
  for (const int v : source_vertex) blends.push_back(VertexBlend::copy(v));
  return with_blended_vertices(source, blends, F);
}

Mesh with_blended_vertices(const Mesh& source, const std::vector<VertexBlend>& vertices, const MatrixX3i& F) {
  Mesh out = with_same_origin(source);
  const Eigen::Index n = source.V.rows();
  out.V = blend_rows(source.V, vertices);
  if (source.N.rows() == n) {
    out.N = blend_rows(source.N, vertices);
    normalize_rows(out.N, 3);
  }
  if (source.UV0.rows() == n) out.UV0 = blend_rows(source.UV0, vertices);
  if (source.UV1.rows() == n) out.UV1 = blend_rows(source.UV1, vertices);
  for (const auto& [name, values] : source.other_attributes) {
    if (values.rows() != n) continue;
    if (is_integer_attribute(name)) {
      out.other_attributes[name] = heaviest_rows(values, vertices);
      continue;
    }
    Eigen::MatrixXd blended = blend_rows(values, vertices);
    if (name == "TANGENT" && values.cols() == 4) {
      normalize_rows(blended, 3);
      blended.col(3) = heaviest_rows(values, vertices).col(3);
    }
    out.other_attributes[name] = std::move(blended);
  }
  out.F = F;
  return out;
}

int interpolate(Mesh& mesh, int a, int b, double t) {
  const Mesh one = with_blended_vertices(mesh, {VertexBlend::between(a, b, t)}, MatrixX3i(0, 3));
  const Eigen::Index row = mesh.V.rows();
  auto append = [row](auto& target, const auto& value) {
    if (target.rows() != row) return;
    target.conservativeResize(row + 1, Eigen::NoChange);
    target.row(row) = value.row(0);
  };
  if (mesh.N.rows() == row) append(mesh.N, one.N);
  if (mesh.UV0.rows() == row) append(mesh.UV0, one.UV0);
  if (mesh.UV1.rows() == row) append(mesh.UV1, one.UV1);
  for (auto& [name, values] : mesh.other_attributes)
    if (values.rows() == row) append(values, one.other_attributes.at(name));
  append(mesh.V, one.V);
  return static_cast<int>(row);
}

}  // namespace lm::scene
