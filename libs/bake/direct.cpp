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

// The shadow ray from `point` to the light point at offset `w` (from p) on
// an emitter with unit normal `light_normal`: from the offset origin, its
// unnormalised direction reaching the point at t = 1 (Embree takes any
// length), stopped short as shadow_ray() does. Written without a square
// root except at grazing angles, since it runs once per area-light sample.
OcclusionRay area_shadow_ray(const SurfacePoint& point, const Vector3d& w, const Vector3d& light_normal, double eps) {
  const Vector3d origin = lm::trace::offset_origin(point.p, point.ng, w, eps);
  const Vector3d to_target = point.p + w - origin;
  // Stop eps / max(cosθ′, 0.01) short of the target, in units of |to_target|.
  const double along = -light_normal.dot(to_target), length2 = to_target.squaredNorm();
  const double scaled_cos = along * along >= 1e-4 * length2 ? along : 0.01 * std::sqrt(length2);
  return lm::trace::occlusion_ray(origin, to_target, std::max(0.0, 1.0 - eps / scaled_cos));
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

// Per-point state of the visibility estimate for area lights. The sums of
// the ratio estimator are kept only for penumbra points: where every sample
// got through (or none did) the ratio is 1 (or 0) whatever f is.
struct Visibility {
  Vector3d sum_f{0, 0, 0}, sum_fv{0, 0, 0};
  int visible = 0, blocked = 0;
  std::uint32_t shift_x = 0, shift_y = 0;
  bool is_penumbra() const { return visible > 0 && blocked > 0; }
};

// The shadow rays of one pass over area-light samples and, per ray, its
// point (index into the batch), light, offset w to the light point and pick
// probability, to weigh it afterwards if the point lies in a penumbra; also
// the pass's (0,2)-sequence bits, which every point shifts by its own
// amount. Kept per thread and only ever grown, so that passes allocate
// nothing once warm.
struct AreaPass {
  std::vector<Bits02> sequence;
  std::vector<OcclusionRay> rays;
  std::vector<std::uint32_t> owner, light;
  std::vector<Vector3d> w;
  std::vector<double> probability;
  std::size_t count = 0;  ///< rays of this pass

  void start(int first, int last, std::size_t points) {
    sequence.clear();
    for (int s = first; s < last; ++s) sequence.push_back(bits_02(std::uint32_t(s)));
    const std::size_t most = points * sequence.size();
    if (rays.size() < most) {
      rays.resize(most);
      owner.resize(most);
      light.resize(most);
      w.resize(most);
      probability.resize(most);
    }
    count = 0;
  }
};

// Builds the shadow rays of samples [first, last) of the points `which`:
// one per sample whose light point and receiver face each other.
void build_area_rays(const LightSet& lights, const AreaLightPicker& picker, double eps,
                     const std::vector<SurfacePoint>& points, const std::vector<std::size_t>& which,
                     const std::vector<Visibility>& vis, std::size_t begin, AreaPass& pass) {
  for (std::size_t i : which) {
    const Visibility& v = vis[i - begin];
    const SurfacePoint& point = points[i];
    for (const Bits02& bits : pass.sequence) {
      Eigen::Vector2d u = shifted_02(bits, v.shift_x, v.shift_y);
      double probability = 1.0;
      const int index = picker.pick(u.x(), probability);
      const AreaLight& light = lights.area[std::size_t(index)];
      const Vector3d w = area_light_point(light, u) - point.p;
      if (!faces(light, w, point.n)) continue;
      pass.rays[pass.count] = area_shadow_ray(point, w, light.normal, eps);
      pass.owner[pass.count] = std::uint32_t(i - begin);
      pass.light[pass.count] = std::uint32_t(index);
      pass.w[pass.count] = w;
      pass.probability[pass.count] = probability;
      ++pass.count;
    }
  }
}

// Counts the pass's visible and blocked rays per point, then adds the
// unshadowed estimates f = L·weight / probability of the penumbra points'
// rays to their sums, in sample order.
void tally_area_rays(const LightSet& lights, const std::vector<SurfacePoint>& points, std::size_t begin,
                     const AreaPass& pass, std::vector<Visibility>& vis) {
  for (std::size_t k = 0; k < pass.count; ++k) {
    Visibility& v = vis[pass.owner[k]];
    if (lm::trace::is_blocked(pass.rays[k])) {
      ++v.blocked;
    } else {
      ++v.visible;
    }
  }
  for (std::size_t k = 0; k < pass.count; ++k) {
    Visibility& v = vis[pass.owner[k]];
    if (!v.is_penumbra()) continue;
    const AreaLight& light = lights.area[pass.light[k]];
    const double weight = area_sample_weight(light, pass.w[k], points[begin + pass.owner[k]].n);
    const Vector3d f = light.radiance * (weight / pass.probability[k]);
    v.sum_f += f;
    if (!lm::trace::is_blocked(pass.rays[k])) v.sum_fv += f;
  }
}

void trace_area_samples(const LightSet& lights, const AreaLightPicker& picker, const TraceScene& scene,
                        const std::vector<SurfacePoint>& points, const std::vector<std::size_t>& which,
                        int first, int last, std::vector<Visibility>& vis, std::size_t begin,
                        DirectStats& stats) {
  thread_local AreaPass pass;
  pass.start(first, last, which.size());
  build_area_rays(lights, picker, scene.ray_offset(), points, which, vis, begin, pass);
  scene.occluded(pass.rays.data(), pass.count, true);
  stats.rays += pass.count;
  tally_area_rays(lights, points, begin, pass, vis);
}

// Whether a point can take area light at all (some sample of it has weight),
// decided cheaply: in front of a reaching emitter and that emitter partly above its horizon.
bool may_see_area_light(const LightSet& lights, const std::vector<int>& reaching, const SurfacePoint& point) {
  for (int a : reaching) {
    const AreaLight& light = lights.area[std::size_t(a)];
    if ((point.p - light.p0).dot(light.normal) <= 0.0) continue;
    const double h0 = point.n.dot(light.p0 - point.p), h1 = point.n.dot(light.p1 - point.p),
                 h2 = point.n.dot(light.p2 - point.p);
    if (std::max({h0, h1, h2}) > 0.0) return true;
  }
  return false;
}

Vector3d unshadowed_area_irradiance(const LightSet& lights, const std::vector<int>& reaching,
                                    const SurfacePoint& point) {
  Vector3d E = Vector3d::Zero();
  for (int a : reaching) E += area_irradiance(lights.area[std::size_t(a)], point.p, point.n);
  return E;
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
    if (!may_see_area_light(lights, reaching, points[i])) continue;
    Visibility& v = vis[i - begin];
    Rng rng(seed, keys[i]);
    v.shift_x = std::uint32_t(rng.next_u64());
    v.shift_y = std::uint32_t(rng.next_u64());
    lit.push_back(i);
  }
  const int samples = std::max(1, options.samples);
  const int first = options.early_exit_samples > 0 ? std::min(samples, options.early_exit_samples) : samples;
  trace_area_samples(lights, picker, scene, points, lit, 0, first, vis, begin, stats);
  // A point none of whose first samples had weight is lit only when its exact
  // unshadowed irradiance says so (the cheap test above lets a few through).
  lit.erase(std::remove_if(lit.begin(), lit.end(),
                           [&](std::size_t i) {
                             const Visibility& v = vis[i - begin];
                             return v.visible == 0 && v.blocked == 0 &&
                                    !(unshadowed_area_irradiance(lights, reaching, points[i]).maxCoeff() > 0.0);
                           }),
            lit.end());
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
  // The exact unshadowed irradiance only where some sample got through (never in umbrae).
  for (std::size_t i : lit) {
    const Visibility& v = vis[i - begin];
    if (v.visible == 0) continue;
    const Vector3d unshadowed = unshadowed_area_irradiance(lights, reaching, points[i]);
    if (!v.is_penumbra()) {
      E[i] += unshadowed;  // every sample got through
      continue;
    }
    for (int c = 0; c < 3; ++c) {
      if (v.sum_f[c] > 0.0) E[i][c] += unshadowed[c] * (v.sum_fv[c] / v.sum_f[c]);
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
