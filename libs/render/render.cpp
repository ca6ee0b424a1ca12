#include "render/render.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/bilinear.h"
#include "core/error.h"
#include "trace/trace_scene.h"

namespace lm::render {
namespace {

// Every mesh's world triangles in one trace scene, with the way back from a
// hit's primitive id to its mesh and triangle.
struct SceneGeometry {
  std::unique_ptr<trace::TraceScene> trace;
  std::vector<int> mesh_of;      ///< per primitive
  std::vector<int> triangle_of;  ///< per primitive
};

SceneGeometry scene_geometry(const scene::Scene& scene) {
  Eigen::Index vertices = 0, triangles = 0;
  for (const scene::Mesh& mesh : scene.meshes) vertices += mesh.V.rows(), triangles += mesh.F.rows();
  trace::TraceScene::Positions V(vertices, 3);
  trace::TraceScene::Triangles F(triangles, 3);
  SceneGeometry geometry;
  Eigen::Index v0 = 0, f0 = 0;
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const scene::Mesh& mesh = scene.meshes[m];
    V.middleRows(v0, mesh.V.rows()) = scene::world_positions(mesh).cast<float>();
    F.middleRows(f0, mesh.F.rows()) = mesh.F.array() + int(v0);
    for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
      geometry.mesh_of.push_back(int(m));
      geometry.triangle_of.push_back(int(t));
    }
    v0 += mesh.V.rows();
    f0 += mesh.F.rows();
  }
  geometry.trace = std::make_unique<trace::TraceScene>(V, F);
  return geometry;
}

// Distance (in texels) from a lightmap UV to the nearest texel border.
double texel_border_distance(const Eigen::Vector2d& uv, const Image& lightmap) {
  const double fx = uv.x() * lightmap.width, fy = uv.y() * lightmap.height;
  const double dx = std::abs(fx - std::round(fx)), dy = std::abs(fy - std::round(fy));
  return std::min(dx, dy);
}

Eigen::Vector3d shade(const scene::Scene& scene, const SceneGeometry& geometry, const trace::Hit& hit,
                      const Image& lightmap, const int rgb[3], const RenderOptions& options) {
  const scene::Mesh& mesh = scene.meshes[std::size_t(geometry.mesh_of[std::size_t(hit.primitive)])];
  const scene::Material& material = scene.material_of(mesh);
  if (material.is_emitter()) return material.emission;
  if (!mesh.has_lightmap_uvs()) return Eigen::Vector3d::Zero();
  const auto f = mesh.F.row(geometry.triangle_of[std::size_t(hit.primitive)]);
  const Eigen::Vector2d uv = (1 - hit.u - hit.v) * mesh.UV1.row(f(0)).transpose() +
                             hit.u * mesh.UV1.row(f(1)).transpose() + hit.v * mesh.UV1.row(f(2)).transpose();
  Eigen::Vector3d irradiance;
  for (int c = 0; c < 3; ++c) irradiance[c] = bilinear(lightmap, rgb[c], uv.x(), uv.y());
  Eigen::Vector3d radiance = material.albedo.cwiseProduct(irradiance) / M_PI;
  if (options.texel_grid && texel_border_distance(uv, lightmap) < 0.06) radiance *= 0.25;
  return radiance;
}

}  // namespace

Image render_radiance(const scene::Scene& scene, const Image& lightmap, const Camera& camera,
                      const RenderOptions& options) {
  const int rgb[3] = {lightmap.channel_index("R"), lightmap.channel_index("G"), lightmap.channel_index("B")};
  if (rgb[0] < 0 || rgb[1] < 0 || rgb[2] < 0) throw Error("lightmap has no R, G, B channels");
  const SceneGeometry geometry = scene_geometry(scene);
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
            const trace::Hit hit = geometry.trace->intersect(ray);
            if (hit.found) sum += shade(scene, geometry, hit, lightmap, rgb, options);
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
