#include "bake/ao.h"

#include <algorithm>

#include "bake/sampling.h"
#include "core/random.h"

namespace lm::bake {

std::vector<double> ambient_occlusion(const lm::trace::TraceScene& scene, const std::vector<SurfacePoint>& points,
                                      const std::vector<std::uint64_t>& keys, std::uint64_t seed,
                                      const AoOptions& options, std::uint64_t& rays) {
  const int samples = std::max(1, options.samples);
  const double distance = options.distance > 0.0 ? options.distance : scene.diagonal();
  std::vector<double> ao(points.size(), 0.0);
  std::vector<lm::trace::OcclusionRay> batch;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const SurfacePoint& point = points[i];
    Rng rng(seed, keys[i]);
    const auto shift_x = std::uint32_t(rng.next_u64()), shift_y = std::uint32_t(rng.next_u64());
    batch.clear();
    for (int s = 0; s < samples; ++s) {
      const Vector3d d = cosine_direction(point.n, sample_02(std::uint32_t(s), shift_x, shift_y));
      if (d.dot(point.ng) <= 0.0) continue;  // into the surface: occluded by it
      const Vector3d origin = lm::trace::offset_origin(point.p, point.ng, d, scene.ray_offset());
      batch.push_back(lm::trace::occlusion_ray(origin, d, distance));
    }
    scene.occluded(batch.data(), batch.size(), false);
    rays += batch.size();
    const auto open = std::count_if(batch.begin(), batch.end(),
                                    [](const lm::trace::OcclusionRay& r) { return !lm::trace::is_blocked(r); });
    ao[i] = double(open) / samples;
  }
  return ao;
}

}  // namespace lm::bake
