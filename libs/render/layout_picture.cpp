#include "render/layout_picture.h"

#include <algorithm>
#include <cmath>

#include "check/charts.h"
#include "core/random.h"
#include "warp/warp_inverse.h"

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

void draw_warp_grid(Image& picture, const warp::WarpGrid& warp, int every) {
  auto node = [&](int i, int j) { return Point(warp.node(i, j).cwiseProduct(Point(picture.width, picture.height))); };
  for (int j = 0; j <= warp.height; ++j)
    for (int i = 0; i <= warp.width; ++i) {
      if (j % every == 0 && i < warp.width) draw_line(picture, node(i, j), node(i + 1, j));
      if (i % every == 0 && j < warp.height) draw_line(picture, node(i, j), node(i, j + 1));
    }
}

// `atlas` as the lightmap holds it through `warp`: every pixel's centre
// pulled back to the atlas, which shows there.
Image through_warp(const Image& atlas, const warp::WarpGrid& warp) {
  const warp::WarpInverse inverse(warp);
  Image picture(atlas.width, atlas.height, {"R", "G", "B"});
  for (int y = 0; y < atlas.height; ++y)
    for (int x = 0; x < atlas.width; ++x) {
      const Point q = inverse.map(Point((x + 0.5) / atlas.width, (y + 0.5) / atlas.height));
      const int sx = std::clamp(int(q.x() * atlas.width), 0, atlas.width - 1);
      const int sy = std::clamp(int(q.y() * atlas.height), 0, atlas.height - 1);
      for (int k = 0; k < 3; ++k) picture.at(k, x, y) = atlas.at(k, sx, sy);
    }
  return picture;
}

}  // namespace

Image layout_picture(const scene::Scene& scene, const warp::WarpGrid* warp, const LayoutPictureOptions& options) {
  Image picture(options.size, options.size, {"R", "G", "B"});
  std::uint64_t chart_base = 0;
  for (const scene::Mesh& mesh : scene.meshes) {
    if (!scene.is_in_lightmap(mesh)) continue;
    // glTF's split copies of a vertex belong to one chart.
    const std::vector<int> charts = check::connected_charts(check::welded_faces(mesh.F, mesh.UV1, mesh.V), mesh.V.rows());
    for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
      const auto corner = [&](int k) { return Point(mesh.UV1.row(mesh.F(t, k)).transpose() * options.size); };
      fill_triangle(picture, corner(0), corner(1), corner(2), chart_colour(chart_base + std::uint64_t(charts[std::size_t(t)])));
    }
    chart_base += std::uint64_t(check::chart_count(charts));
  }
  if (options.through) picture = through_warp(picture, *options.through);
  if (warp) draw_warp_grid(picture, *warp, std::max(1, options.grid_every));
  return picture;
}

}  // namespace lm::render
