#include "render/layout_picture.h"

#include <algorithm>
#include <cmath>

#include "check/charts.h"
#include "core/random.h"

namespace lm::render {
namespace {

using Point = Eigen::Vector2d;

// A bright, stable colour per chart, so neighbouring charts tell apart.
Eigen::Vector3f chart_colour(std::uint64_t chart) {
  const std::uint64_t h = mix64(chart);
  return {0.35f + 0.65f * float(h & 0xff) / 255.0f, 0.35f + 0.65f * float((h >> 8) & 0xff) / 255.0f,
          0.35f + 0.65f * float((h >> 16) & 0xff) / 255.0f};
}

double edge(const Point& a, const Point& b, const Point& p) {
  return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}

void fill_triangle(Image& picture, const Point& a, const Point& b, const Point& c, const Eigen::Vector3f& colour) {
  const int x0 = std::max(0, int(std::floor(std::min({a.x(), b.x(), c.x()}))));
  const int x1 = std::min(picture.width - 1, int(std::ceil(std::max({a.x(), b.x(), c.x()}))));
  const int y0 = std::max(0, int(std::floor(std::min({a.y(), b.y(), c.y()}))));
  const int y1 = std::min(picture.height - 1, int(std::ceil(std::max({a.y(), b.y(), c.y()}))));
  const double area = edge(a, b, c);
  if (area == 0.0) return;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const Point p(x + 0.5, y + 0.5);
      const double w0 = edge(b, c, p) / area, w1 = edge(c, a, p) / area, w2 = edge(a, b, p) / area;
      if (w0 < 0 || w1 < 0 || w2 < 0) continue;
      for (int k = 0; k < 3; ++k) picture.at(k, x, y) = colour[k];
    }
}

void draw_line(Image& picture, const Point& a, const Point& b) {
  const int steps = int(std::ceil((b - a).lpNorm<Eigen::Infinity>())) + 1;
  for (int s = 0; s <= steps; ++s) {
    const Point p = a + (b - a) * (double(s) / steps);
    const int x = int(p.x()), y = int(p.y());
    if (x < 0 || y < 0 || x >= picture.width || y >= picture.height) continue;
    for (int k = 0; k < 3; ++k) picture.at(k, x, y) = 1.0f;
  }
}

void draw_warp_grid(Image& picture, const Image& warp, int every) {
  const Channel& u = warp.channel("u");
  const Channel& v = warp.channel("v");
  auto node = [&](int i, int j) {
    const std::size_t k = warp.offset(i, j);
    return Point(u.texels[k] * picture.width, v.texels[k] * picture.height);
  };
  for (int j = 0; j < warp.height; ++j)
    for (int i = 0; i < warp.width; ++i) {
      if (j % every == 0 && i + 1 < warp.width) draw_line(picture, node(i, j), node(i + 1, j));
      if (i % every == 0 && j + 1 < warp.height) draw_line(picture, node(i, j), node(i, j + 1));
    }
}

}  // namespace

Image layout_picture(const scene::Scene& scene, const Image* warp, const LayoutPictureOptions& options) {
  Image picture(options.size, options.size, {"R", "G", "B"});
  std::uint64_t chart_base = 0;
  for (const scene::Mesh& mesh : scene.meshes) {
    if (!scene.is_receiver(mesh) || !mesh.has_lightmap_uvs()) continue;
    const std::vector<int> charts = check::connected_charts(mesh.F, mesh.V.rows());
    for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
      const auto corner = [&](int k) { return Point(mesh.UV1.row(mesh.F(t, k)).transpose() * options.size); };
      fill_triangle(picture, corner(0), corner(1), corner(2), chart_colour(chart_base + std::uint64_t(charts[std::size_t(t)])));
    }
    chart_base += std::uint64_t(check::chart_count(charts));
  }
  if (warp) draw_warp_grid(picture, *warp, std::max(1, options.grid_every));
  return picture;
}

}  // namespace lm::render
