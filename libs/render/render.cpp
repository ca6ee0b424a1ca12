#include "render/render.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/bilinear.h"
#include "core/error.h"

namespace lm::render {
namespace {

// Surfaces a ray passes through before it is given up (back faces of
// single-sided materials: a wall seen from outside a room).
constexpr int kMostCulledLayers = 64;

// Distance (in texels) from a lightmap UV to the nearest texel border.
double texel_border_distance(const Eigen::Vector2d& uv, const Image& lightmap) {
  const double fx = uv.x() * lightmap.width, fy = uv.y() * lightmap.height;
  const double dx = std::abs(fx - std::round(fx)), dy = std::abs(fy - std::round(fy));
  return std::min(dx, dy);
}

// The first surface along `ray` that faces it or is double sided; not found when there is none.
trace::Hit visible_hit(const RenderScene& scene, trace::Ray ray) {
  for (int layer = 0; layer < kMostCulledLayers; ++layer) {
    const trace::Hit hit = scene.trace->intersect(ray);
    if (!hit.found) return hit;
    const auto t = std::size_t(hit.primitive);
    const bool back = scene.triangles.face_normal[t].dot(ray.direction) > 0.0;
    if (!back || scene.double_sided[std::size_t(scene.triangles.mesh[t])]) return hit;
    ray.tnear = hit.t + scene.trace->ray_offset();
  }
  return {};
}

// A lightmap page with its R, G, B channel indices.
struct PageReader {
  const Image* lightmap;
  const warp::WarpGrid* warp;
  int rgb[3];
};

std::vector<PageReader> page_readers(const RenderScene& scene, const std::vector<LightmapPage>& pages) {
  if (int(pages.size()) != scene.pages) {
    throw Error("the atlas has " + std::to_string(scene.pages) + " lightmap pages, " + std::to_string(pages.size()) +
                " lightmaps given");
  }
  std::vector<PageReader> readers;
  for (const LightmapPage& page : pages) {
    const Image& lightmap = *page.lightmap;
    PageReader reader{&lightmap, page.warp, {lightmap.channel_index("R"), lightmap.channel_index("G"),
                                             lightmap.channel_index("B")}};
    if (reader.rgb[0] < 0 || reader.rgb[1] < 0 || reader.rgb[2] < 0) throw Error("lightmap has no R, G, B channels");
    readers.push_back(reader);
  }
  return readers;
}

Eigen::Vector3d shade(const RenderScene& scene, const trace::Hit& hit, const std::vector<PageReader>& pages,
                      const RenderOptions& options) {
  const auto mesh = std::size_t(scene.triangles.mesh[std::size_t(hit.primitive)]);
  if (scene.emission[mesh].maxCoeff() > 0.0) return scene.emission[mesh];
  if (!scene.lightmapped[mesh]) return Eigen::Vector3d::Zero();
  const PageReader& page = pages[std::size_t(scene.page[mesh])];
  const Image& lightmap = *page.lightmap;
  const Eigen::Vector2d uv1 = scene.triangles.uv(hit.primitive, hit.u, hit.v);
  const Eigen::Vector2d uv = page.warp ? page.warp->map(uv1) : uv1;
  Eigen::Vector3d irradiance;
  for (int c = 0; c < 3; ++c) irradiance[c] = bilinear(lightmap, page.rgb[c], uv.x(), uv.y());
  const Eigen::Vector3d albedo = scene.albedo.at(scene.triangles, hit.primitive, hit.u, hit.v);
  Eigen::Vector3d radiance = albedo.cwiseProduct(irradiance) / M_PI;
  if (options.texel_grid && texel_border_distance(uv, lightmap) < 0.06) radiance *= 0.25;
  return radiance;
}

}  // namespace

RenderScene prepare_render(const scene::Scene& scene) {
  RenderScene out;
  out.triangles = trace::world_triangles(scene);
  out.trace = trace::make_trace_scene(out.triangles);
  out.albedo = material::SurfaceAlbedo(scene);
  for (const scene::Mesh& mesh : scene.meshes) {
    const scene::Material& material = scene.material_of(mesh);
    out.emission.push_back(material.is_emitter() ? material.emission : Eigen::Vector3d::Zero());
    out.double_sided.push_back(material.double_sided);
    out.lightmapped.push_back(scene.is_receiver(mesh) && mesh.has_lightmap_uvs());
    out.page.push_back(mesh.lightmap_page);
  }
  out.pages = scene.atlas.pages;
  return out;
}

Image render_radiance(const RenderScene& scene, const std::vector<LightmapPage>& pages, const Camera& camera,
                      const RenderOptions& options) {
  const std::vector<PageReader> readers = page_readers(scene, pages);
  Image image(camera.width, camera.height, {"R", "G", "B"});
  const int n = std::max(1, options.samples_per_side);
  tbb::parallel_for(tbb::blocked_range<int>(0, camera.height), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x = 0; x < camera.width; ++x) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (int sy = 0; sy < n; ++sy)
          for (int sx = 0; sx < n; ++sx) {
            trace::Ray ray;
            ray.origin = camera.eye;
            ray.direction = primary_direction(camera, x + (sx + 0.5) / n, y + (sy + 0.5) / n);
            const trace::Hit hit = visible_hit(scene, ray);
            if (hit.found) sum += shade(scene, hit, readers, options);
          }
        for (int c = 0; c < 3; ++c) image.at(c, x, y) = float(sum[c] / (n * n));
      }
  });
  return image;
}

double auto_exposure_scale(const Image& radiance, double ev) {
  std::vector<float> luminance;
  luminance.reserve(radiance.texel_count());
  for (std::size_t i = 0; i < radiance.texel_count(); ++i) {
    const float l = 0.2126f * radiance.channels[0].texels[i] + 0.7152f * radiance.channels[1].texels[i] +
                    0.0722f * radiance.channels[2].texels[i];
    if (l > 0) luminance.push_back(l);
  }
  if (luminance.empty()) return std::exp2(ev);
  const std::size_t k = std::min(luminance.size() - 1, std::size_t(0.99 * double(luminance.size())));
  std::nth_element(luminance.begin(), luminance.begin() + std::ptrdiff_t(k), luminance.end());
  return 0.9 / double(luminance[k]) * std::exp2(ev);
}

Image side_by_side(const Image& left, const Image& right, int gap) {
  Image both(left.width + gap + right.width, std::max(left.height, right.height), {"R", "G", "B"});
  for (int c = 0; c < 3; ++c) {
    for (int y = 0; y < left.height; ++y)
      for (int x = 0; x < left.width; ++x) both.at(c, x, y) = left.at(c, x, y);
    for (int y = 0; y < right.height; ++y)
      for (int x = 0; x < right.width; ++x) both.at(c, left.width + gap + x, y) = right.at(c, x, y);
  }
  return both;
}

}  // namespace lm::render
