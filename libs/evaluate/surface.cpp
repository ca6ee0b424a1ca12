#include "evaluate/surface.h"

#include <string>

#include "core/error.h"

namespace lm::evaluate {

Vector3d Surface::point(int t, double b1, double b2) const {
  const Eigen::Vector3i& f = F[std::size_t(t)];
  return (1 - b1 - b2) * P[std::size_t(f[0])] + b1 * P[std::size_t(f[1])] + b2 * P[std::size_t(f[2])];
}

Vector3d Surface::normal(int t, double b1, double b2) const {
  const Eigen::Vector3i& f = F[std::size_t(t)];
  const Vector3d n =
      (1 - b1 - b2) * N[std::size_t(f[0])] + b1 * N[std::size_t(f[1])] + b2 * N[std::size_t(f[2])];
  const double length = n.norm();
  const Vector3d& ng = face_normal[std::size_t(t)];
  if (!(length > 0) || n.dot(ng) <= 0) return ng;
  return n / length;
}

Vector2d Surface::uv(int t, double b1, double b2) const {
  const Eigen::Vector3i& f = F[std::size_t(t)];
  return (1 - b1 - b2) * UV[std::size_t(f[0])] + b1 * UV[std::size_t(f[1])] + b2 * UV[std::size_t(f[2])];
}

Surface receiver_surface(const lm::scene::Scene& scene, const std::string& path, bool with_uvs) {
  Surface s;
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const lm::scene::Mesh& mesh = scene.meshes[m];
    if (!scene.is_receiver(mesh) || mesh.F.rows() == 0) continue;
    const std::string label = "mesh \"" + (mesh.name.empty() ? std::to_string(m) : mesh.name) + "\"";
    if (!mesh.V.allFinite()) throw Error(path, label + " has NaN or infinite positions");
    if (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.V.rows()) {
      throw Error(path, label + " has triangle indices out of range");
    }
    if (with_uvs && (!mesh.has_lightmap_uvs() || !mesh.UV1.allFinite())) {
      throw Error(path, label + " has no lightmap UVs (TEXCOORD_1)");
    }
    const int base = int(s.P.size());
    const lm::scene::MatrixX3d P = lm::scene::world_positions(mesh);
    const bool has_normals = mesh.N.rows() == mesh.V.rows();
    const lm::scene::MatrixX3d N = has_normals ? lm::scene::world_normals(mesh) : lm::scene::MatrixX3d();
    for (Eigen::Index v = 0; v < P.rows(); ++v) {
      s.P.push_back(P.row(v).transpose());
      s.N.push_back(has_normals ? Vector3d(N.row(v).transpose()) : Vector3d::Zero());
      if (with_uvs) s.UV.push_back(mesh.UV1.row(v).transpose());
    }
    const lm::scene::MatrixX3i F = lm::scene::world_faces(mesh);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Eigen::Vector3i tri = F.row(f).transpose().array() + base;
      const Vector3d& a = s.P[std::size_t(tri[0])];
      const Vector3d cross = (s.P[std::size_t(tri[1])] - a).cross(s.P[std::size_t(tri[2])] - a);
      const double length = cross.norm();
      if (!(length > 0)) continue;  // degenerate: no area to sample, nothing to find
      s.F.push_back(tri);
      s.face_normal.push_back(cross / length);
      s.area.push_back(0.5 * length);
      s.mesh.push_back(int(m));
    }
  }
  return s;
}

}  // namespace lm::evaluate
