#include "evaluate/lookup.h"

#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/LU>

#include "core/bilinear.h"
#include "core/error.h"

namespace lm::evaluate {

double texel_density(const Vector2d& uv0, const Vector2d& uv1, const Vector2d& uv2, double world_area,
                     int width, int height) {
  const Vector2d e1 = uv1 - uv0, e2 = uv2 - uv0;
  const double uv_area = 0.5 * std::abs(e1.x() * e2.y() - e1.y() * e2.x());
  return world_area > 0 ? double(width) * double(height) * uv_area / world_area : 0.0;
}

Vector3d lightmap_value(const Image& lightmap, const Vector2d& uv) {
  const int r = lightmap.channel_index("R"), g = lightmap.channel_index("G"), b = lightmap.channel_index("B");
  return {bilinear(lightmap, r, uv.x(), uv.y()), bilinear(lightmap, g, uv.x(), uv.y()),
          bilinear(lightmap, b, uv.x(), uv.y())};
}

std::array<TexelRead, 4> texels_read(const Image& lightmap, const Vector2d& uv) {
  const BilinearFootprint f = bilinear_footprint(lightmap.width, lightmap.height, uv.x(), uv.y());
  const int r = lightmap.channel_index("R"), g = lightmap.channel_index("G"), b = lightmap.channel_index("B");
  const int a = lightmap.channel_index("A");
  auto read = [&](int x, int y, double weight) {
    TexelRead t;
    t.x = x;
    t.y = y;
    t.weight = weight;
    t.coverage = a >= 0 ? lightmap.at(a, x, y) : std::numeric_limits<double>::quiet_NaN();
    t.value = Vector3d(lightmap.at(r, x, y), lightmap.at(g, x, y), lightmap.at(b, x, y));
    return t;
  };
  return {read(f.x0, f.y0, (1 - f.tx) * (1 - f.ty)), read(f.x1, f.y0, f.tx * (1 - f.ty)),
          read(f.x0, f.y1, (1 - f.tx) * f.ty), read(f.x1, f.y1, f.tx * f.ty)};
}

LayoutLookup::LayoutLookup(const lm::scene::Scene& mesh, const std::string& path, std::vector<PageSampling> pages)
    : surface_(receiver_surface(mesh, path, /*with_uvs=*/true)), pages_(std::move(pages)) {
  if (surface_.triangle_count() == 0) throw Error(path, "no receiver triangles to look the lightmap up on");
  if (int(pages_.size()) != mesh.atlas.pages) {
    throw Error(path, "the atlas has " + std::to_string(mesh.atlas.pages) + " lightmap pages, " +
                          std::to_string(pages_.size()) + " given to look up");
  }
  for (const lm::scene::Mesh& part : mesh.meshes) mesh_page_.push_back(part.lightmap_page);
  closest_ = std::make_unique<ClosestPointSearch>(surface_);
}

LayoutPoint LayoutLookup::locate(const SurfacePoint& point) const {
  const ClosestHit hit = closest_->find(point.position, point.face_normal);
  LayoutPoint out;
  out.triangle = hit.triangle;
  out.distance = hit.distance;
  out.page = mesh_page_[std::size_t(surface_.mesh[std::size_t(hit.triangle)])];
  out.uv = surface_.uv(hit.triangle, hit.b1, hit.b2);
  const PageSampling& page = pages_[std::size_t(out.page)];
  const Eigen::Vector3i& f = surface_.F[std::size_t(hit.triangle)];
  out.texel_density = texel_density(surface_.UV[std::size_t(f[0])], surface_.UV[std::size_t(f[1])],
                                    surface_.UV[std::size_t(f[2])], surface_.area[std::size_t(hit.triangle)],
                                    page.width, page.height);
  if (page.warp) {
    // The warp enlarges areas around the point by its Jacobian's determinant.
    out.texel_density *= page.warp->jacobian(out.uv).determinant();
    out.uv = page.warp->map(out.uv);
  }
  return out;
}

}  // namespace lm::evaluate
