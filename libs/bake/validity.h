// Texel validity: a sample point that sees back faces in most directions
// lies inside geometry (a wall pushed into the floor, the floor under a box
// standing on it). Such a point is dropped: the texel bakes from its other
// sample points or, when none is valid, from fallback positions inside its
// footprint; a texel with no valid point at all is marked invalid and
// filled from valid neighbours, so it neither leaks light nor spreads
// shadow through a wall (cf. Unity's and Bakery's texel validity).
#pragma once

#include <cstdint>
#include <vector>

#include "bake/geometry.h"
#include "bake/rasterize.h"
#include "core/image.h"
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

/// Fills R, G, B of texels with `invalid` set from the mean of their valid
/// 8-neighbours, `rings` rings deep (each ring sees the previous one as
/// valid); returns how many texels were filled. Deeper invalid texels stay black.
int fill_invalid(Image& lightmap, std::vector<char>& invalid, int rings);

}  // namespace lm::bake
