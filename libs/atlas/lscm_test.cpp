#include "atlas/lscm.h"

#include <cmath>

#include <complex>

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

}  // namespace
}  // namespace lm::atlas
