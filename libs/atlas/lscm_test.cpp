#include "atlas/lscm.h"

#include <cmath>

#include <complex>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/LSCM_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Two_vertices_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "atlas/injectivity.h"
#include "atlas/stretch.h"
#include "core/random.h"

namespace lm::atlas {
namespace {

// An n × n jittered grid over [-1, 1]² lifted onto z = bend·(x² − y²): a
// saddle for bend ≠ 0 (no map of it is conformal and area-preserving at
// once), a flat square for bend = 0.
ChartUV height_field(int n, double bend) {
  ChartUV c;
  Rng rng(5, n);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool inside = i > 0 && i < n && j > 0 && j < n;
      const double x = 2.0 * i / n - 1 + (inside ? 0.6 * (rng.uniform() - 0.5) / n : 0);
      const double y = 2.0 * j / n - 1 + (inside ? 0.6 * (rng.uniform() - 0.5) / n : 0);
      c.xyz.emplace_back(x, y, bend * (x * x - y * y));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int v = j * (n + 1) + i;
      c.tri.push_back({v, v + 1, v + n + 2});
      c.tri.push_back({v, v + n + 2, v + n + 1});
    }
  c.uv.assign(c.xyz.size(), Eigen::Vector2d::Zero());
  return c;
}

// Lévy et al.'s conformality energy, written as they do: per triangle, with
// Z its vertices in a frame of its own plane (complex) and U their UVs,
// |(Z1 − Z0)(U2 − U0) − (Z2 − Z0)(U1 − U0)|² / area, which vanishes exactly
// when U is a similarity of Z.
double levy_energy(const ChartUV& c, const std::vector<Eigen::Vector2d>& uv) {
  using Complex = std::complex<double>;
  double e = 0;
  for (const auto& t : c.tri) {
    const Eigen::Vector3d a = c.xyz[t[1]] - c.xyz[t[0]], b = c.xyz[t[2]] - c.xyz[t[0]];
    const Eigen::Vector3d x = b.normalized(), y = a.cross(b).cross(x).normalized();
    const Complex z1(a.dot(x), a.dot(y)), z2(b.dot(x), b.dot(y));
    const Complex u1(uv[t[1]].x() - uv[t[0]].x(), uv[t[1]].y() - uv[t[0]].y());
    const Complex u2(uv[t[2]].x() - uv[t[0]].x(), uv[t[2]].y() - uv[t[0]].y());
    e += std::norm(z1 * u2 - z2 * u1) / (0.5 * a.cross(b).norm());
  }
  return e;
}

// CGAL's LSCM of the chart, `pinned[0]` at (0, 0.5) and `pinned[1]` at (1, 0.5)
// (what Two_vertices_parameterizer_3 does with the vertices it is given).
std::vector<Eigen::Vector2d> cgal_lscm_uvs(const ChartUV& c, const std::array<int, 2>& pinned) {
  namespace SMP = CGAL::Surface_mesh_parameterization;
  using Kernel = CGAL::Simple_cartesian<double>;
  using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vertex;
  for (const auto& p : c.xyz) vertex.push_back(sm.add_vertex({p.x(), p.y(), p.z()}));
  for (const auto& t : c.tri) sm.add_face(vertex[t[0]], vertex[t[1]], vertex[t[2]]);
  auto border = SurfaceMesh::null_halfedge();
  for (auto h : sm.halfedges())
    if (sm.is_border(h)) border = h;
  auto uvmap = sm.add_property_map<SurfaceMesh::Vertex_index, Kernel::Point_2>("v:uv").first;
  using Pins = SMP::Two_vertices_parameterizer_3<SurfaceMesh>;
  const SMP::LSCM_parameterizer_3<SurfaceMesh, Pins> lscm(Pins(vertex[pinned[0]], vertex[pinned[1]]));
  EXPECT_EQ(SMP::parameterize(sm, lscm, border, uvmap), SMP::OK);
  std::vector<Eigen::Vector2d> uv;
  for (const auto v : vertex) uv.emplace_back(uvmap[v].x(), uvmap[v].y());
  return uv;
}

TEST(Lscm, FlattensAPlanarChartWithoutStretch) {
  ChartUV c = height_field(8, 0);
  c.uv = lscm_uvs(c, far_border_vertices(c));
  ASSERT_EQ(c.uv.size(), c.xyz.size());
  EXPECT_EQ(flipped_triangles(c.tri, c.uv), 0);
  // A plane maps to itself: pinned at the true distance, also at its own scale.
  EXPECT_NEAR(c.uv_area(), c.surface_area(), 1e-9 * c.surface_area());
  EXPECT_NEAR(stretch(c).linf(), 1, 1e-9);
}

// The pinned minimiser of a quadratic energy: moving any free vertex a little,
// either way, raises Lévy's energy (to first order it would lower it one way).
TEST(Lscm, MinimisesLevysEnergyOnACurvedChart) {
  const ChartUV c = height_field(10, 0.4);
  const std::array<int, 2> pins = far_border_vertices(c);
  const std::vector<Eigen::Vector2d> uv = lscm_uvs(c, pins);
  ASSERT_EQ(uv.size(), c.xyz.size());
  EXPECT_EQ(flipped_triangles(c.tri, uv), 0);
  const double e = levy_energy(c, uv);
  for (int trial = 0; trial < 20; ++trial) {
    Rng rng(9, trial);
    std::vector<Eigen::Vector2d> plus = uv, minus = uv;
    for (size_t v = 0; v < uv.size(); ++v) {
      if (int(v) == pins[0] || int(v) == pins[1]) continue;
      const Eigen::Vector2d d = 1e-6 * Eigen::Vector2d(rng.uniform() - 0.5, rng.uniform() - 0.5);
      plus[v] += d, minus[v] -= d;
    }
    EXPECT_GT(levy_energy(c, plus), e) << "trial " << trial;
    EXPECT_GT(levy_energy(c, minus), e) << "trial " << trial;
  }
}

// CGAL's LSCM with the same two vertices pinned, moved back by the similarity
// between the two pairs of pins (its energy does not see similarities), is
// nearly our map, and its Lévy energy is no lower: CGAL weights the
// per-triangle terms a little differently from the paper's energy, which is
// the one we minimise (CGAL's is 1.006× ours at bend 0.4, 1.01× at bend 1;
// its vertices lie within 1% of the chord of ours).
TEST(Lscm, IsCgalsLscmAtLevysEnergyOrLower) {
  for (const double bend : {0.0, 0.4, 1.0}) {
    const ChartUV c = height_field(12, bend);
    const std::array<int, 2> pins = far_border_vertices(c);
    const std::vector<Eigen::Vector2d> ours = lscm_uvs(c, pins), cgal = cgal_lscm_uvs(c, pins);
    ASSERT_EQ(ours.size(), cgal.size());
    const double chord = ours[pins[1]].x();
    ASSERT_GT(chord, 0);
    std::vector<Eigen::Vector2d> cgal_in_ours(cgal.size());
    for (size_t v = 0; v < cgal.size(); ++v) {
      cgal_in_ours[v] = (cgal[v] - Eigen::Vector2d(0, 0.5)) * chord;
      EXPECT_LT((cgal_in_ours[v] - ours[v]).norm(), 1e-2 * chord) << "bend " << bend << ", vertex " << v;
    }
    EXPECT_LE(levy_energy(c, ours), levy_energy(c, cgal_in_ours) + 1e-20) << "bend " << bend;
  }
}

}  // namespace
}  // namespace lm::atlas
