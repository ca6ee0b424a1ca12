// Indirect light: diffuse interreflection by path tracing from each point,
// cosine-weighted, with next-event estimation at every bounce and Russian
// roulette after the first. A path hitting a surface of albedo ρ adds
// ρ·E_direct(hit) (the π of a cosine pdf cancels the 1/π of Lambert), so the
// estimate is E_indirect = Σₖ (Πⱼ≤ₖ ρⱼ) E_direct(xₖ), in lux. Direct light
// at the point itself is not included (that is the `direct` effect).
#pragma once

#include <cstdint>
#include <vector>

#include "bake/geometry.h"
#include "bake/lights.h"
#include "bake/rasterize.h"
#include "trace/trace_scene.h"

namespace lm::bake {

struct IndirectOptions {
  int samples = 64;  ///< paths per point
  int bounces = 2;   ///< diffuse bounces per path (1 = light reflected once)
};

/// Indirect irradiance at each point; point i draws from lm::Rng(seed, keys[i]).
/// Adds the rays traced to `rays`.
std::vector<Vector3d> indirect_irradiance(const Geometry& geometry, const LightSet& lights,
                                          const lm::trace::TraceScene& scene,
                                          const std::vector<SurfacePoint>& points,
                                          const std::vector<std::uint64_t>& keys, std::uint64_t seed,
                                          const IndirectOptions& options, std::uint64_t& rays);

}  // namespace lm::bake
