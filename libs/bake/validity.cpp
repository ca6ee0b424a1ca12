#include "bake/validity.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "bake/sampling.h"
#include "core/random.h"

namespace lm::bake {

namespace {

// Cosine-distributed directions in a local frame (z = normal), stratified by
// the (0,2) sequence; each point turns the set by its own random angle.
const std::vector<Vector3d>& local_directions(int count) {
  thread_local std::vector<Vector3d> directions;
  if (int(directions.size()) != count) {
    directions.clear();
    for (int i = 0; i < count; ++i) directions.push_back(cosine_direction(Vector3d(0, 0, 1), sample_02(std::uint32_t(i), 0, 0)));
  }
  return directions;
}

}  // namespace

bool is_valid_point(const lm::trace::TraceScene& scene, const Geometry& geometry, const SurfacePoint& point,
                    const ValidityOptions& options, std::uint64_t seed, std::uint64_t key,
                    std::uint64_t& rays_traced) {
  if (options.rays <= 0) return true;
  Rng rng(seed ^ 0x76616c6964ull, key);  // its own stream: validity never shifts the lighting samples
  const double angle = 2.0 * M_PI * rng.uniform();
  const double c = std::cos(angle), s = std::sin(angle);
  Vector3d t, b;
  orthonormal_basis(point.ng, t, b);
  const Vector3d tu = c * t + s * b, bu = -s * t + c * b;
  const std::vector<Vector3d>& local = local_directions(options.rays);
  // Every direction leaves on the side of ng, so all rays share one origin.
  const Vector3d origin = point.p + scene.ray_offset() * point.ng;
  thread_local std::vector<lm::trace::HitRay> rays(64);  // scratch: no allocation per point
  const int limit = int(options.backface_fraction * options.rays);
  int back = 0;
  // Batches sized so that a batch without back faces decides "valid":
  // after n rays with no back face, the rest cannot exceed the limit.
  for (int begin = 0; begin < options.rays;) {
    const int n = std::min({options.rays - begin, std::max(1, options.rays - limit - back), 64});
    for (int i = 0; i < n; ++i) {
      const Vector3d& d = local[std::size_t(begin + i)];
      rays[std::size_t(i)] = lm::trace::HitRay{};
      rays[std::size_t(i)].ray = lm::trace::occlusion_ray(origin, d.x() * tu + d.y() * bu + d.z() * point.ng,
                                                          std::numeric_limits<double>::infinity());
    }
    scene.intersect(rays.data(), std::size_t(n));
    rays_traced += std::uint64_t(n);
    for (int i = 0; i < n; ++i) {
      const lm::trace::HitRay& r = rays[std::size_t(i)];
      if (!lm::trace::is_hit(r)) continue;
      const auto prim = std::size_t(r.primitive);
      if (!geometry.double_sided[prim] &&
          geometry.face_normal[prim].dot(Vector3d(r.ray.dir_x, r.ray.dir_y, r.ray.dir_z)) > 0.0) {
        ++back;
      }
    }
    begin += n;
    if (back > limit) return false;
    if (back + (options.rays - begin) <= limit) return true;  // the rest cannot tip it
  }
  return back <= limit;
}

}  // namespace lm::bake
