#include "scene/scene.h"

#include "core/error.h"

namespace lm::scene {
namespace {

const Material& default_material() {
  static const Material white{"default", Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(0, 0, 0), false, {}};
  return white;
}

// Area-weighted vertex normals from the faces (the cross product's length is twice the area).
MatrixX3d normals_from_faces(const MatrixX3d& V, const MatrixX3i& F, bool flip) {
  MatrixX3d N = MatrixX3d::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (flip) n = -n;
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n.transpose();
  }
  for (Eigen::Index v = 0; v < N.rows(); ++v) {
    const double length = N.row(v).norm();
    if (length > 0) N.row(v) /= length;
  }
  return N;
}

}  // namespace

const Material& Scene::material_of(const Mesh& mesh) const {
  if (mesh.material < 0 || mesh.material >= static_cast<int>(materials.size())) return default_material();
  return materials[static_cast<size_t>(mesh.material)];
}

void select_page(Scene& scene, int page, const std::string& path) {
  if (page < 0 || page >= scene.atlas.pages)
    throw Error(path, "no lightmap page " + std::to_string(page) + " (the atlas has " + std::to_string(scene.atlas.pages) +
                          (scene.atlas.pages == 1 ? " page)" : " pages)"));
  scene.page = page;
}

const Eigen::MatrixXd* vertex_colors(const Mesh& mesh) {
  const auto it = mesh.other_attributes.find("COLOR_0");
  if (it == mesh.other_attributes.end() || it->second.rows() != mesh.V.rows() || it->second.cols() < 3) return nullptr;
  return &it->second;
}

bool is_mirrored(const Mesh& mesh) { return mesh.to_world.linear().determinant() < 0.0; }

std::size_t vertex_stride_bytes(const Mesh& mesh) {
  const Eigen::Index n = mesh.V.rows();
  std::size_t floats = 3;  // POSITION
  floats += mesh.N.rows() == n ? 3 : 0;
  floats += mesh.UV0.rows() == n ? 2 : 0;
  floats += mesh.UV1.rows() == n ? 2 : 0;
  for (const auto& [name, values] : mesh.other_attributes) floats += std::size_t(values.cols());
  return floats * sizeof(float);
}

MatrixX3d world_positions(const Mesh& mesh) {
  MatrixX3d W(mesh.V.rows(), 3);
  const Eigen::Matrix3d A = mesh.to_world.linear();
  const Eigen::Vector3d t = mesh.to_world.translation();
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) W.row(v) = (A * mesh.V.row(v).transpose() + t).transpose();
  return W;
}

MatrixX3d world_normals(const Mesh& mesh) {
  if (mesh.N.rows() != mesh.V.rows() || mesh.V.rows() == 0)
    return normals_from_faces(world_positions(mesh), mesh.F, is_mirrored(mesh));
  // Normals transform with the inverse transpose, so non-uniform scale keeps them perpendicular.
  const Eigen::Matrix3d M = mesh.to_world.linear().inverse().transpose();
  MatrixX3d W(mesh.N.rows(), 3);
  for (Eigen::Index v = 0; v < mesh.N.rows(); ++v) {
    const Eigen::Vector3d n = M * mesh.N.row(v).transpose();
    const double length = n.norm();
    W.row(v) = (length > 0 ? Eigen::Vector3d(n / length) : n).transpose();
  }
  return W;
}

MatrixX3i world_faces(const Mesh& mesh) {
  if (!is_mirrored(mesh)) return mesh.F;
  MatrixX3i F = mesh.F;
  F.col(1).swap(F.col(2));
  return F;
}

}  // namespace lm::scene
