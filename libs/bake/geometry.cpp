#include "bake/geometry.h"

#include <cmath>
#include <string>
#include <utility>

#include "core/error.h"

namespace lm::bake {

namespace {

const lm::scene::Material& material_of(const lm::scene::Scene& scene, const lm::scene::Mesh& mesh) {
  static const lm::scene::Material kDefault{};
  if (mesh.material < 0 || mesh.material >= int(scene.materials.size())) return kDefault;
  return scene.materials[std::size_t(mesh.material)];
}

std::string mesh_label(const lm::scene::Mesh& mesh, std::size_t index) {
  return "mesh \"" + (mesh.name.empty() ? std::to_string(index) : mesh.name) + "\"";
}

void check_mesh(const lm::scene::Mesh& mesh, std::size_t index, bool receiver, const std::string& path) {
  if (!mesh.V.allFinite()) throw Error(path, mesh_label(mesh, index) + " has NaN or infinite positions");
  if (mesh.F.size() > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.V.rows())) {
    throw Error(path, mesh_label(mesh, index) + " has triangle indices out of range");
  }
  if (!receiver || mesh.F.rows() == 0) return;
  if (!mesh.has_lightmap_uvs()) {
    throw Error(path, mesh_label(mesh, index) + " has no lightmap UVs (TEXCOORD_1); run unwrap first");
  }
  if (!mesh.UV1.allFinite() || mesh.UV1.minCoeff() < 0.0 || mesh.UV1.maxCoeff() > 1.0) {
    throw Error(path, mesh_label(mesh, index) + " has lightmap UVs (TEXCOORD_1) outside [0, 1]");
  }
}

}  // namespace

Vector3d Geometry::point(int t, double b1, double b2) const {
  const Eigen::Vector3i& f = F[std::size_t(t)];
  return (1 - b1 - b2) * P[std::size_t(f[0])] + b1 * P[std::size_t(f[1])] + b2 * P[std::size_t(f[2])];
}

Vector3d Geometry::normal(int t, double b1, double b2) const {
  const Eigen::Vector3i& f = F[std::size_t(t)];
  const Vector3d n =
      (1 - b1 - b2) * N[std::size_t(f[0])] + b1 * N[std::size_t(f[1])] + b2 * N[std::size_t(f[2])];
  const double length = n.norm();
  // No NORMAL (glTF: flat shading) or normals turned against the face: the face's own.
  if (!(length > 0) || n.dot(face_normal[std::size_t(t)]) <= 0) return face_normal[std::size_t(t)];
  return n / length;
}

Geometry flatten_scene(const lm::scene::Scene& scene, const std::string& path) {
  Geometry g;
  bool first = true;
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const lm::scene::Mesh& mesh = scene.meshes[m];
    const lm::scene::Material& material = material_of(scene, mesh);
    const bool receiver = !material.is_emitter();
    check_mesh(mesh, m, receiver, path);
    const int base = int(g.P.size());
    const Eigen::Matrix3d normal_matrix = mesh.to_world.linear().inverse().transpose();
    const bool has_normals = mesh.N.rows() == mesh.V.rows();
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
      const Vector3d p = mesh.to_world * Vector3d(mesh.V.row(v).transpose());
      g.P.push_back(p);
      g.N.push_back(has_normals ? Vector3d((normal_matrix * mesh.N.row(v).transpose()).normalized())
                                : Vector3d::Zero());
      g.UV.push_back(receiver ? Vector2d(mesh.UV1.row(v).transpose()) : Vector2d::Zero());
      g.lower = first ? p : g.lower.cwiseMin(p);
      g.upper = first ? p : g.upper.cwiseMax(p);
      first = false;
    }
    // A mirroring transform turns counter-clockwise into clockwise (glTF 2.0 §3.7.4).
    const bool mirrored = mesh.to_world.linear().determinant() < 0;
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      Eigen::Vector3i tri = mesh.F.row(f).transpose().array() + base;
      if (mirrored) std::swap(tri[1], tri[2]);
      const Vector3d cross = (g.P[std::size_t(tri[1])] - g.P[std::size_t(tri[0])])
                                 .cross(g.P[std::size_t(tri[2])] - g.P[std::size_t(tri[0])]);
      const double length = cross.norm();
      g.F.push_back(tri);
      g.face_normal.push_back(length > 0 ? Vector3d(cross / length) : Vector3d::Zero());
      g.area.push_back(0.5 * length);
      g.mesh.push_back(int(m));
      g.albedo.push_back(material.albedo);
      g.emission.push_back(receiver ? Vector3d::Zero() : material.emission);
      g.double_sided.push_back(material.double_sided);
      g.receiver.push_back(receiver && length > 0);
    }
  }
  return g;
}

}  // namespace lm::bake
