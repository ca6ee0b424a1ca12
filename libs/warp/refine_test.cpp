#include "warp/refine.h"

#include <cstring>

#include <gtest/gtest.h>

#include "warp/test_meshes.h"

namespace lm::warp {
namespace {

using testing::grid_mesh;

Eigen::Vector2d uv_of(const scene::Mesh& m, int v) { return m.UV1.row(v).transpose(); }

TEST(EdgeDeparture, AffineWarpDepartsNowhere) {
  const WarpGrid g = warp_from_function(32, 32, [](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(0.1 + 0.7 * p.x() + 0.1 * p.y(), 0.2 + 0.6 * p.y());
  });
  EXPECT_LT(edge_departure(g, {0.05, 0.1}, {0.93, 0.8}), 1e-12);
  EXPECT_LT(interior_departure(g, {0.05, 0.1}, {0.93, 0.8}, {0.2, 0.9}), 1e-12);
}

TEST(EdgeDeparture, QuadraticWarpBowsTheChordByTheClosedForm) {
  // u' = u + k·u(1 − u): the chord from u = 0 to 1 misses the curve's middle by
  // k/4 in UV, i.e. W·k/4 texels (the midpoint is a node, so exact).
  const int W = 16;
  const double k = 0.5;
  const WarpGrid g = warp_from_function(W, W, [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(p.x() + k * p.x() * (1 - p.x()), p.y());
  });
  EXPECT_NEAR(edge_departure(g, {0, 0.5}, {1, 0.5}), W * k / 4, 1e-12);
  // Along v the warp is the identity.
  EXPECT_LT(edge_departure(g, {0.5, 0}, {0.5, 1}), 1e-12);
}

TEST(RefineForWarp, IdentityWarpLeavesTheMeshAlone) {
  const scene::Mesh m = grid_mesh(check::grid_layout(5, 5, 0.1, 0.1, 0.9, 0.9));
  const RefineResult r = refine_for_warp(m, identity_warp(64, 64), {});
  EXPECT_EQ(r.splits, 0u);
  EXPECT_EQ(r.mesh.F, m.F);
  EXPECT_EQ(r.mesh.UV1, m.UV1);
}

TEST(RefineForWarp, RefinedTrianglesFollowTheWarpAndCarryEveryAttribute) {
  const scene::Mesh m = grid_mesh(check::grid_layout(4, 4, 0.2, 0.2, 0.8, 0.8));
  const WarpGrid warp = testing::twist_warp(64, 2.0, 0.3);
  RefineOptions options;
  options.tolerance = 0.5;
  const RefineResult r = refine_for_warp(m, warp, options);
  ASSERT_GT(r.splits, 0u);
  const scene::Mesh& out = r.mesh;
  // A split adds two triangles inside the chart, one on its border.
  EXPECT_LE(out.F.rows(), m.F.rows() + 2 * Eigen::Index(r.splits));
  EXPECT_GE(out.F.rows(), m.F.rows() + Eigen::Index(r.splits));
  // Every edge and triangle of the result follows the warp within the tolerance.
  for (Eigen::Index f = 0; f < out.F.rows(); ++f) {
    const Eigen::Vector2d a = uv_of(out, out.F(f, 0)), b = uv_of(out, out.F(f, 1)), c = uv_of(out, out.F(f, 2));
    EXPECT_LE(edge_departure(warp, a, b), options.tolerance);
    EXPECT_LE(interior_departure(warp, a, b, c), options.tolerance);
  }
  // The original vertices are untouched, bit for bit.
  const Eigen::Index n = m.V.rows();
  EXPECT_EQ(out.V.topRows(n), m.V);
  EXPECT_EQ(out.N.topRows(n), m.N);
  EXPECT_EQ(out.UV0.topRows(n), m.UV0);
  EXPECT_EQ(out.UV1.topRows(n), m.UV1);
  // New vertices lie on the surface with the attributes of their UV (all
  // attributes here are affine in the UV, so blending must reproduce them).
  const auto& color = out.other_attributes.at("COLOR_0");
  for (Eigen::Index v = n; v < out.V.rows(); ++v) {
    const Eigen::Vector2d uv = uv_of(out, int(v));
    EXPECT_LT((out.V.row(v).transpose() - testing::position_of(uv)).norm(), 1e-12);
    EXPECT_LT((out.UV0.row(v).transpose() - testing::uv0_of(uv)).norm(), 1e-12);
    EXPECT_LT((out.N.row(v) - m.N.row(0)).norm(), 1e-12);
    EXPECT_NEAR(color(v, 2), 1 - uv.x(), 1e-12);
  }
}

TEST(RefineForWarp, SplitsSharedEdgesOnceSoNoCracksOpen) {
  // Every edge is shared by at most two triangles and every vertex is used:
  // the refined mesh is conforming (a hanging vertex would leave an edge with
  // one triangle inside the chart).
  const scene::Mesh m = grid_mesh(check::grid_layout(4, 4, 0.2, 0.2, 0.8, 0.8));
  const RefineResult r = refine_for_warp(m, testing::twist_warp(64, 2.0, 0.3), {});
  const std::vector<char> boundary =
      check::chart_boundary_triangles(r.mesh.F, check::connected_charts(r.mesh.F, r.mesh.V.rows()));
  // Boundary triangles are those along the grid's outer square only.
  for (Eigen::Index f = 0; f < r.mesh.F.rows(); ++f) {
    if (!boundary[std::size_t(f)]) continue;
    bool on_square = false;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d a = uv_of(r.mesh, r.mesh.F(f, k)), b = uv_of(r.mesh, r.mesh.F(f, (k + 1) % 3));
      for (int d = 0; d < 2; ++d) {
        for (double side : {0.2, 0.8}) on_square |= std::abs(a[d] - side) < 1e-12 && std::abs(b[d] - side) < 1e-12;
      }
    }
    EXPECT_TRUE(on_square) << "triangle " << f;
  }
}

TEST(RefineForWarp, StopsAtTheTriangleBudgetAndSplitsNoShortEdge) {
  const scene::Mesh m = grid_mesh(check::grid_layout(4, 4, 0.2, 0.2, 0.8, 0.8));
  const WarpGrid warp = testing::twist_warp(64, 2 * M_PI, 0.3);
  RefineOptions capped;
  capped.max_triangles = std::size_t(m.F.rows()) + 40;
  const RefineResult c = refine_for_warp(m, warp, capped);
  EXPECT_GT(c.mesh.F.rows(), m.F.rows());
  EXPECT_LE(std::size_t(c.mesh.F.rows()), capped.max_triangles);
  // With no edge under 4 texels split, every triangle keeps a side of at least 2.
  RefineOptions coarse;
  coarse.min_edge_texels = 4;
  const RefineResult r = refine_for_warp(m, warp, coarse);
  EXPECT_GT(r.splits, 0u);
  for (Eigen::Index f = 0; f < r.mesh.F.rows(); ++f) {
    EXPECT_GE(longest_edge_texels(warp, uv_of(r.mesh, r.mesh.F(f, 0)), uv_of(r.mesh, r.mesh.F(f, 1)),
                                  uv_of(r.mesh, r.mesh.F(f, 2))),
              2.0 - 1e-12);
  }
}

}  // namespace
}  // namespace lm::warp
