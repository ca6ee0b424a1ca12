#include "warp/warp_grid.h"

#include <algorithm>
#include <cmath>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "core/error.h"
#include "core/float_store.h"
#include "exr/exr_io.h"

namespace lm::warp {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

std::string node_name(int i, int j) { return "(" + std::to_string(i) + ", " + std::to_string(j) + ")"; }

// The displacement of a node that a file stores at `stored`: float32 rounds
// the rest position too, so a stored value equal to float(rest) means "at
// rest", exactly.
double stored_displacement(float stored, double rest) { return stored == float(rest) ? 0.0 : double(stored) - rest; }

// A warp of width × height cells whose node (i, j), resting at r, is
// displaced by displacement(i, j, r).
template <class Displacement>
WarpGrid warp_of_displacements(int width, int height, Displacement displacement) {
  WarpGrid g = identity_warp(width, height);
  for (int j = 0; j <= height; ++j) {
    for (int i = 0; i <= width; ++i) {
      const std::size_t n = g.node_index(i, j);
      const Eigen::Vector2d d = displacement(i, j, g.rest(i, j));
      g.du[n] = d.x();
      g.dv[n] = d.y();
    }
  }
  return g;
}

}  // namespace

bool is_convex_positive(const WarpGrid& g, int i, int j) {
  const Eigen::Vector2d c[4] = {g.node(i, j), g.node(i + 1, j), g.node(i + 1, j + 1), g.node(i, j + 1)};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d& p = c[(k + 3) % 4];
    const Eigen::Vector2d& q = c[k];
    const Eigen::Vector2d& r = c[(k + 1) % 4];
    if (CGAL::orientation(Kernel::Point_2(p.x(), p.y()), Kernel::Point_2(q.x(), q.y()),
                          Kernel::Point_2(r.x(), r.y())) != CGAL::LEFT_TURN) {
      return false;
    }
  }
  return true;
}

WarpGrid::CellPoint WarpGrid::cell_at(const Eigen::Vector2d& uv) const {
  const double x = uv.x() * width, y = uv.y() * height;
  const int i = std::clamp(int(std::floor(x)), 0, width - 1);
  const int j = std::clamp(int(std::floor(y)), 0, height - 1);
  return {i, j, x - i, y - j};
}

Eigen::Vector2d WarpGrid::map(const Eigen::Vector2d& uv) const {
  const auto [i, j, s, t] = cell_at(uv);
  const std::size_t n00 = node_index(i, j), n10 = n00 + 1;
  const std::size_t n01 = n00 + std::size_t(width + 1), n11 = n01 + 1;
  const double w00 = (1 - s) * (1 - t), w10 = s * (1 - t), w01 = (1 - s) * t, w11 = s * t;
  const double ddu = w00 * du[n00] + w10 * du[n10] + w01 * du[n01] + w11 * du[n11];
  const double ddv = w00 * dv[n00] + w10 * dv[n10] + w01 * dv[n01] + w11 * dv[n11];
  // A zero displacement returns the UV itself (even -0.0 stays -0.0).
  return {ddu == 0.0 ? uv.x() : uv.x() + ddu, ddv == 0.0 ? uv.y() : uv.y() + ddv};
}

Eigen::Matrix2d WarpGrid::jacobian(const Eigen::Vector2d& uv) const {
  const auto [i, j, s, t] = cell_at(uv);
  const Eigen::Vector2d p00 = node(i, j), p10 = node(i + 1, j), p01 = node(i, j + 1), p11 = node(i + 1, j + 1);
  Eigen::Matrix2d J;
  J.col(0) = ((1 - t) * (p10 - p00) + t * (p11 - p01)) * width;
  J.col(1) = ((1 - s) * (p01 - p00) + s * (p11 - p10)) * height;
  return J;
}

WarpGrid identity_warp(int width, int height) {
  WarpGrid g;
  g.width = width;
  g.height = height;
  g.du.assign(std::size_t(width + 1) * std::size_t(height + 1), 0.0);
  g.dv = g.du;
  return g;
}

Eigen::Vector2d composed_displacement(const WarpGrid& first, const WarpGrid& then, int i, int j) {
  const Eigen::Vector2d r = first.rest(i, j), p = then.map(first.node(i, j));
  // A node that ends where it started stays exactly at rest.
  return {p.x() == r.x() ? 0.0 : p.x() - r.x(), p.y() == r.y() ? 0.0 : p.y() - r.y()};
}

WarpGrid composed(const WarpGrid& first, const WarpGrid& then) {
  return warp_of_displacements(first.width, first.height,
                               [&](int i, int j, const Eigen::Vector2d&) { return composed_displacement(first, then, i, j); });
}

namespace {

double unorm16(double x) { return std::round(std::clamp(x, 0.0, 1.0) * 65535.0) / 65535.0; }

}  // namespace

Eigen::Vector2d unorm16_displacement(const WarpGrid& grid, int i, int j) {
  const Eigen::Vector2d r = grid.rest(i, j), p = grid.node(i, j);
  return {unorm16(p.x()) - r.x(), unorm16(p.y()) - r.y()};
}

WarpGrid unorm16_warp(const WarpGrid& grid) {
  return warp_of_displacements(grid.width, grid.height,
                               [&](int i, int j, const Eigen::Vector2d&) { return unorm16_displacement(grid, i, j); });
}

void validate_warp(const WarpGrid& g, const std::string& path) {
  if (g.width < 1 || g.height < 1) throw Error(path, "a warp needs at least 2 × 2 nodes");
  for (int j = 0; j <= g.height; ++j) {
    for (int i = 0; i <= g.width; ++i) {
      const Eigen::Vector2d p = g.node(i, j);
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
        throw Error(path, "warp node " + node_name(i, j) + " is NaN or infinite");
      }
      if (p.x() < 0 || p.x() > 1 || p.y() < 0 || p.y() > 1) {
        throw Error(path, "warp node " + node_name(i, j) + " lies outside [0, 1]");
      }
    }
  }
  const std::vector<std::pair<int, int>> folded = folded_cells(g);
  if (!folded.empty()) {
    throw Error(path, "warp cell " + node_name(folded[0].first, folded[0].second) +
                          " is inverted or folded (not strictly convex)" +
                          (folded.size() > 1 ? " (and " + std::to_string(folded.size() - 1) + " more)" : ""));
  }
}

std::vector<std::pair<int, int>> folded_cells(const WarpGrid& g) {
  std::vector<std::pair<int, int>> folded;
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i)
      if (!is_convex_positive(g, i, j)) folded.emplace_back(i, j);
  return folded;
}

Eigen::Vector2d float32_displacement(const Eigen::Vector2d& rest, const Eigen::Vector2d& displacement) {
  const Eigen::Vector2d p = rest + displacement;
  return {stored_displacement(float(stored_as_float(p.x())), rest.x()),
          stored_displacement(float(stored_as_float(p.y())), rest.y())};
}

WarpGrid stored_as_float32(const WarpGrid& grid) {
  return warp_of_displacements(grid.width, grid.height, [&](int i, int j, const Eigen::Vector2d& r) {
    const std::size_t n = grid.node_index(i, j);
    return float32_displacement(r, {grid.du[n], grid.dv[n]});
  });
}

WarpGrid warp_from_image(const Image& image, const std::string& path) {
  exr::require_channels(path, image, {"u", "v"});
  if (image.width < 2 || image.height < 2) throw Error(path, "a warp needs at least 2 × 2 nodes");
  const Channel& u = image.channel("u");
  const Channel& v = image.channel("v");
  WarpGrid g = warp_of_displacements(image.width - 1, image.height - 1, [&](int i, int j, const Eigen::Vector2d& r) {
    return Eigen::Vector2d(stored_displacement(u.texels[image.offset(i, j)], r.x()),
                           stored_displacement(v.texels[image.offset(i, j)], r.y()));
  });
  validate_warp(g, path);
  return g;
}

int cell_texels(const WarpGrid& g, int width, int height, const std::string& path) {
  const int s = g.width > 0 ? width / g.width : 0;
  if (s < 1 || s * g.width != width || s * g.height != height) {
    throw Error(path, "warp of " + std::to_string(g.width + 1) + " × " + std::to_string(g.height + 1) +
                          " nodes does not fit a " + std::to_string(width) + " × " + std::to_string(height) +
                          " lightmap (expected (" + std::to_string(width) + "/S + 1) × (" + std::to_string(height) +
                          "/S + 1) nodes for S texels a cell, e.g. " + std::to_string(width + 1) + " × " +
                          std::to_string(height + 1) + ")");
  }
  return s;
}

WarpGrid read_warp(const std::string& path, int width, int height) {
  const exr::ExrFile file = exr::read_exr(path);
  WarpGrid g = warp_from_image(file.image, path);
  if (width > 0 && height > 0) cell_texels(g, width, height, path);
  return g;
}

std::optional<WarpGrid> read_optional_warp(const std::string& path, int width, int height) {
  if (path.empty()) return std::nullopt;
  return read_warp(path, width, height);
}

namespace {

// The nodes of `g` as an image of its node count: u in the first channel, v
// in the second, the other channels 0.
Image node_image(const WarpGrid& g, const std::vector<std::string>& channels) {
  Image image(g.width + 1, g.height + 1, channels);
  for (int j = 0; j <= g.height; ++j) {
    for (int i = 0; i <= g.width; ++i) {
      const Eigen::Vector2d p = g.node(i, j);
      image.at(0, i, j) = float(p.x());
      image.at(1, i, j) = float(p.y());
    }
  }
  return image;
}

}  // namespace

Image warp_image(const WarpGrid& g) { return node_image(g, {"u", "v"}); }

Image warp_png_image(const WarpGrid& grid) { return node_image(unorm16_warp(grid), {"R", "G", "B"}); }

double max_displacement_texels(const WarpGrid& g) {
  double m = 0;
  for (std::size_t n = 0; n < g.du.size(); ++n) {
    m = std::max({m, std::abs(g.du[n]) * g.width, std::abs(g.dv[n]) * g.height});
  }
  return m;
}

}  // namespace lm::warp
