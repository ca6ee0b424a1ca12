// Texel validity: a sample point that sees back faces in most directions
// lies inside geometry (a wall pushed into the floor, the floor under a box
// standing on it), where no light arrives. Such a point is not integrated:
// it counts as irradiance 0 in its texel's mean over the footprint. A
// texel none of whose K×K points is valid tries a finer grid over its
// footprint (libs/bake/bake.cpp), so a texel across the foot of a wall
// keeps its visible part's light weighted by that part's area, and a texel
// wholly inside geometry stays black: no light under a box, and no
// neighbour's light spread across a wall into it (cf. the invalid texels
// of Unity's and Bakery's bakers, which fill them from neighbours instead).
#pragma once

#include <cstdint>

#include "bake/geometry.h"
#include "bake/rasterize.h"
#include "trace/trace_scene.h"

namespace lm::bake {

struct ValidityOptions {
  int rays = 16;                     ///< closest-hit rays per sample point (0 = every point is valid)
  double backface_fraction = 0.5;    ///< invalid when more than this fraction hits back faces
};

/// True unless more than `backface_fraction` of `rays` cosine-distributed
/// rays about the geometric normal hit the back of a single-sided triangle.
/// `key` seeds the directions; adds the rays traced to `rays_traced`.
bool is_valid_point(const lm::trace::TraceScene& scene, const Geometry& geometry, const SurfacePoint& point,
                    const ValidityOptions& options, std::uint64_t seed, std::uint64_t key,
                    std::uint64_t& rays_traced);

}  // namespace lm::bake
