#include "scene/openmesh_mesh.h"

#include <gtest/gtest.h>

namespace lm::scene {
namespace {

// Two triangles forming the unit square in z = 0, with every kind of attribute.
Mesh square() {
  Mesh mesh;
  mesh.name = "square";
  mesh.material = 3;
  mesh.gltf_node = 1;
  mesh.gltf_mesh = 2;
  mesh.gltf_primitive = 0;
  mesh.V.resize(4, 3);
  mesh.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  mesh.N.resize(4, 3);
  mesh.N << 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 1, 0;
  mesh.UV0.resize(4, 2);
  mesh.UV0 << 0, 0, 1, 0, 1, 1, 0, 1;
  mesh.UV1.resize(4, 2);
  mesh.UV1 << 0.1, 0.1, 0.4, 0.1, 0.4, 0.4, 0.1, 0.4;
  Eigen::MatrixXd color(4, 4);
  color << 1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 0.5;
  mesh.other_attributes["COLOR_0"] = color;
  Eigen::MatrixXd joints(4, 4);
  joints << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16;
  mesh.other_attributes["JOINTS_0"] = joints;
  mesh.F.resize(2, 3);
  mesh.F << 0, 1, 2, 0, 2, 3;
  mesh.to_world = Eigen::Translation3d(0, 0, 5) * Eigen::Scaling(2.0, 2.0, 2.0);
  return mesh;
}

void expect_same_mesh(const Mesh& a, const Mesh& b) {
  EXPECT_EQ(a.V, b.V);
  EXPECT_EQ(a.N, b.N);
  EXPECT_EQ(a.UV0, b.UV0);
  EXPECT_EQ(a.UV1, b.UV1);
  EXPECT_EQ(a.F, b.F);
  ASSERT_EQ(a.other_attributes.size(), b.other_attributes.size());
  for (const auto& [name, values] : a.other_attributes) EXPECT_EQ(values, b.other_attributes.at(name)) << name;
  EXPECT_EQ(a.material, b.material);
  EXPECT_EQ(a.gltf_mesh, b.gltf_mesh);
  EXPECT_TRUE(a.to_world.isApprox(b.to_world));
}

TEST(OpenMeshMesh, RoundTripKeepsEveryAttributeBitExactly) {
  const Mesh mesh = square();
  const TriMesh trimesh = to_openmesh(mesh);
  EXPECT_EQ(trimesh.n_vertices(), 4u);
  EXPECT_EQ(trimesh.n_faces(), 2u);
  expect_same_mesh(from_openmesh(trimesh, mesh), mesh);
}

TEST(OpenMeshMesh, WorldFrameHoldsWorldPointsAndComesBack) {
  const Mesh mesh = square();
  const TriMesh trimesh = to_openmesh(mesh, Frame::World);
  const auto p = trimesh.point(trimesh.vertex_handle(2));
  EXPECT_DOUBLE_EQ(p[0], 2.0);
  EXPECT_DOUBLE_EQ(p[1], 2.0);
  EXPECT_DOUBLE_EQ(p[2], 5.0);
  expect_same_mesh(from_openmesh(trimesh, mesh, Frame::World), mesh);
}

TEST(OpenMeshMesh, SplittingAVertexAtASeamCopiesAllItsAttributes) {
  const Mesh mesh = square();
  TriMesh trimesh = to_openmesh(mesh);
  // Give face 1 its own copy of vertex 0 and move that copy in UV1, as a seam split does.
  OpenMesh::VPropHandleT<int> source;
  ASSERT_TRUE(trimesh.get_property_handle(source, kSourceVertexProperty));
  const TriMesh::Point corner = trimesh.point(trimesh.vertex_handle(0));  // a copy: add_vertex reallocates
  const auto copy = trimesh.add_vertex(corner);
  trimesh.property(source, copy) = 0;
  trimesh.set_texcoord2D(copy, TriMesh::TexCoord2D(0.9, 0.9));
  const auto f1 = trimesh.face_handle(1);
  trimesh.delete_face(f1, false);
  trimesh.add_face(copy, trimesh.vertex_handle(2), trimesh.vertex_handle(3));
  trimesh.garbage_collection();

  const Mesh split = from_openmesh(trimesh, mesh);
  ASSERT_EQ(split.vertex_count(), 5);
  ASSERT_EQ(split.triangle_count(), 2);
  const std::vector<int> origin = source_vertices(trimesh);
  for (int v = 0; v < 5; ++v) {
    const int s = origin[static_cast<size_t>(v)];
    EXPECT_EQ(split.V.row(v), mesh.V.row(s));
    EXPECT_EQ(split.N.row(v), mesh.N.row(s));
    EXPECT_EQ(split.UV0.row(v), mesh.UV0.row(s));
    EXPECT_EQ(split.other_attributes.at("COLOR_0").row(v), mesh.other_attributes.at("COLOR_0").row(s));
  }
  EXPECT_EQ(split.UV1(4, 0), 0.9);
}

TEST(OpenMeshMesh, NonManifoldEdgeKeepsEveryFaceBySplittingVertices) {
  Mesh fan;
  fan.V.resize(5, 3);
  fan.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
  fan.F.resize(3, 3);
  fan.F << 0, 1, 2, 1, 0, 3, 0, 1, 4;  // three faces on edge 0-1
  const TriMesh trimesh = to_openmesh(fan);
  EXPECT_EQ(trimesh.n_faces(), 3u);
  EXPECT_GT(trimesh.n_vertices(), 5u);
  const std::vector<int> faces = source_faces(trimesh);
  EXPECT_EQ(faces, (std::vector<int>{0, 1, 2}));
  const Mesh back = from_openmesh(trimesh, fan);
  EXPECT_EQ(back.triangle_count(), 3);
  for (int f = 0; f < 3; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(back.V.row(back.F(f, k)), fan.V.row(fan.F(f, k)));
}

TEST(OpenMeshMesh, InterpolatedVertexBlendsAttributesAndRenormalisesNormals) {
  Mesh mesh = square();
  const int v = interpolate(mesh, 2, 3, 0.5);  // normals (1,0,0) and (0,1,0)
  ASSERT_EQ(v, 4);
  ASSERT_EQ(mesh.vertex_count(), 5);
  EXPECT_EQ(mesh.V.row(4), Eigen::RowVector3d(0.5, 1, 0));
  EXPECT_NEAR(mesh.N(4, 0), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(mesh.N(4, 1), std::sqrt(0.5), 1e-15);
  EXPECT_DOUBLE_EQ(mesh.UV0(4, 0), 0.5);
  EXPECT_DOUBLE_EQ(mesh.UV1(4, 0), 0.25);
  EXPECT_DOUBLE_EQ(mesh.UV1(4, 1), 0.4);
  EXPECT_DOUBLE_EQ(mesh.other_attributes.at("COLOR_0")(4, 3), 0.75);
  EXPECT_EQ(mesh.other_attributes.at("COLOR_0").rows(), 5);
  // Joint indices cannot be blended: they come from one vertex (the first on a tie).
  EXPECT_EQ(mesh.other_attributes.at("JOINTS_0").row(4), mesh.other_attributes.at("JOINTS_0").row(2));
}

TEST(OpenMeshMesh, WithVerticesFromDuplicatesRowsAndTakesNewFaces) {
  const Mesh mesh = square();
  MatrixX3i F(1, 3);
  F << 2, 1, 0;
  const Mesh out = with_vertices_from(mesh, {3, 3, 0}, F);
  ASSERT_EQ(out.vertex_count(), 3);
  EXPECT_EQ(out.V.row(1), mesh.V.row(3));
  EXPECT_EQ(out.UV1.row(2), mesh.UV1.row(0));
  EXPECT_EQ(out.other_attributes.at("JOINTS_0").row(0), mesh.other_attributes.at("JOINTS_0").row(3));
  EXPECT_EQ(out.F, F);
  EXPECT_EQ(out.name, "square");
  EXPECT_EQ(out.gltf_node, 1);
}

}  // namespace
}  // namespace lm::scene
