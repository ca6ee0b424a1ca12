// Direct light at surface points: hard shadows from punctual lights (one
// occlusion ray each, traced as a coherent stream per batch), soft shadows
// from area lights. For area lights the unshadowed irradiance is exact
// (Lambert's polygon formula, lights.h) and only visibility is estimated,
// by the ratio estimator of Heitz et al. 2018 ("Combining analytic direct
// illumination and stochastic shadows"): E ≈ E_unshadowed · Σ f·V / Σ f over
// stratified samples picked in proportion to light power. A fully lit or
// fully blocked point is thus exact, and a point whose first samples agree
// stops early; only penumbra points take the full sample count.
#pragma once

#include <cstdint>
#include <vector>

#include "bake/lights.h"
#include "bake/rasterize.h"
#include "trace/trace_scene.h"

namespace lm::bake {

/// Area-light samples a point takes before it may stop early (all of them
/// visible, or all blocked). 8 missed penumbrae with about a fifth of the
/// light blocked: a bias more samples do not remove, which left soft_shadow's
/// error at 1.35× Blender's; 32 gave the error of no early exit.
inline constexpr int kEarlyExitSamples = 32;

struct DirectOptions {
  int samples = 64;                            ///< area-light samples per point (at most)
  int early_exit_samples = kEarlyExitSamples;  ///< first batch deciding the early exit; 0 = always take `samples`
};

struct DirectStats {
  std::uint64_t rays = 0;              ///< occlusion rays traced
  std::uint64_t early_exits = 0;       ///< points whose first samples agreed
  std::uint64_t penumbra_points = 0;   ///< points that took the full count
  void add(const DirectStats& o) { rays += o.rays; early_exits += o.early_exits; penumbra_points += o.penumbra_points; }
};

/// Irradiance (lux, RGB) at each of `points` from every light. Point i draws
/// its random numbers from lm::Rng(seed, keys[i]). Lights that cannot reach
/// the batch's bounding box are culled first. Thread-safe.
std::vector<Vector3d> direct_irradiance(const LightSet& lights, const lm::trace::TraceScene& scene,
                                        const std::vector<SurfacePoint>& points,
                                        const std::vector<std::uint64_t>& keys, std::uint64_t seed,
                                        const DirectOptions& options, DirectStats& stats);

/// One-sample next-event estimate of the direct irradiance at `point`:
/// every punctual light plus one area-light point picked by power from `u`,
/// each with its shadow ray (used at every bounce of the indirect paths).
Vector3d sample_direct(const LightSet& lights, const AreaLightPicker& picker, const lm::trace::TraceScene& scene,
                       const SurfacePoint& point, Eigen::Vector2d u, std::uint64_t& rays);

}  // namespace lm::bake
