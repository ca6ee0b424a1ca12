#include "compose/seams.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "compose/dilate.h"
#include "core/bilinear.h"

namespace lm::compose {
namespace {

// A unit cube whose six faces are six charts, laid out in a 3×2 grid of
// 16×16-texel cells (48×32 texels), each chart a 12×12-texel square with a
// 2-texel gutter around it: every one of the 12 cube edges is a seam. The
// chart of face f maps the face's (s, t) in [0, 1]² to its square; faces
// are turned differently in UV so that seams pair unrelated directions.
struct UnwrappedCube {
  scene::Scene scene;
  std::array<Eigen::Vector3d, 6> origin, s_axis, t_axis;  // face f: origin + s·s_axis + t·t_axis
};

constexpr int kWidth = 48, kHeight = 32, kCell = 16, kGutter = 2;

Eigen::Vector2d chart_uv(int face, double s, double t) {
  const double x0 = (face % 3) * kCell + kGutter, y0 = (face / 3) * kCell + kGutter;
  const double size = kCell - 2 * kGutter;
  return {(x0 + s * size) / kWidth, (y0 + t * size) / kHeight};
}

UnwrappedCube unwrapped_cube() {
  UnwrappedCube cube;
  // (origin, s axis, t axis) for +x, -x, +y, -y, +z, -z; s × t points outward.
  const std::array<std::array<Eigen::Vector3d, 3>, 6> frames{{
      {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)},
      {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 1, 0)},
      {Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0)},
      {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1)},
      {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)},
      {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(1, 0, 0)},
  }};
  scene::Mesh mesh;
  mesh.name = "cube";
  mesh.V.resize(24, 3);
  mesh.UV1.resize(24, 2);
  mesh.F.resize(12, 3);
  for (int f = 0; f < 6; ++f) {
    cube.origin[f] = frames[f][0], cube.s_axis[f] = frames[f][1], cube.t_axis[f] = frames[f][2];
    const std::array<std::array<double, 2>, 4> corners{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
    for (int k = 0; k < 4; ++k) {
      const auto [s, t] = corners[k];
      mesh.V.row(4 * f + k) = (cube.origin[f] + s * cube.s_axis[f] + t * cube.t_axis[f]).transpose();
      mesh.UV1.row(4 * f + k) = chart_uv(f, s, t).transpose();
    }
    mesh.F.row(2 * f) << 4 * f, 4 * f + 1, 4 * f + 2;
    mesh.F.row(2 * f + 1) << 4 * f, 4 * f + 2, 4 * f + 3;
  }
  // Place it off the origin, turned, so welding happens in world space.
  mesh.to_world = Eigen::Translation3d(2, -1, 0.5) * Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  cube.scene.meshes.push_back(mesh);
  return cube;
}

// The baked-looking map: a smooth function of the world point plus a
// per-face offset (the seam to remove); texels whose centre lies in a
// chart square are covered, the rest is black gutter.
Image cube_lightmap(const UnwrappedCube& cube) {
  Image map(kWidth, kHeight, lightmap_channels(), 0.0f);
  const std::array<double, 6> offset{0.0, 1.5, -1.0, 3.0, 0.5, -2.0};
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const int face = (x / kCell) + 3 * (y / kCell);
      const double s = (x % kCell + 0.5 - kGutter) / (kCell - 2 * kGutter);
      const double t = (y % kCell + 0.5 - kGutter) / (kCell - 2 * kGutter);
      if (s < 0 || s > 1 || t < 0 || t > 1) continue;
      const Eigen::Vector3d p = cube.origin[face] + s * cube.s_axis[face] + t * cube.t_axis[face];
      map.at(3, x, y) = 1.0f;
      for (int c = 0; c < 3; ++c) map.at(c, x, y) = float(5.0 + (c + 1) * p.x() - p.y() * p.z() + offset[face]);
    }
  return map;
}

TEST(FindSeams, EveryEdgeOfAFaceChartedCubeIsASeamAndNoDiagonalIs) {
  const UnwrappedCube cube = unwrapped_cube();
  const std::vector<SeamEdge> seams = find_seams(cube.scene);
  ASSERT_EQ(seams.size(), 12u);
  const scene::Mesh& mesh = cube.scene.meshes[0];
  const scene::MatrixX3d world = scene::world_positions(mesh);
  auto world_of = [&](const Eigen::Vector2d& uv) {  // the vertex carrying this UV
    for (Eigen::Index v = 0; v < mesh.UV1.rows(); ++v)
      if ((mesh.UV1.row(v).transpose() - uv).norm() < 1e-12) return Eigen::Vector3d(world.row(v).transpose());
    ADD_FAILURE() << "no vertex with this UV";
    return Eigen::Vector3d(0, 0, 0);
  };
  for (const SeamEdge& seam : seams) {
    EXPECT_LT((world_of(seam.a0) - world_of(seam.b0)).norm(), 1e-12);
    EXPECT_LT((world_of(seam.a1) - world_of(seam.b1)).norm(), 1e-12);
    EXPECT_NEAR((world_of(seam.a1) - world_of(seam.a0)).norm(), 1.0, 1e-12);  // a cube edge, not a diagonal
  }
}

TEST(FindSeams, SharedUvsAreNoSeamAndNearCoincidentVerticesWeld) {
  UnwrappedCube cube = unwrapped_cube();
  scene::Mesh& mesh = cube.scene.meshes[0];
  mesh.V(5, 0) += 1e-9;  // below the weld tolerance (1e-6 of the diagonal)
  EXPECT_EQ(find_seams(cube.scene).size(), 12u);
  mesh.V(5, 0) += 1e-3;  // now a crack: the edges at vertex 5 no longer meet their partners
  EXPECT_LT(find_seams(cube.scene).size(), 12u);

  scene::Scene quad;  // two triangles sharing an edge and its UVs
  scene::Mesh q;
  q.V.resize(4, 3);
  q.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  q.UV1.resize(4, 2);
  q.UV1 << 0.1, 0.1, 0.9, 0.1, 0.9, 0.9, 0.1, 0.9;
  q.F.resize(2, 3);
  q.F << 0, 1, 2, 0, 2, 3;
  quad.meshes.push_back(q);
  EXPECT_TRUE(find_seams(quad).empty());
}

// Largest |bilerp_a − bilerp_b| of R, G, B at `n` evenly spaced points of every seam, through core's bilinear.
double surface_mismatch(const Image& map, const std::vector<SeamEdge>& seams, int n) {
  double worst = 0;
  for (const SeamEdge& seam : seams)
    for (int k = 0; k <= n; ++k) {
      const double t = double(k) / n;
      const Eigen::Vector2d a = seam.a0 + t * (seam.a1 - seam.a0), b = seam.b0 + t * (seam.b1 - seam.b0);
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(bilinear(map, c, a.x(), a.y()) - bilinear(map, c, b.x(), b.y())));
    }
  return worst;
}

TEST(BlendSeams, SeamsOfTheCubeVanishOnTheSurface) {
  const UnwrappedCube cube = unwrapped_cube();
  const std::vector<SeamEdge> seams = find_seams(cube.scene);
  const Image map = dilate(cube_lightmap(cube), kGutter);
  const double before = seam_mismatch(map, seams);
  ASSERT_GT(before, 1.0);  // the face offsets differ by 0.5 to 5

  const SeamBlend blend = blend_seams(map, seams);
  // Values here run 2..12; 0.02 is 0.2 % of the range, below an 8-bit step at any exposure that shows them.
  EXPECT_LT(seam_mismatch(blend.image, seams), 0.02);
  // Between the blended samples too (a finer, incommensurate walk).
  EXPECT_LT(surface_mismatch(blend.image, seams, 97), 0.05);
  EXPECT_DOUBLE_EQ(blend.report.mismatch_before, before);
  EXPECT_NEAR(blend.report.mismatch_after, seam_mismatch(blend.image, seams), 1e-4);
  EXPECT_EQ(blend.report.edges, 12u);
  EXPECT_EQ(blend.image.channel("A").texels, map.channel("A").texels);
}

TEST(BlendSeams, OnlyTexelsUnderTheSeamFootprintsChange) {
  const UnwrappedCube cube = unwrapped_cube();
  const std::vector<SeamEdge> seams = find_seams(cube.scene);
  const Image map = dilate(cube_lightmap(cube), kGutter);
  const SeamBlend blend = blend_seams(map, seams);
  std::size_t changed = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      // Chart borders lie at cell offsets 2 and 14 texels: footprints reach texel offsets 1, 2, 13, 14 only.
      const int cx = x % kCell, cy = y % kCell;
      const bool is_near_border = cx == 1 || cx == 2 || cx == 13 || cx == 14 || cy == 1 || cy == 2 ||
                                  cy == 13 || cy == 14;
      if (blend.image.at(0, x, y) != map.at(0, x, y)) {
        ++changed;
        EXPECT_TRUE(is_near_border) << x << "," << y;
      }
    }
  EXPECT_GT(changed, 0u);
  EXPECT_LE(changed, blend.report.texels);
}

TEST(BlendSeams, SameResultTwice) {
  const UnwrappedCube cube = unwrapped_cube();
  const std::vector<SeamEdge> seams = find_seams(cube.scene);
  const Image map = dilate(cube_lightmap(cube), kGutter);
  EXPECT_EQ(blend_seams(map, seams).image.channels[1].texels, blend_seams(map, seams).image.channels[1].texels);
}

}  // namespace
}  // namespace lm::compose
