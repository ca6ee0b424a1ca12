#include "atlas/arap.h"

#include <array>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <Eigen/SparseCholesky>

namespace lm::atlas {
namespace {

// Cotangents below this are clamped: obtuse angles give negative weights,
// and the system must stay positive definite.
constexpr double kMinCotangent = 1e-4;

struct Triangle {
  std::array<Eigen::Vector2d, 3> x;  // isometric 2D copy of the surface triangle
  std::array<double, 3> cot;         // cot of the angle opposite edge (k, k+1)
};

std::vector<Triangle> isometric_triangles(const ChartUV& c) {
  std::vector<Triangle> out(c.tri.size());
  for (size_t f = 0; f < c.tri.size(); ++f) {
    const Eigen::Vector3d &p0 = c.xyz[c.tri[f][0]], &p1 = c.xyz[c.tri[f][1]], &p2 = c.xyz[c.tri[f][2]];
    const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0;
    const double l1 = e1.norm();
    const Eigen::Vector3d u = e1 / l1;
    Triangle& t = out[f];
    t.x = {Eigen::Vector2d(0, 0), Eigen::Vector2d(l1, 0), Eigen::Vector2d(e2.dot(u), e1.cross(e2).norm() / l1)};
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d a = t.x[k] - t.x[(k + 2) % 3], b = t.x[(k + 1) % 3] - t.x[(k + 2) % 3];
      const double cross = std::abs(a.x() * b.y() - a.y() * b.x());
      t.cot[k] = std::max(kMinCotangent, cross > 0 ? a.dot(b) / cross : 0.0);
    }
  }
  return out;
}

// The rotation closest to the Jacobian of triangle t's map from x to uv.
Eigen::Matrix2d best_rotation(const Triangle& t, const std::array<Eigen::Vector2d, 3>& uv) {
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  for (int k = 0; k < 3; ++k)
    S += t.cot[k] * (uv[k] - uv[(k + 1) % 3]) * (t.x[k] - t.x[(k + 1) % 3]).transpose();
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0) U.col(1) = -U.col(1);
  return U * svd.matrixV().transpose();
}

}  // namespace

std::vector<Eigen::Vector2d> arap_uvs(const ChartUV& c, int iterations) {
  const int n = int(c.xyz.size());
  const std::vector<Triangle> tris = isometric_triangles(c);
  // Vertex 0 stays where it is (the energy does not see translation);
  // unknown i is vertex i + 1.
  std::vector<Eigen::Triplet<double>> entries;
  for (size_t f = 0; f < tris.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int i = c.tri[f][k], j = c.tri[f][(k + 1) % 3];
      const double w = tris[f].cot[k];
      if (i > 0) entries.emplace_back(i - 1, i - 1, w);
      if (j > 0) entries.emplace_back(j - 1, j - 1, w);
      if (i > 0 && j > 0) entries.emplace_back(i - 1, j - 1, -w), entries.emplace_back(j - 1, i - 1, -w);
    }
  Eigen::SparseMatrix<double> L(n - 1, n - 1);
  L.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(L);
  if (solver.info() != Eigen::Success) return {};
  std::vector<Eigen::Vector2d> uv = c.uv;
  Eigen::MatrixX2d b(n - 1, 2);
  for (int it = 0; it < iterations; ++it) {
    b.setZero();
    for (size_t f = 0; f < tris.size(); ++f) {
      const auto& t = c.tri[f];
      const Eigen::Matrix2d R = best_rotation(tris[f], {uv[t[0]], uv[t[1]], uv[t[2]]});
      for (int k = 0; k < 3; ++k) {
        const int i = t[k], j = t[(k + 1) % 3];
        const double w = tris[f].cot[k];
        const Eigen::Vector2d d = w * (R * (tris[f].x[k] - tris[f].x[(k + 1) % 3]));
        // The pinned vertex's term moves to the right-hand side.
        if (i > 0) b.row(i - 1) += (j == 0 ? Eigen::Vector2d(d + w * uv[0]) : d).transpose();
        if (j > 0) b.row(j - 1) += (i == 0 ? Eigen::Vector2d(w * uv[0] - d) : Eigen::Vector2d(-d)).transpose();
      }
    }
    const Eigen::MatrixX2d x = solver.solve(b);
    if (solver.info() != Eigen::Success || !x.allFinite()) return {};
    for (int v = 1; v < n; ++v) uv[v] = x.row(v - 1).transpose();
  }
  return uv;
}

}  // namespace lm::atlas
