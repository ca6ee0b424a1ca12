#include "bake/direct.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "bake/sampling.h"
#include "core/random.h"

namespace lm::bake {

using lm::trace::OcclusionRay;
using lm::trace::TraceScene;

namespace {

constexpr std::size_t kBatch = 64;  // points per stream batch: bounds memory at any sample count

Bounds bounds_of(const std::vector<SurfacePoint>& points, std::size_t begin, std::size_t end) {
  Bounds box;
  for (std::size_t i = begin; i < end; ++i) box.extend(points[i].p);
  return box;
}

// A shadow ray from `point` towards `direction`; for a finite `distance` the
// ray aims at the target from the offset origin and stops short of it, by
// more when the target lies on a surface seen at a grazing angle
// (`target_cos`, the cosine at the target; 1 for a point light).
OcclusionRay shadow_ray(const TraceScene& scene, const SurfacePoint& point, const Vector3d& direction,
                        double distance, double target_cos = 1.0) {
  const double eps = scene.ray_offset();
  const Vector3d origin = lm::trace::offset_origin(point.p, point.ng, direction, eps);
  if (std::isinf(distance)) return lm::trace::occlusion_ray(origin, direction, distance);
  const Vector3d to_target = point.p + distance * direction - origin;
  const double length = to_target.norm();
  const double margin = eps / std::max(target_cos, 0.01);
  return lm::trace::occlusion_ray(origin, to_target / length, std::max(0.0, length - margin));
}

void add_punctual(const LightSet& lights, const TraceScene& scene, const std::vector<SurfacePoint>& points,
                  std::size_t begin, std::size_t end, const Bounds& box, std::vector<Vector3d>& E,
                  DirectStats& stats) {
  std::vector<OcclusionRay> rays;
  std::vector<std::pair<std::size_t, Vector3d>> pending;
  rays.reserve(end - begin);
  pending.reserve(end - begin);
  for (const auto& light : lights.punctual) {
    if (!may_reach(light, box)) continue;
    rays.clear();
    pending.clear();
    for (std::size_t i = begin; i < end; ++i) {
      const PunctualIncidence in = punctual_incidence(light, points[i].p, points[i].n);
      if (!in.reaches()) continue;
      rays.push_back(shadow_ray(scene, points[i], in.direction, in.distance));
      pending.emplace_back(i, in.irradiance);
    }
    scene.occluded(rays.data(), rays.size(), true);
    stats.rays += rays.size();
    for (std::size_t k = 0; k < rays.size(); ++k) {
      if (!lm::trace::is_blocked(rays[k])) E[pending[k].first] += pending[k].second;
    }
  }
}

// Per-point state of the visibility estimate for area lights.
struct Visibility {
  Vector3d unshadowed{0, 0, 0};
  Vector3d sum_f{0, 0, 0}, sum_fv{0, 0, 0};
  int visible = 0, blocked = 0;
  std::uint32_t shift_x = 0, shift_y = 0;
};

void trace_area_samples(const LightSet& lights, const AreaLightPicker& picker, const TraceScene& scene,
                        const std::vector<SurfacePoint>& points, const std::vector<std::size_t>& which,
                        int first, int last, std::vector<Visibility>& vis, std::size_t begin,
                        DirectStats& stats) {
  std::vector<OcclusionRay> rays;
  std::vector<std::pair<std::size_t, Vector3d>> pending;
  rays.reserve(which.size() * std::size_t(last - first));
  pending.reserve(rays.capacity());
  for (std::size_t i : which) {
    Visibility& v = vis[i - begin];
    for (int s = first; s < last; ++s) {
      Eigen::Vector2d u = sample_02(std::uint32_t(s), v.shift_x, v.shift_y);
      double probability = 1.0;
      const AreaLight& light = lights.area[std::size_t(picker.pick(u.x(), probability))];
      const AreaSample sample = sample_area_light(light, u, points[i].p, points[i].n);
      if (!(sample.estimate.maxCoeff() > 0.0)) continue;
      const Vector3d f = sample.estimate / probability;
      v.sum_f += f;
      rays.push_back(shadow_ray(scene, points[i], sample.direction, sample.distance,
                                -light.normal.dot(sample.direction)));
      pending.emplace_back(i, f);
    }
  }
  scene.occluded(rays.data(), rays.size(), true);
  stats.rays += rays.size();
  for (std::size_t k = 0; k < rays.size(); ++k) {
    Visibility& v = vis[pending[k].first - begin];
    if (lm::trace::is_blocked(rays[k])) {
      ++v.blocked;
    } else {
      ++v.visible;
      v.sum_fv += pending[k].second;
    }
  }
}

void add_area(const LightSet& lights, const TraceScene& scene, const std::vector<SurfacePoint>& points,
              const std::vector<std::uint64_t>& keys, std::uint64_t seed, const DirectOptions& options,
              std::size_t begin, std::size_t end, const Bounds& box, std::vector<Vector3d>& E,
              DirectStats& stats) {
  std::vector<int> reaching;
  for (int a = 0; a < int(lights.area.size()); ++a) {
    if (may_reach(lights.area[std::size_t(a)], box)) reaching.push_back(a);
  }
  const AreaLightPicker picker = make_picker(lights, reaching);
  if (picker.empty()) return;
  std::vector<Visibility> vis(end - begin);
  std::vector<std::size_t> lit;
  for (std::size_t i = begin; i < end; ++i) {
    Visibility& v = vis[i - begin];
    for (int a : reaching) v.unshadowed += area_irradiance(lights.area[std::size_t(a)], points[i].p, points[i].n);
    if (!(v.unshadowed.maxCoeff() > 0.0)) continue;
    Rng rng(seed, keys[i]);
    v.shift_x = std::uint32_t(rng.next_u64());
    v.shift_y = std::uint32_t(rng.next_u64());
    lit.push_back(i);
  }
  const int samples = std::max(1, options.samples);
  const int first = options.early_exit_samples > 0 ? std::min(samples, options.early_exit_samples) : samples;
  trace_area_samples(lights, picker, scene, points, lit, 0, first, vis, begin, stats);
  std::vector<std::size_t> penumbra;
  for (std::size_t i : lit) {
    const Visibility& v = vis[i - begin];
    const bool agree = (v.visible == 0) != (v.blocked == 0);  // all visible or all blocked
    if (!agree) penumbra.push_back(i);
  }
  if (first < samples) {
    stats.early_exits += lit.size() - penumbra.size();
    trace_area_samples(lights, picker, scene, points, penumbra, first, samples, vis, begin, stats);
  }
  stats.penumbra_points += penumbra.size();
  for (std::size_t i : lit) {
    const Visibility& v = vis[i - begin];
    for (int c = 0; c < 3; ++c) {
      if (v.sum_f[c] > 0.0) E[i][c] += v.unshadowed[c] * (v.sum_fv[c] / v.sum_f[c]);
    }
  }
}

}  // namespace

std::vector<Vector3d> direct_irradiance(const LightSet& lights, const TraceScene& scene,
                                        const std::vector<SurfacePoint>& points,
                                        const std::vector<std::uint64_t>& keys, std::uint64_t seed,
                                        const DirectOptions& options, DirectStats& stats) {
  std::vector<Vector3d> E(points.size(), Vector3d::Zero());
  for (std::size_t begin = 0; begin < points.size(); begin += kBatch) {
    const std::size_t end = std::min(points.size(), begin + kBatch);
    const Bounds box = bounds_of(points, begin, end);
    add_punctual(lights, scene, points, begin, end, box, E, stats);
    if (!lights.area.empty()) add_area(lights, scene, points, keys, seed, options, begin, end, box, E, stats);
  }
  return E;
}

Vector3d sample_direct(const LightSet& lights, const AreaLightPicker& picker, const TraceScene& scene,
                       const SurfacePoint& point, Eigen::Vector2d u, std::uint64_t& rays) {
  Vector3d E = Vector3d::Zero();
  for (const auto& light : lights.punctual) {
    const PunctualIncidence in = punctual_incidence(light, point.p, point.n);
    if (!in.reaches()) continue;
    OcclusionRay ray = shadow_ray(scene, point, in.direction, in.distance);
    scene.occluded(&ray, 1, false);
    ++rays;
    if (!lm::trace::is_blocked(ray)) E += in.irradiance;
  }
  if (picker.empty()) return E;
  double probability = 1.0;
  const AreaLight& light = lights.area[std::size_t(picker.pick(u.x(), probability))];
  const AreaSample sample = sample_area_light(light, u, point.p, point.n);
  if (!(sample.estimate.maxCoeff() > 0.0)) return E;
  OcclusionRay ray = shadow_ray(scene, point, sample.direction, sample.distance, -light.normal.dot(sample.direction));
  scene.occluded(&ray, 1, false);
  ++rays;
  if (!lm::trace::is_blocked(ray)) E += sample.estimate / probability;
  return E;
}

}  // namespace lm::bake
