#include "trace/trace_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <mutex>
#include <string>

#include "core/error.h"

namespace lm::trace {

static_assert(sizeof(OcclusionRay) == sizeof(RTCRay), "OcclusionRay must match RTCRay");
static_assert(offsetof(OcclusionRay, tfar) == offsetof(RTCRay, tfar), "OcclusionRay must match RTCRay");
static_assert(offsetof(OcclusionRay, flags) == offsetof(RTCRay, flags), "OcclusionRay must match RTCRay");
static_assert(sizeof(HitRay) == sizeof(RTCRayHit), "HitRay must match RTCRayHit");
static_assert(offsetof(HitRay, ng_x) == offsetof(RTCRayHit, hit.Ng_x), "HitRay must match RTCRayHit");
static_assert(offsetof(HitRay, primitive) == offsetof(RTCRayHit, hit.primID), "HitRay must match RTCRayHit");
static_assert(offsetof(HitRay, geometry) == offsetof(RTCRayHit, hit.geomID), "HitRay must match RTCRayHit");

namespace {

// Relative ray offset: ~170 float ulps of the scene's largest coordinate, so
// rounding in the intersection test can never put an origin behind its own
// surface, and still far below any feature a lightmap texel resolves.
constexpr double kRelativeOffset = 1e-5;

struct ErrorSink {
  std::mutex mutex;
  std::string message;
};

void on_embree_error(void* user, RTCError code, const char* text) {
  auto* sink = static_cast<ErrorSink*>(user);
  std::lock_guard<std::mutex> lock(sink->mutex);
  if (sink->message.empty()) {
    sink->message = "Embree error " + std::to_string(int(code)) + ": " + (text ? text : "unknown");
  }
}

RTCRay to_rtc(const Ray& ray) {
  RTCRay r{};
  r.org_x = float(ray.origin.x());
  r.org_y = float(ray.origin.y());
  r.org_z = float(ray.origin.z());
  r.dir_x = float(ray.direction.x());
  r.dir_y = float(ray.direction.y());
  r.dir_z = float(ray.direction.z());
  r.tnear = float(ray.tnear);
  r.tfar = std::isinf(ray.tfar) ? std::numeric_limits<float>::infinity() : float(ray.tfar);
  r.mask = 0xffffffffu;
  return r;
}

}  // namespace

struct TraceScene::Impl {
  ErrorSink errors;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  void check(const char* what) {
    std::lock_guard<std::mutex> lock(errors.mutex);
    if (!errors.message.empty()) throw Error("embree", std::string(what) + ": " + errors.message);
  }
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

TraceScene::TraceScene(const Positions& V, const Triangles& F) : impl_(std::make_unique<Impl>()) {
  if (F.size() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= V.rows())) {
    throw Error("embree", "triangle index out of range");
  }
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw Error("embree", "cannot create device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(impl_->device, on_embree_error, &impl_->errors);
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);

  if (F.rows() > 0) {
    RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), std::size_t(V.rows())));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), std::size_t(F.rows())));
    impl_->check("allocating buffers");
    std::copy(V.data(), V.data() + V.size(), vertices);
    for (Eigen::Index i = 0; i < F.size(); ++i) indices[i] = unsigned(F.data()[i]);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(impl_->scene, geometry);
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(impl_->scene);
  impl_->check("building the scene");

  if (V.rows() > 0) {
    const Eigen::Vector3d lo = V.colwise().minCoeff().cast<double>().transpose();
    const Eigen::Vector3d hi = V.colwise().maxCoeff().cast<double>().transpose();
    diagonal_ = (hi - lo).norm();
    const double reach = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
    offset_ = kRelativeOffset * std::max(diagonal_, reach);
  }
  if (!(offset_ > 0.0)) offset_ = kRelativeOffset;
}

TraceScene::~TraceScene() = default;

Hit TraceScene::intersect(const Ray& ray) const {
  if (log_) {
    std::lock_guard<std::mutex> lock(log_->mutex);
    HitRay logged;
    logged.ray = occlusion_ray(ray.origin, ray.direction, ray.tfar);
    logged.ray.tnear = float(ray.tnear);
    log_->closest.push_back(logged);
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rayhit{};
  rayhit.ray = to_rtc(ray);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rayhit);
  Hit hit;
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  hit.found = true;
  hit.t = rayhit.ray.tfar;
  hit.primitive = int(rayhit.hit.primID);
  hit.u = rayhit.hit.u;
  hit.v = rayhit.hit.v;
  return hit;
}

void TraceScene::intersect(HitRay* rays, std::size_t count) const {
  if (count == 0) return;
  if (log_) {
    std::lock_guard<std::mutex> lock(log_->mutex);
    log_->closest.insert(log_->closest.end(), rays, rays + count);
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  rtcIntersect1M(impl_->scene, &context, reinterpret_cast<RTCRayHit*>(rays), unsigned(count), sizeof(HitRay));
}

bool TraceScene::occluded(const Ray& ray) const {
  if (log_) {
    std::lock_guard<std::mutex> lock(log_->mutex);
    log_->occlusion.push_back(occlusion_ray(ray.origin, ray.direction, ray.tfar));
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r = to_rtc(ray);
  rtcOccluded1(impl_->scene, &context, &r);
  return r.tfar < 0.0f;
}

void TraceScene::occluded(OcclusionRay* rays, std::size_t count, bool coherent) const {
  if (count == 0) return;
  if (log_) {
    std::lock_guard<std::mutex> lock(log_->mutex);
    log_->occlusion.insert(log_->occlusion.end(), rays, rays + count);
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  rtcOccluded1M(impl_->scene, &context, reinterpret_cast<RTCRay*>(rays), unsigned(count), sizeof(OcclusionRay));
}

}  // namespace lm::trace
