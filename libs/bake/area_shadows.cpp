#include "bake/area_shadows.h"

#include <algorithm>
#include <cmath>

#include "bake/sampling.h"
#include "core/random.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lm::bake {

using lm::trace::OcclusionRay;
using lm::trace::TraceScene;

namespace {

// Per-point state of the visibility estimate for area lights. The sums of
// the ratio estimator are kept only for penumbra points: where every sample
// got through (or none did) the ratio is 1 (or 0) whatever f is.
struct Visibility {
  Vector3d sum_f{0, 0, 0}, sum_fv{0, 0, 0};
  int visible = 0, blocked = 0;
  std::uint32_t shift_x = 0, shift_y = 0;
  bool is_penumbra() const { return visible > 0 && blocked > 0; }
};

// Area-light samples are drawn in single precision from per-batch tables:
// the lights in the picker's order, and for every point and light the
// offset from the point's ray origin to the light's first vertex, computed
// in double, so that a sample's offset is a sum of small numbers accurate
// to ~1e-7 of the distance, far below the ray offset (1e-5 of the scene).
struct FrameLight {
  Eigen::Vector3f e1, e2;  ///< edges from the first vertex to the others
  Eigen::Vector3f normal;  ///< unit front normal
  float low = 0, inverse_probability = 1;  ///< the picker's interval [low, low + probability)
  double probability = 1;
  int index = 0;           ///< into LightSet::area
};

// One light as seen from one point. `uniform`: every point of the light
// faces the receiver, lies in front of its geometric normal and is seen at
// cosθ′ ≥ 0.01; then every shadow ray starts at the front origin and, as
// its offset along the light's normal is the same for the whole light,
// stops at the same t, so a sample costs a pick, a square root and a sum.
struct SeenLight {
  Eigen::Vector3f to_p0;  ///< first vertex − front ray origin, metres
  float tfar = 0;         ///< the uniform rays' end
  bool uniform = false;
};

struct FramePoint {
  Eigen::Vector3f n, ng;                      ///< unit shading and geometric normals
  Eigen::Vector3f lift;                       ///< ray offset × ng
  Eigen::Vector3f origin_front, origin_back;  ///< world ray origins lifted to either side
  bool sees_all_uniformly = false;            ///< every light is `uniform` from here
};

struct LightFrame {
  std::vector<float> cdf;  ///< the picker's, rounded to float; last = 1
  std::vector<FrameLight> lights;
  std::vector<FramePoint> points;  ///< by index in the batch
  std::vector<SeenLight> seen;     ///< point j, light k at j · lights.size() + k
  float eps = 0;                   ///< the scene's ray offset, metres

  LightFrame(const LightSet& set, const AreaLightPicker& picker, std::size_t batch, double ray_offset)
      : points(batch), seen(batch * picker.lights.size()), eps(float(ray_offset)) {
    float low = 0;
    for (std::size_t k = 0; k < picker.lights.size(); ++k) {
      const AreaLight& a = set.area[std::size_t(picker.lights[k])];
      const float high = k + 1 == picker.lights.size() ? 1.0f : float(picker.cdf[k]);
      FrameLight l;
      l.e1 = (a.p1 - a.p0).cast<float>();
      l.e2 = (a.p2 - a.p0).cast<float>();
      l.normal = a.normal.cast<float>();
      l.low = low;
      l.probability = double(high) - double(low);
      l.inverse_probability = l.probability > 0 ? float(1.0 / l.probability) : 0.0f;
      l.index = picker.lights[k];
      cdf.push_back(high);
      lights.push_back(l);
      low = high;
    }
  }

  const SeenLight& seen_light(std::size_t j, std::size_t k) const { return seen[j * lights.size() + k]; }

  void add_point(std::size_t j, const SurfacePoint& sp, const LightSet& set) {
    const Vector3d lift = double(eps) * sp.ng, front = sp.p + lift;
    FramePoint& f = points[j];
    f.n = sp.n.cast<float>();
    f.ng = sp.ng.cast<float>();
    f.lift = lift.cast<float>();
    f.origin_front = front.cast<float>();
    f.origin_back = (sp.p - lift).cast<float>();
    f.sees_all_uniformly = true;
    for (std::size_t k = 0; k < lights.size(); ++k) {
      const AreaLight& a = set.area[std::size_t(lights[k].index)];
      SeenLight& s = seen[j * lights.size() + k];
      s.to_p0 = (a.p0 - front).cast<float>();
      const double along = -a.normal.dot(a.p0 - front);
      double reach2 = 0;
      bool all_facing = along > 0;
      for (const Vector3d* v : {&a.p0, &a.p1, &a.p2}) {
        const Vector3d w = *v - sp.p;
        all_facing = all_facing && sp.n.dot(w) > 0 && sp.ng.dot(w) >= 0 && -a.normal.dot(w) > 0;
        reach2 = std::max(reach2, (*v - front).squaredNorm());
      }
      s.uniform = all_facing && along * along >= 1e-4 * reach2;
      s.tfar = s.uniform ? float(std::max(0.0, 1.0 - double(eps) / along)) : 0.0f;
      f.sees_all_uniformly = f.sees_all_uniformly && s.uniform;
    }
  }
};

// One formula for both paths, one sample per lane: V is float (one sample)
// or, with SSE2, Lanes (four in a register). The same IEEE operations in the
// same order in both, so that a sample's ray and estimate carry the same
// bits whichever path takes it.
inline float min_of(float a, float b) { return std::min(a, b); }
inline float sqrt_of(float a) { return std::sqrt(a); }

// x·y as x0·y0 + (x1·y1 + x2·y2) (the order of Eigen's unrolled Vector3f reduction).
template <typename V>
inline V dot3(const V* x, const V* y) {
  return x[0] * y[0] + (x[1] * y[1] + x[2] * y[2]);
}

constexpr float kBelowOne = 1.0f - 0x1.0p-24f;

// A sample coordinate: 24 bits of the shifted (0,2) bits, exact in float, in [0, 1).
inline float unit_float(std::uint32_t bits, std::uint32_t shift) { return float((bits ^ shift) >> 8) * 0x1.0p-24f; }

// The fields of a sample's light as seen from its point.
template <typename V>
struct SampleLight {
  V low, inverse_probability;  ///< the picker's interval start, 1 / its width
  V to_p0[3], e1[3], e2[3];    ///< first vertex − front ray origin; edges
};

// The offset d from the point's front ray origin to a uniform point of the
// light at (ux, uy), the first coordinate rescaled from the picker's
// interval (reused, so stratification carries over).
template <typename V>
inline void light_point_offset(const SampleLight<V>& l, V ux, V uy, V* d) {
  const V r = sqrt_of(min_of((ux - l.low) * l.inverse_probability, V(kBelowOne)));
  const V a = r * (V(1.0f) - uy), b = r * uy;  // barycentrics: uniform on the triangle
  for (int c = 0; c < 3; ++c) d[c] = l.to_p0[c] + a * l.e1[c] + b * l.e2[c];
}

// The float part of the estimate f, from w = d + lift (from the point
// itself): cosθ·|w|, −cosθ′·|w| and |w|².
template <typename V>
struct EstimateTerms {
  V cos_receiver, dot_emitter, r2;
};

template <typename V>
inline EstimateTerms<V> estimate_terms(const V* n, const V* light_normal, const V* lift, const V* d) {
  const V w[3] = {d[0] + lift[0], d[1] + lift[1], d[2] + lift[2]};
  return {dot3(n, w), dot3(light_normal, w), dot3(w, w)};
}

// The unshadowed estimate f = L·cosθ·cosθ′·A / r⁴ / probability (per channel;
// w unnormalised, hence r⁴), in double from one sample's float terms.
inline Vector3d estimate(const AreaLight& light, double probability, float cos_receiver, float dot_emitter,
                         float r2) {
  const double c_r = double(cos_receiver), c_e = -double(dot_emitter);
  if (!(c_r > 0 && c_e > 0)) return Vector3d::Zero();
  const double r2d = double(r2);
  return light.radiance * (c_r * c_e * light.area / (r2d * r2d * probability));
}

inline void put3(const Eigen::Vector3f& v, float* out) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

// Sample `bits` of the (0,2) sequence shifted by a point's (sx, sy), one at
// a time: the light picked in proportion to power (binary search) and the
// offset d from the point's front ray origin to a uniform point of it.
struct FrameSample {
  std::size_t light;
  Eigen::Vector3f d;
};

inline FrameSample frame_sample(const LightFrame& frame, std::size_t j, Bits02 bits, std::uint32_t sx,
                                std::uint32_t sy) {
  const float ux = unit_float(bits.x, sx), uy = unit_float(bits.y, sy);
  const auto k = std::size_t(std::upper_bound(frame.cdf.begin(), frame.cdf.end() - 1, ux) - frame.cdf.begin());
  const FrameLight& light = frame.lights[k];
  SampleLight<float> l{light.low, light.inverse_probability, {}, {}, {}};
  put3(frame.seen_light(j, k).to_p0, l.to_p0);
  put3(light.e1, l.e1);
  put3(light.e2, l.e2);
  FrameSample sample{k, {}};
  light_point_offset(l, ux, uy, sample.d.data());
  return sample;
}

// The shadow ray of sample `s` of point j, its direction left unnormalised
// so that the light point is at t = 1, stopped eps / max(cosθ′, 0.01) short
// of it (in lengths of the direction), from the origin lifted to the side
// the light point is on. False (and `ray` unspecified) when the light point
// and the receiver do not face each other (as faces()).
inline bool frame_shadow_ray(const LightFrame& frame, std::size_t j, const FrameSample& s, OcclusionRay& ray) {
  const SeenLight& seen = frame.seen_light(j, s.light);
  const FramePoint& point = frame.points[j];
  if (seen.uniform) {
    ray = lm::trace::occlusion_ray(point.origin_front, s.d, seen.tfar);
    return true;
  }
  const Eigen::Vector3f& normal = frame.lights[s.light].normal;
  const Eigen::Vector3f w = s.d + point.lift;  // from the point itself
  const bool front = point.ng.dot(w) >= 0.0f;
  const Eigen::Vector3f d = front ? s.d : Eigen::Vector3f(w + point.lift);
  const float along = -normal.dot(d), length2 = d.squaredNorm();
  const float scaled_cos = along * along >= 1e-4f * length2 ? along : 0.01f * std::sqrt(length2);
  ray = lm::trace::occlusion_ray(front ? point.origin_front : point.origin_back, d,
                                 std::max(0.0f, 1.0f - frame.eps / scaled_cos));
  return point.n.dot(w) > 0.0f && -normal.dot(w) > 0.0f;
}

// The unshadowed estimate f of sample `s` of point j.
Vector3d frame_estimate(const LightSet& lights, const LightFrame& frame, std::size_t j, const FrameSample& s) {
  const FrameLight& l = frame.lights[s.light];
  const FramePoint& point = frame.points[j];
  float n[3], normal[3], lift[3];
  put3(point.n, n);
  put3(l.normal, normal);
  put3(point.lift, lift);
  const EstimateTerms<float> t = estimate_terms<float>(n, normal, lift, s.d.data());
  return estimate(lights.area[std::size_t(l.index)], l.probability, t.cos_receiver, t.dot_emitter, t.r2);
}

// The shadow rays of one pass over area-light samples [first, last): per
// point, its rays are consecutive, [ray_begin[j], ray_begin[j + 1]), and
// each ray keeps the index of its sample within the pass, so that the
// estimate f of a penumbra point's sample can be recomputed afterwards
// (few points are in a penumbra). Kept per thread and only ever grown, so
// that passes allocate nothing once warm.
struct AreaPass {
  std::vector<std::uint32_t> bits_x, bits_y;  ///< the (0,2) bits of the pass's samples, unshifted
  std::vector<OcclusionRay> rays;
  std::vector<std::uint32_t> sample;
  std::vector<std::size_t> ray_begin;
  std::size_t count = 0;  ///< rays of this pass

  std::size_t samples() const { return bits_x.size(); }
  Bits02 bits(std::size_t s) const { return {bits_x[s], bits_y[s]}; }

  void start(int first, int last, std::size_t points) {
    bits_x.clear();
    bits_y.clear();
    for (int s = first; s < last; ++s) {
      const Bits02 bits = bits_02(std::uint32_t(s));
      bits_x.push_back(bits.x);
      bits_y.push_back(bits.y);
    }
    const std::size_t most = points * samples();
    if (rays.size() < most) {
      rays.resize(most);
      sample.resize(most);
    }
    ray_begin.assign(1, 0);
    count = 0;
  }
};

// Four samples of one point in one SSE2 register each, for a point that
// sees every light uniformly (a lit floor under an emitter), through the
// same light_point_offset and estimate_terms as one sample at a time. The
// baseline ISA has no gathers: each lane's light is selected by comparing
// its coordinate with the picker's bounds, light after light (as
// upper_bound: the last light whose interval starts at or below it), hence
// only for a few lights.
constexpr std::size_t kMostLaneLights = 4;
#if defined(__SSE2__)
constexpr std::size_t kLanes = 4;

struct Lanes {
  __m128 v;
  Lanes(__m128 x) : v(x) {}              // NOLINT(google-explicit-constructor): a register is four lanes
  Lanes(float x) : v(_mm_set1_ps(x)) {}  // NOLINT(google-explicit-constructor): a constant in every lane
};
inline Lanes operator+(Lanes a, Lanes b) { return _mm_add_ps(a.v, b.v); }
inline Lanes operator-(Lanes a, Lanes b) { return _mm_sub_ps(a.v, b.v); }
inline Lanes operator*(Lanes a, Lanes b) { return _mm_mul_ps(a.v, b.v); }
inline Lanes min_of(Lanes a, Lanes b) { return _mm_min_ps(a.v, b.v); }
inline Lanes sqrt_of(Lanes a) { return _mm_sqrt_ps(a.v); }

// The lights of point j broadcast to every lane, for selecting each lane's
// by bits: light 0's fields, then per later light the XOR of its fields with
// the previous light's, applied where the lane reaches it (the lanes reaching
// light k also reach every light before it, so the XORs telescope).
enum Field { kLow, kInverse, kTfar, kPx, kPy, kPz, kAx, kAy, kAz, kBx, kBy, kBz, kNx, kNy, kNz, kFields };

struct LaneLights {
  __m128 bound[kMostLaneLights];  ///< where each light's interval starts
  __m128 change[kMostLaneLights][kFields];

  LaneLights(const LightFrame& frame, std::size_t j) {
    __m128 previous[kFields];
    for (std::size_t k = 0; k < frame.lights.size(); ++k) {
      const FrameLight& light = frame.lights[k];
      const SeenLight& seen = frame.seen_light(j, k);
      const float values[kFields] = {light.low,       light.inverse_probability, seen.tfar,
                                     seen.to_p0.x(),  seen.to_p0.y(),            seen.to_p0.z(),
                                     light.e1.x(),    light.e1.y(),              light.e1.z(),
                                     light.e2.x(),    light.e2.y(),              light.e2.z(),
                                     light.normal.x(), light.normal.y(),         light.normal.z()};
      bound[k] = _mm_set1_ps(k == 0 ? 0.0f : frame.cdf[k - 1]);
      for (int f = 0; f < kFields; ++f) {
        const __m128 value = _mm_set1_ps(values[f]);
        change[k][f] = k == 0 ? value : _mm_xor_ps(value, previous[f]);
        previous[f] = value;
      }
    }
  }
};

// Per lane, field f of its light; `reaches[k]`: the lanes whose coordinate reaches light k.
template <std::size_t L>
inline Lanes select(const LaneLights& lights, const __m128* reaches, int f) {
  __m128 value = lights.change[0][f];
  for (std::size_t k = 1; k < L; ++k) value = _mm_xor_ps(value, _mm_and_ps(reaches[k], lights.change[k][f]));
  return value;
}

// unit_float of four consecutive samples.
inline Lanes unit_floats(const std::uint32_t* bits, std::uint32_t shift) {
  const __m128i shifted = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(bits)),
                                        _mm_set1_epi32(int(shift)));
  return _mm_mul_ps(_mm_cvtepi32_ps(_mm_srli_epi32(shifted, 8)), _mm_set1_ps(0x1.0p-24f));
}

// Samples [s, s + kLanes) of one point seeing L lights: which lights each
// lane reaches and the offsets d from the front ray origin to their light points.
template <std::size_t L>
void lane_offsets(const LaneLights& lights, const AreaPass& pass, std::size_t s, const Visibility& v,
                  __m128* reaches, Lanes* d) {
  const Lanes ux = unit_floats(&pass.bits_x[s], v.shift_x), uy = unit_floats(&pass.bits_y[s], v.shift_y);
  for (std::size_t k = 1; k < L; ++k) reaches[k] = _mm_cmpge_ps(ux.v, lights.bound[k]);
  const auto field = [&](int f) { return select<L>(lights, reaches, f); };
  const SampleLight<Lanes> l{field(kLow), field(kInverse), {field(kPx), field(kPy), field(kPz)},
                             {field(kAx), field(kAy), field(kAz)}, {field(kBx), field(kBy), field(kBz)}};
  light_point_offset(l, ux, uy, d);
}

// The same samples' rays to `rays` (Embree's layout: (origin, tnear = 0),
// (direction, time = 0), (tfar, mask, id = 0, flags = 0)).
template <std::size_t L>
void lane_rays(const LaneLights& lights, __m128 origin, const AreaPass& pass, std::size_t s, const Visibility& v,
               OcclusionRay* rays) {
  __m128 reaches[L];
  Lanes d[3] = {0.0f, 0.0f, 0.0f};
  lane_offsets<L>(lights, pass, s, v, reaches, d);
  __m128 direction[4] = {d[0].v, d[1].v, d[2].v, _mm_setzero_ps()};
  __m128 end[4] = {select<L>(lights, reaches, kTfar).v, _mm_castsi128_ps(_mm_set1_epi32(-1)), _mm_setzero_ps(),
                   _mm_setzero_ps()};
  _MM_TRANSPOSE4_PS(direction[0], direction[1], direction[2], direction[3]);
  _MM_TRANSPOSE4_PS(end[0], end[1], end[2], end[3]);
  static_assert(sizeof(OcclusionRay) == 12 * sizeof(float), "OcclusionRay is three SSE registers");
  for (std::size_t l = 0; l < kLanes; ++l) {
    float* ray = reinterpret_cast<float*>(rays + l);
    _mm_storeu_ps(ray, origin);
    _mm_storeu_ps(ray + 4, direction[l]);
    _mm_storeu_ps(ray + 8, end[l]);
  }
}

// Adds the estimates f of the samples of every whole group of kLanes to the
// sums of penumbra point j (rays [first, first + samples), one per sample);
// the float part in lanes, the double part lane by lane in sample order.
// Returns the first ray left.
template <std::size_t L>
std::size_t add_lane_estimates(const LightSet& set, const LightFrame& frame, std::size_t j, const AreaPass& pass,
                               std::size_t first, Visibility& v) {
  const LaneLights lights(frame, j);
  const FramePoint& point = frame.points[j];
  const Lanes lift[3] = {point.lift.x(), point.lift.y(), point.lift.z()};
  const Lanes n[3] = {point.n.x(), point.n.y(), point.n.z()};
  std::size_t s = 0;
  for (; s + kLanes <= pass.samples(); s += kLanes) {
    __m128 reaches[L];
    Lanes d[3] = {0.0f, 0.0f, 0.0f};
    lane_offsets<L>(lights, pass, s, v, reaches, d);
    const Lanes normal[3] = {select<L>(lights, reaches, kNx), select<L>(lights, reaches, kNy),
                             select<L>(lights, reaches, kNz)};
    const EstimateTerms<Lanes> t = estimate_terms<Lanes>(n, normal, lift, d);
    alignas(16) float cos_receiver[kLanes], dot_emitter[kLanes], r2[kLanes];
    _mm_store_ps(cos_receiver, t.cos_receiver.v);
    _mm_store_ps(dot_emitter, t.dot_emitter.v);
    _mm_store_ps(r2, t.r2.v);
    int light_bits[L] = {};
    for (std::size_t k = 1; k < L; ++k) light_bits[k] = _mm_movemask_ps(reaches[k]);
    for (std::size_t l = 0; l < kLanes; ++l) {
      std::size_t k = 0;
      while (k + 1 < L && (light_bits[k + 1] >> l & 1)) ++k;
      const FrameLight& light = frame.lights[k];
      const Vector3d f = estimate(set.area[std::size_t(light.index)], light.probability, cos_receiver[l],
                                  dot_emitter[l], r2[l]);
      v.sum_f += f;
      if (!lm::trace::is_blocked(pass.rays[first + s + l])) v.sum_fv += f;
    }
  }
  return first + s;
}

template <std::size_t L>
std::size_t add_lanes(const LightFrame& frame, std::size_t j, const Visibility& v, AreaPass& pass) {
  const LaneLights lights(frame, j);
  const Eigen::Vector3f& o = frame.points[j].origin_front;
  const __m128 origin = _mm_setr_ps(o.x(), o.y(), o.z(), 0.0f);
  OcclusionRay* rays = pass.rays.data() + pass.count;
  std::uint32_t* sample = pass.sample.data() + pass.count;
  std::size_t s = 0;
  for (; s + kLanes <= pass.samples(); s += kLanes, rays += kLanes, sample += kLanes) {
    lane_rays<L>(lights, origin, pass, s, v, rays);
    const __m128i index = _mm_add_epi32(_mm_set1_epi32(int(s)), _mm_setr_epi32(0, 1, 2, 3));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(sample), index);
  }
  pass.count += s;
  return s;
}

// The rays of every whole group of kLanes samples of point j; returns the first sample left.
std::size_t add_uniform_lanes(const LightFrame& frame, std::size_t j, const Visibility& v, AreaPass& pass) {
  switch (frame.lights.size()) {
    case 1: return add_lanes<1>(frame, j, v, pass);
    case 2: return add_lanes<2>(frame, j, v, pass);
    case 3: return add_lanes<3>(frame, j, v, pass);
    case 4: return add_lanes<4>(frame, j, v, pass);
    default: return 0;
  }
}

// The estimates of penumbra point j's whole groups of kLanes samples; returns the first ray left.
std::size_t add_uniform_estimates(const LightSet& set, const LightFrame& frame, std::size_t j, const AreaPass& pass,
                                  std::size_t first, Visibility& v) {
  switch (frame.lights.size()) {
    case 1: return add_lane_estimates<1>(set, frame, j, pass, first, v);
    case 2: return add_lane_estimates<2>(set, frame, j, pass, first, v);
    case 3: return add_lane_estimates<3>(set, frame, j, pass, first, v);
    case 4: return add_lane_estimates<4>(set, frame, j, pass, first, v);
    default: return first;
  }
}
#else
constexpr std::size_t kLanes = 1;  // no lanes: every sample goes through frame_sample
std::size_t add_uniform_lanes(const LightFrame&, std::size_t, const Visibility&, AreaPass&) { return 0; }
std::size_t add_uniform_estimates(const LightSet&, const LightFrame&, std::size_t, const AreaPass&, std::size_t first,
                                  Visibility&) {
  return first;
}
#endif
// Builds the shadow rays of the pass for the points `which`: one per sample
// whose light point and receiver face each other (written at every sample,
// kept by advancing only then, so the loop does not branch on it).
void build_area_rays(const LightFrame& frame, const std::vector<std::size_t>& which,
                     const std::vector<Visibility>& vis, std::size_t begin, AreaPass& pass) {
  const bool lanes_fit = kLanes > 1 && frame.lights.size() <= kMostLaneLights;
  for (std::size_t i : which) {
    const std::size_t j = i - begin;
    const Visibility& v = vis[j];
    std::size_t s = 0;
    if (lanes_fit && frame.points[j].sees_all_uniformly) s = add_uniform_lanes(frame, j, v, pass);
    for (; s < pass.samples(); ++s) {
      const FrameSample sample = frame_sample(frame, j, pass.bits(s), v.shift_x, v.shift_y);
      const bool kept = frame_shadow_ray(frame, j, sample, pass.rays[pass.count]);
      pass.sample[pass.count] = std::uint32_t(s);
      pass.count += kept ? 1 : 0;
    }
    pass.ray_begin.push_back(pass.count);
  }
}

// Counts each point's visible and blocked rays of the pass, then adds the
// unshadowed estimates of the penumbra points' rays to their sums, in
// sample order.
void tally_area_rays(const LightSet& lights, const LightFrame& frame, const std::vector<std::size_t>& which,
                     std::size_t begin, const AreaPass& pass, std::vector<Visibility>& vis) {
  const bool lanes_fit = kLanes > 1 && frame.lights.size() <= kMostLaneLights;
  for (std::size_t m = 0; m < which.size(); ++m) {
    const std::size_t j = which[m] - begin, first = pass.ray_begin[m], last = pass.ray_begin[m + 1];
    Visibility& v = vis[j];
    int blocked = 0;
    for (std::size_t k = first; k < last; ++k) blocked += lm::trace::is_blocked(pass.rays[k]) ? 1 : 0;
    v.blocked += blocked;
    v.visible += int(last - first) - blocked;
    if (!v.is_penumbra()) continue;
    std::size_t k = first;
    if (lanes_fit && frame.points[j].sees_all_uniformly) k = add_uniform_estimates(lights, frame, j, pass, first, v);
    for (; k < last; ++k) {
      const FrameSample sample = frame_sample(frame, j, pass.bits(pass.sample[k]), v.shift_x, v.shift_y);
      const Vector3d f = frame_estimate(lights, frame, j, sample);
      v.sum_f += f;
      if (!lm::trace::is_blocked(pass.rays[k])) v.sum_fv += f;
    }
  }
}

void trace_area_samples(const LightSet& lights, const LightFrame& frame, const TraceScene& scene,
                        const std::vector<std::size_t>& which, int first, int last, std::vector<Visibility>& vis,
                        std::size_t begin, DirectStats& stats) {
  thread_local AreaPass pass;
  pass.start(first, last, which.size());
  build_area_rays(frame, which, vis, begin, pass);
  scene.occluded(pass.rays.data(), pass.count, true);
  stats.rays += pass.count;
  tally_area_rays(lights, frame, which, begin, pass, vis);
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

}  // namespace

void add_area_lights(const LightSet& lights, const TraceScene& scene, const std::vector<SurfacePoint>& points,
                     const std::vector<std::uint64_t>& keys, std::uint64_t seed, const DirectOptions& options,
                     std::size_t begin, std::size_t end, const Bounds& box, std::vector<Vector3d>& E,
                     DirectStats& stats) {
  std::vector<int> reaching;
  for (int a = 0; a < int(lights.area.size()); ++a) {
    if (may_reach(lights.area[std::size_t(a)], box)) reaching.push_back(a);
  }
  const AreaLightPicker picker = make_picker(lights, reaching);
  if (picker.empty()) return;
  LightFrame frame(lights, picker, end - begin, scene.ray_offset());
  std::vector<Visibility> vis(end - begin);
  std::vector<std::size_t> lit;
  for (std::size_t i = begin; i < end; ++i) {
    if (!may_see_area_light(lights, reaching, points[i])) continue;
    frame.add_point(i - begin, points[i], lights);
    Visibility& v = vis[i - begin];
    Rng rng(seed, keys[i]);
    v.shift_x = std::uint32_t(rng.next_u64());
    v.shift_y = std::uint32_t(rng.next_u64());
    lit.push_back(i);
  }
  const int samples = std::max(1, options.samples);
  const int first = options.early_exit_samples > 0 ? std::min(samples, options.early_exit_samples) : samples;
  trace_area_samples(lights, frame, scene, lit, 0, first, vis, begin, stats);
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
    trace_area_samples(lights, frame, scene, penumbra, first, samples, vis, begin, stats);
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

}  // namespace lm::bake
