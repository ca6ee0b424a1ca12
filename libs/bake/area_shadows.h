// Soft shadows from area lights for one batch of points (direct.h): the
// ratio estimator of Heitz et al. 2018, E = E_unshadowed · Σ f·V / Σ f, with
// stratified samples picked in proportion to light power, an early exit for
// points whose first samples agree, and the exact unshadowed irradiance
// (Lambert's polygon) only where some sample got through. A sample's ray
// and estimate come from one formula, one sample at a time or four in SSE2
// lanes (docs/bake.md, "Code").
#pragma once

#include <cstdint>
#include <vector>

#include "bake/direct.h"

namespace lm::bake {

/// Adds the area lights' irradiance (lux, RGB) at points [begin, end) to
/// E[begin, end): point i draws from lm::Rng(seed, keys[i]); lights that
/// cannot reach `box` (the batch's bounds) are culled first. Adds the rays
/// traced, early exits and penumbra points to `stats`. Thread-safe.
void add_area_lights(const LightSet& lights, const lm::trace::TraceScene& scene,
                     const std::vector<SurfacePoint>& points, const std::vector<std::uint64_t>& keys,
                     std::uint64_t seed, const DirectOptions& options, std::size_t begin, std::size_t end,
                     const Bounds& box, std::vector<Vector3d>& E, DirectStats& stats);

}  // namespace lm::bake
