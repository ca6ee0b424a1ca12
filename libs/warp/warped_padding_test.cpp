#include "warp/warped_padding.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "check/grid_layout.h"
#include "check/uv_predicates.h"

namespace lm::warp {
namespace {

constexpr int kTexels = 64;

// Two square charts of a 64² atlas side by side, `gap` texels apart.
check::GridLayout two_charts(double gap) {
  const double t = 1.0 / kTexels, x1 = 20 * t;
  return check::merged(check::grid_layout(4, 4, 10 * t, 10 * t, x1, 40 * t),
                       check::grid_layout(4, 4, x1 + gap * t, 10 * t, x1 + gap * t + 15 * t, 40 * t));
}

WarpedPaddingReport check_under(const check::GridLayout& g, const WarpGrid& warp, double padding = 2.0) {
  return check_warped_padding({check::UvMesh{&g.UV, &g.F, nullptr}}, warp, {kTexels, kTexels, padding});
}

// u' = f(u): an affine squeeze of [0.25, 0.5] by `factor` about its middle, the rest stretched to keep [0, 1].
WarpGrid squeeze_across(double factor, int cells) {
  return warp_from_function(cells, cells, [&](const Eigen::Vector2d& p) {
    const double a = 0.25, b = 0.5, m = 0.375, half = 0.125 * factor;
    double u = p.x();
    if (u <= a) u = u / a * (m - half);
    else if (u <= b) u = m + (u - m) * factor;
    else u = m + half + (u - b) / (1 - b) * (1 - m - half);
    return Eigen::Vector2d(u, p.y());
  });
}

TEST(WarpedPadding, TheIdentityKeepsEveryLayoutAsValidAsItWas) {
  for (double gap : {2.0, 3.0, 1.0}) {  // the last already fails the padding: it may not get worse, and does not
    const check::GridLayout g = two_charts(gap);
    for (int cells : {64, 16}) EXPECT_TRUE(check_under(g, identity_warp(cells, cells)).is_valid()) << gap;
  }
}

TEST(WarpedPadding, AnAffineSqueezeIsMeasuredExactlyAsTheMeshCheckMeasuresItsImage) {
  // The squeeze is affine across the gap (cells at texel 16..32 are inside
  // [0.25, 0.5]): the images of the borders are straight, so the warped
  // distance is 3 × 0.5 = 1.5 texels, as check_layout finds on the mapped UVs.
  const check::GridLayout g = two_charts(3.0);
  const WarpGrid warp = squeeze_across(0.5, kTexels);
  const WarpedPaddingReport r = check_under(g, warp);
  ASSERT_FALSE(r.is_valid());
  EXPECT_NEAR(r.too_close.front().distance, 1.5, 1e-9);
  EXPECT_NEAR(r.too_close.front().before, 3.0, 1e-9);
  EXPECT_EQ(r.too_close.front().a.mesh, 0);

  check::GridLayout mapped = g;
  for (Eigen::Index v = 0; v < mapped.UV.rows(); ++v) mapped.UV.row(v) = warp.map(g.UV.row(v).transpose()).transpose();
  const check::CheckReport mesh = check::check_layout({check::UvMesh{&mapped.UV, &mapped.F, nullptr}}, {kTexels, kTexels, 2.0});
  ASSERT_FALSE(mesh.too_close.empty());
  EXPECT_NEAR(mesh.min_chart_distance, 1.5, 1e-9);
  // A squeeze that leaves 2 texels passes, as the mesh check does.
  EXPECT_TRUE(check_under(g, squeeze_across(2.0 / 3.0 + 1e-9, kTexels)).is_valid());
}

TEST(WarpedPadding, ALayoutThatAlreadyFailsMayNotComeCloser) {
  const check::GridLayout g = two_charts(1.5);
  EXPECT_FALSE(check_under(g, squeeze_across(0.8, kTexels)).is_valid());  // 1.2 < 1.5
  EXPECT_TRUE(check_under(g, squeeze_across(1.2, kTexels)).is_valid());   // 1.8: still under 2, but no worse
}

// The least Chebyshev distance, in texels, between the warp's images of the
// two borders facing each other across the gap (u = 20 and 20 + gap texels),
// sampled densely along each.
double sampled_distance(const check::GridLayout& g, const WarpGrid& warp, double gap, int split) {
  std::vector<std::vector<Eigen::Vector2d>> points(2);
  for (int t = 0; t < int(g.F.rows()); ++t)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d a = g.UV.row(g.F(t, k)).transpose(), b = g.UV.row(g.F(t, (k + 1) % 3)).transpose();
      for (int side = 0; side < 2; ++side) {
        const double u = (20 + side * gap) / kTexels;
        if (std::abs(a.x() - u) > 1e-12 || std::abs(b.x() - u) > 1e-12) continue;
        for (int s = 0; s <= split; ++s) points[std::size_t(side)].push_back(warp.map(a + (b - a) * s / split) * kTexels);
      }
    }
  double best = INFINITY;
  for (const auto& p : points[0])
    for (const auto& q : points[1]) best = std::min(best, (p - q).cwiseAbs().maxCoeff());
  return best;
}

TEST(WarpedPadding, CurvedImagesAreBoundedFromBelow) {
  // Random smooth warps bend the borders into arcs: the measured distance
  // (of the arcs' control triangles) never exceeds the sampled one, and is
  // close to it.
  const check::GridLayout g = two_charts(2.5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> amplitude(-0.02, 0.02);
  for (int trial = 0; trial < 20; ++trial) {
    const double ax = amplitude(rng), ay = amplitude(rng), phase = amplitude(rng) * 100;
    const WarpGrid warp = warp_from_function(16, 16, [&](const Eigen::Vector2d& p) {
      const double bump = std::sin(M_PI * p.x()) * std::sin(M_PI * p.y());
      return Eigen::Vector2d(p.x() + ax * bump * std::cos(9 * p.y() + phase), p.y() + ay * bump * std::sin(7 * p.x()));
    });
    validate_warp(warp, "random");
    const double measured = check_under(g, warp, 100.0).min_distance;  // every pair within 100 texels is measured
    const double sampled = sampled_distance(g, warp, 2.5, 200);
    EXPECT_LE(measured, sampled + 1e-9) << trial;
    EXPECT_GT(measured, sampled - 0.02) << trial;
  }
}

TEST(WarpedPadding, NamesTheTrianglesAndTheWarpCell) {
  const check::GridLayout g = two_charts(3.0);
  const WarpedPaddingReport r = check_under(g, squeeze_across(0.5, 16));
  ASSERT_FALSE(r.is_valid());
  const std::string line = r.describe();
  EXPECT_NE(line.find("closer than the padding under the warp (least 1.5 texels: mesh 0 triangle"), std::string::npos) << line;
  EXPECT_NE(line.find("in warp cell (5, "), std::string::npos) << line;  // texel 20 at 4 texels a cell
  // Where: around the two borders facing each other across the gap, u = 20 and 23 texels.
  EXPECT_LE(r.too_close.front().where.min().x(), 20.0 / kTexels);
  EXPECT_GE(r.too_close.front().where.max().x(), 23.0 / kTexels);
}

// The nodes of `after` that differ from `before`'s.
std::vector<std::uint32_t> moved_nodes(const WarpGrid& before, const WarpGrid& after) {
  std::vector<std::uint32_t> moved;
  for (std::size_t n = 0; n < after.du.size(); ++n)
    if (after.du[n] != before.du[n] || after.dv[n] != before.dv[n]) moved.push_back(std::uint32_t(n));
  return moved;
}

TEST(WarpedPaddingCheck, EveryCallReportsWhatAFreshCheckReports) {
  // Warps that change in places, as damping rounds change them: the
  // incremental check measures again only what moved, and must agree with a
  // fresh check at every step.
  const check::GridLayout g = two_charts(2.5);
  const std::vector<check::UvMesh> layout{check::UvMesh{&g.UV, &g.F, nullptr}};
  const WarpedPaddingOptions options{kTexels, kTexels, 2.0};
  WarpedPaddingCheck incremental(layout, 16, 16, options);
  std::vector<WarpGrid> steps{identity_warp(16, 16), squeeze_across(0.5, 16)};
  WarpGrid partly = squeeze_across(0.5, 16);
  for (int j = 0; j <= 8; ++j)  // the top half back at rest
    for (int i = 0; i <= 16; ++i) partly.du[partly.node_index(i, j)] = partly.dv[partly.node_index(i, j)] = 0;
  steps.push_back(partly);
  steps.push_back(squeeze_across(1.2, 16));
  steps.push_back(squeeze_across(0.5, 16));
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const WarpedPaddingReport a = incremental.check(steps[k], k == 0 ? std::vector<std::uint32_t>{} : moved_nodes(steps[k - 1], steps[k]));
    const WarpedPaddingReport b = check_warped_padding(layout, steps[k], options);
    ASSERT_EQ(a.too_close.size(), b.too_close.size()) << k;
    for (std::size_t p = 0; p < a.too_close.size(); ++p) {
      EXPECT_EQ(a.too_close[p].a, b.too_close[p].a) << k;
      EXPECT_EQ(a.too_close[p].b, b.too_close[p].b) << k;
      EXPECT_EQ(a.too_close[p].distance, b.too_close[p].distance) << k;
    }
    EXPECT_EQ(a.min_distance, b.min_distance) << k;
  }
  EXPECT_FALSE(check_warped_padding(layout, partly, options).is_valid());  // the steps do differ
  EXPECT_TRUE(check_warped_padding(layout, steps[3], options).is_valid());
}

}  // namespace
}  // namespace lm::warp
