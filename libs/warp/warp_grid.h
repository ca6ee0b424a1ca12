// The warp that `relax` computes and `remap` applies (CONVENTIONS.md "Warp
// EXR files", METHOD.md §3 "New UVs"): for a W × H lightmap, (W+1) × (H+1)
// nodes, node (i, j) resting at (i/W, j/H) and moved to (u, v). A point with
// old lightmap UV in cell (i, j) goes to the bilinear blend of the cell's four
// nodes. Cells are strictly convex and positively oriented, so the map is a
// bijection of the unit square.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/image.h"

namespace lm::warp {

struct WarpGrid {
  int width = 0;   ///< cells across = lightmap width in texels; width + 1 nodes per row
  int height = 0;  ///< cells down = lightmap height in texels
  /// Node displacements from rest, (width+1)·(height+1) each, row-major
  /// (node (i, j) at j·(width+1) + i), in UV units. Stored as displacements
  /// so that a node at rest adds exactly 0 and the identity warp returns
  /// every UV bit for bit.
  std::vector<double> du, dv;

  std::size_t node_index(int i, int j) const { return std::size_t(j) * std::size_t(width + 1) + std::size_t(i); }
  /// Rest position of node (i, j): (i/W, j/H).
  Eigen::Vector2d rest(int i, int j) const { return {double(i) / width, double(j) / height}; }
  /// Moved position of node (i, j).
  Eigen::Vector2d node(int i, int j) const {
    const std::size_t n = node_index(i, j);
    return rest(i, j) + Eigen::Vector2d(du[n], dv[n]);
  }
  /// Where the warp sends old lightmap UV `uv`: bilinear in its cell (cells
  /// clamped at the border, so points just outside [0, 1] extrapolate the
  /// border cell).
  Eigen::Vector2d map(const Eigen::Vector2d& uv) const;
};

/// The identity warp of a width × height lightmap.
WarpGrid identity_warp(int width, int height);

/// A warp whose node (i, j) sits at f(i/W, j/H).
template <class F>
WarpGrid warp_from_function(int width, int height, F&& f) {
  WarpGrid g = identity_warp(width, height);
  for (int j = 0; j <= height; ++j) {
    for (int i = 0; i <= width; ++i) {
      const Eigen::Vector2d r = g.rest(i, j);
      const Eigen::Vector2d p = f(r);
      g.du[g.node_index(i, j)] = p.x() - r.x();
      g.dv[g.node_index(i, j)] = p.y() - r.y();
    }
  }
  return g;
}

/// The warp held by an image of (W+1) × (H+1) texels with channels `u` and
/// `v`. A node whose float equals float(i/W) (or float(j/H)) is taken to be
/// exactly at rest, so a float32 identity file is the exact identity.
/// Throws lm::Error("<path>: ...") for missing channels, fewer than 2 × 2
/// nodes, NaN or infinite nodes, nodes outside [0, 1], and any cell that is
/// not strictly convex and positively oriented (inverted or folded), naming
/// the first such cell.
WarpGrid warp_from_image(const Image& image, const std::string& path);

/// The same checks on a grid built in memory.
void validate_warp(const WarpGrid& grid, const std::string& path);

/// Reads a warp EXR (through lm::exr) and checks that it was made for a
/// `width` × `height` lightmap (0 accepts any size). Throws lm::Error naming
/// the file.
WarpGrid read_warp(const std::string& path, int width = 0, int height = 0);

/// The image form of a warp (channels u, v, float): what `relax` writes.
Image warp_image(const WarpGrid& grid);

/// Largest node displacement, in texels (Chebyshev).
double max_displacement_texels(const WarpGrid& grid);

}  // namespace lm::warp
