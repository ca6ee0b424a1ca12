#include "atlas/lscm.h"

#include <Eigen/SparseCholesky>

#include "atlas/flat_triangles.h"
#include "atlas/injectivity.h"

namespace lm::atlas {
namespace {

// The energy's Hessian over the free unknowns, the pinned ones moved to the
// right-hand side. Unknown 2v is the u of vertex v, 2v + 1 its v.
struct PinnedSystem {
  std::vector<int> index;     // per unknown: its row among the free ones, -1 when pinned
  std::vector<double> value;  // per unknown: its value when pinned
  Eigen::VectorXd rhs;
  std::vector<Eigen::Triplet<double>> entries;

  // Adds h to the Hessian entry (r, s).
  void add(int r, int s, double h) {
    if (index[r] < 0) return;
    if (index[s] >= 0)
      entries.emplace_back(index[r], index[s], h);
    else
      rhs[index[r]] -= h * value[s];
  }
  void add_pair(int r, int s, double h) { add(r, s, h), add(s, r, h); }
};

}  // namespace

std::array<int, 2> far_border_vertices(const ChartUV& c) {
  const auto border = chart_border(c.tri).edges;
  auto farthest_from = [&](int from) {
    int best = border[0][0];
    for (const auto& e : border)
      if ((c.xyz[e[0]] - c.xyz[from]).squaredNorm() > (c.xyz[best] - c.xyz[from]).squaredNorm()) best = e[0];
    return best;
  };
  const int a = farthest_from(border[0][0]);
  return {a, farthest_from(a)};
}

std::vector<Eigen::Vector2d> lscm_uvs(const ChartUV& c, const std::array<int, 2>& pinned) {
  const int n = int(c.xyz.size());
  if (pinned[0] == pinned[1]) return {};
  PinnedSystem system{std::vector<int>(2 * size_t(n), -1), std::vector<double>(2 * size_t(n), 0), {}, {}};
  system.value[2 * pinned[1]] = (c.xyz[pinned[1]] - c.xyz[pinned[0]]).norm();
  int free_count = 0;
  for (int v = 0; v < n; ++v)
    if (v != pinned[0] && v != pinned[1]) system.index[2 * v] = free_count++, system.index[2 * v + 1] = free_count++;
  system.rhs = Eigen::VectorXd::Zero(free_count);
  system.entries.reserve(36 * c.tri.size());  // at most 12 pairs of entries per edge of a triangle
  // Per triangle E = ¼ Σ cot_k |U_i − U_j|² − ½ Σ (u_i v_j − u_j v_i) over its edges (i, j) = (k, k+1):
  // the Dirichlet energy minus the signed UV area.
  const std::vector<FlatTriangle> tris = flat_triangles(c);
  for (size_t f = 0; f < tris.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int i = c.tri[f][k], j = c.tri[f][(k + 1) % 3];
      const double w = 0.5 * tris[f].cot[k];
      for (int axis = 0; axis < 2; ++axis) {
        system.add(2 * i + axis, 2 * i + axis, w);
        system.add(2 * j + axis, 2 * j + axis, w);
        system.add_pair(2 * i + axis, 2 * j + axis, -w);
      }
      system.add_pair(2 * i, 2 * j + 1, -0.5);
      system.add_pair(2 * j, 2 * i + 1, 0.5);
    }
  Eigen::SparseMatrix<double> M(free_count, free_count);
  M.setFromTriplets(system.entries.begin(), system.entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(M);
  if (solver.info() != Eigen::Success) return {};
  const Eigen::VectorXd x = solver.solve(system.rhs);
  if (solver.info() != Eigen::Success || !x.allFinite()) return {};
  std::vector<Eigen::Vector2d> uv(n);
  for (int v = 0; v < n; ++v)
    for (int axis = 0; axis < 2; ++axis) {
      const int r = 2 * v + axis;
      uv[v][axis] = system.index[r] >= 0 ? x[system.index[r]] : system.value[r];
    }
  return uv;
}

}  // namespace lm::atlas
