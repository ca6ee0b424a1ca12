#include "bake/validity.h"

#include "bake/sampling.h"
#include "core/random.h"

namespace lm::bake {

bool is_valid_point(const lm::trace::TraceScene& scene, const Geometry& geometry, const SurfacePoint& point,
                    const ValidityOptions& options, std::uint64_t seed, std::uint64_t key,
                    std::uint64_t& rays_traced) {
  if (options.rays <= 0) return true;
  Rng rng(seed ^ 0x76616c6964ull, key);  // its own stream: validity never shifts the lighting samples
  const auto shift_x = std::uint32_t(rng.next_u64()), shift_y = std::uint32_t(rng.next_u64());
  const int limit = int(options.backface_fraction * options.rays);
  int back = 0;
  for (int i = 0; i < options.rays; ++i) {
    lm::trace::Ray ray;
    ray.direction = cosine_direction(point.ng, sample_02(std::uint32_t(i), shift_x, shift_y));
    ray.origin = lm::trace::offset_origin(point.p, point.ng, ray.direction, scene.ray_offset());
    const lm::trace::Hit hit = scene.intersect(ray);
    ++rays_traced;
    if (hit.found && !geometry.double_sided[std::size_t(hit.primitive)] &&
        geometry.face_normal[std::size_t(hit.primitive)].dot(ray.direction) > 0.0) {
      if (++back > limit) return false;
    }
    if (back + (options.rays - 1 - i) <= limit) return true;  // the rest cannot tip it
  }
  return back <= limit;
}

int fill_invalid(Image& lightmap, std::vector<char>& invalid, int rings) {
  const int w = lightmap.width, h = lightmap.height;
  int filled = 0;
  for (int ring = 0; ring < rings; ++ring) {
    std::vector<std::size_t> done;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (!invalid[lightmap.offset(x, y)]) continue;
        double sum[3] = {0, 0, 0};
        int count = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            const std::size_t o = lightmap.offset(nx, ny);
            if (invalid[o] || lightmap.channels[3].texels[o] <= 0.0f) continue;
            for (int c = 0; c < 3; ++c) sum[c] += lightmap.channels[std::size_t(c)].texels[o];
            ++count;
          }
        }
        if (count == 0) continue;
        for (int c = 0; c < 3; ++c) lightmap.at(c, x, y) = float(sum[c] / count);
        done.push_back(lightmap.offset(x, y));
      }
    }
    for (std::size_t o : done) invalid[o] = 0;
    filled += int(done.size());
    if (done.empty()) break;
  }
  return filled;
}

}  // namespace lm::bake
