// A test fixture shared by the compose unit and CLI tests: a unit cube
// whose six faces are six UV charts, and a lightmap on it with a visible
// seam at every cube edge. Header-only, test code only.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "compose/seams.h"
#include "core/bilinear.h"
#include "core/image.h"
#include "scene/scene.h"

namespace lm::compose::fixture {

// A unit cube whose six faces are six charts, laid out in a 3×2 grid of
// 16×16-texel cells in a square 48×48 atlas (the last 16 rows unused), each chart a 12×12-texel square with a
// 2-texel gutter around it: every one of the 12 cube edges is a seam. The
// chart of face f maps the face's (s, t) in [0, 1]² to its square; faces
// are turned differently in UV so that seams pair unrelated directions.
struct UnwrappedCube {
  scene::Scene scene;
  std::array<Eigen::Vector3d, 6> origin, s_axis, t_axis;  // face f: origin + s·s_axis + t·t_axis
};

/// A seam search that takes every seam: the cube's are all 90° creases,
/// which the default (smooth seams only) leaves alone.
inline SeamSearch every_seam() {
  SeamSearch search;
  search.max_crease_deg = 180.0;
  return search;
}

inline constexpr int kWidth = 48, kHeight = 48, kCell = 16, kGutter = 2;

inline Eigen::Vector2d chart_uv(int face, double s, double t) {
  const double x0 = (face % 3) * kCell + kGutter, y0 = (face / 3) * kCell + kGutter;
  const double size = kCell - 2 * kGutter;
  return {(x0 + s * size) / kWidth, (y0 + t * size) / kHeight};
}

inline UnwrappedCube unwrapped_cube() {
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
inline Image cube_lightmap(const UnwrappedCube& cube) {
  Image map(kWidth, kHeight, lightmap_channels(), 0.0f);
  const std::array<double, 6> offset{0.0, 1.5, -1.0, 3.0, 0.5, -2.0};
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const int face = (x / kCell) + 3 * (y / kCell);
      if (face >= 6) continue;
      const double s = (x % kCell + 0.5 - kGutter) / (kCell - 2 * kGutter);
      const double t = (y % kCell + 0.5 - kGutter) / (kCell - 2 * kGutter);
      if (s < 0 || s > 1 || t < 0 || t > 1) continue;
      const Eigen::Vector3d p = cube.origin[face] + s * cube.s_axis[face] + t * cube.t_axis[face];
      map.at(3, x, y) = 1.0f;
      for (int c = 0; c < 3; ++c) map.at(c, x, y) = float(5.0 + (c + 1) * p.x() - p.y() * p.z() + offset[face]);
    }
  return map;
}

// Largest |bilerp_a − bilerp_b| of R, G, B at `n` evenly spaced points of every seam, through core's bilinear.
inline double surface_mismatch(const Image& map, const std::vector<SeamEdge>& seams, int n) {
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

}  // namespace lm::compose::fixture
