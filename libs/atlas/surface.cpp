#include "atlas/surface.h"

#include <cstring>
#include <map>

#include <OpenMesh/Core/System/omstream.hh>

namespace lm::atlas {
namespace {

bool is_degenerate(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double twice_area = (b - a).cross(c - a).norm();
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return !(twice_area > 2e-12 * longest);
}

// Welds by exact position: the same float triple read twice stays the same.
struct PointLess {
  bool operator()(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  }
};

}  // namespace

void silence_openmesh() {
  ::omerr().disable();
  ::omlog().disable();
  ::omout().disable();
}

Surface build_surface(const scene::Mesh& mesh) {
  Surface s;
  const scene::MatrixX3d P = scene::world_positions(mesh);
  const scene::MatrixX3i F = scene::world_faces(mesh);
  std::map<Eigen::Vector3d, scene::TriMesh::VertexHandle, PointLess> welded;
  std::vector<scene::TriMesh::VertexHandle> handle(P.rows());
  for (Eigen::Index v = 0; v < P.rows(); ++v) {
    const Eigen::Vector3d p = P.row(v).transpose();
    auto it = welded.find(p);
    if (it == welded.end()) it = welded.emplace(p, s.mesh.add_vertex({p.x(), p.y(), p.z()})).first;
    handle[v] = it->second;
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const std::array<int, 3> c{F(f, 0), F(f, 1), F(f, 2)};
    const Eigen::Vector3d a = P.row(c[0]), b = P.row(c[1]), d = P.row(c[2]);
    if (is_degenerate(a, b, d) || handle[c[0]] == handle[c[1]] || handle[c[1]] == handle[c[2]] ||
        handle[c[0]] == handle[c[2]]) {
      ++s.degenerate_triangles;
      continue;
    }
    auto fh = s.mesh.add_face(handle[c[0]], handle[c[1]], handle[c[2]]);
    if (!fh.is_valid()) {
      ++s.non_manifold_faces;
      std::array<scene::TriMesh::VertexHandle, 3> own;
      for (int k = 0; k < 3; ++k) {
        const scene::TriMesh::Point p = s.mesh.point(handle[c[k]]);  // a copy: add_vertex may reallocate
        own[k] = s.mesh.add_vertex(p);
      }
      fh = s.mesh.add_face(own[0], own[1], own[2]);
    }
    // fv order starts at the face's halfedge; record which Mesh vertex sits at each corner.
    std::array<int, 3> corner{};
    int k = 0;
    for (auto v : s.mesh.fv_range(fh)) {
      const auto p = s.mesh.point(v);
      int src = c[0];
      for (int j = 0; j < 3; ++j)
        if ((P.row(c[j]).transpose() - Eigen::Vector3d(p[0], p[1], p[2])).squaredNorm() == 0) src = c[j];
      corner[k++] = src;
    }
    const Eigen::Vector3d n = (b - a).cross(d - a);
    s.source_face.push_back(int(f));
    s.corner.push_back(corner);
    s.area.push_back(0.5 * n.norm());
    s.normal.push_back(n.normalized());
  }
  return s;
}

}  // namespace lm::atlas
