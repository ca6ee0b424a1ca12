// The warp that `relax` computes, `remap` applies to a mesh's UVs and a
// shader applies as a warp map (docs/conventions.md "Warp files"): a lattice
// of Wc × Hc cells, (Wc+1) × (Hc+1) nodes, node (i, j) resting at
// (i/Wc, j/Hc) and moved to (u, v). For a W × H lightmap a cell is S × S
// texels (Wc = W/S; S = 1: a cell per texel). A point with old lightmap UV
// in cell (i, j) goes to the bilinear blend of the cell's four nodes. Cells
// are strictly convex and positively oriented, so the map is a bijection of
// the unit square.
#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/image.h"

namespace lm::warp {

struct WarpGrid {
  int width = 0;   ///< cells across (Wc); width + 1 nodes per row
  int height = 0;  ///< cells down (Hc)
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
  /// f(i, j) for every cell (i, j) with a corner at node n (up to four).
  template <class F>
  void for_cells_at_node(std::size_t n, F&& f) const {
    const int i = int(n % std::size_t(width + 1)), j = int(n / std::size_t(width + 1));
    for (int cj = std::max(0, j - 1); cj <= std::min(height - 1, j); ++cj)
      for (int ci = std::max(0, i - 1); ci <= std::min(width - 1, i); ++ci) f(ci, cj);
  }
  /// Whether the four nodes of cell (i, j) are at rest: there the warp is the identity.
  bool is_at_rest(int i, int j) const {
    const std::size_t n = node_index(i, j), m = n + std::size_t(width + 1);
    return du[n] == 0 && du[n + 1] == 0 && du[m] == 0 && du[m + 1] == 0 && dv[n] == 0 && dv[n + 1] == 0 &&
           dv[m] == 0 && dv[m + 1] == 0;
  }
  /// A point of the lattice: cell (i, j) and the parameters (s, t) in it.
  struct CellPoint {
    int i = 0, j = 0;
    double s = 0, t = 0;
  };
  /// The cell that holds old lightmap UV `uv` and `uv`'s parameters in it:
  /// cells clamped at the border, so (s, t) leaves [0, 1]² just outside the
  /// square.
  CellPoint cell_at(const Eigen::Vector2d& uv) const;
  /// Where the warp sends old lightmap UV `uv`: bilinear in its cell
  /// (cell_at, so points just outside [0, 1] extrapolate the border cell).
  Eigen::Vector2d map(const Eigen::Vector2d& uv) const;
  /// The bilinear map of cell (i, j) at `x`, a point in lattice units (cell
  /// (i, j) spans [i, i+1] × [j, j+1]) in or on the cell: the blend of the
  /// cell's four nodes. Where map() picks the cell, this takes the one given.
  Eigen::Vector2d in_cell(int i, int j, const Eigen::Vector2d& x) const {
    const double s = x.x() - i, t = x.y() - j;
    return (1 - s) * (1 - t) * node(i, j) + s * (1 - t) * node(i + 1, j) + (1 - s) * t * node(i, j + 1) +
           s * t * node(i + 1, j + 1);
  }
  /// The derivative of map at `uv` (∂(u', v') / ∂(u, v), in the cell of map):
  /// its determinant is how many times the warp enlarges a small area there.
  Eigen::Matrix2d jacobian(const Eigen::Vector2d& uv) const;
};

/// The identity warp of a width × height lattice.
WarpGrid identity_warp(int width, int height);

/// `then` after `first`, on `first`'s lattice: node (i, j) goes to
/// then.map(first.node(i, j)). Inside a cell this is the bilinear blend of
/// the composed nodes, not the exact composition, so the result is a warp of
/// its own to be validated; where `then` is at rest it is `first` exactly.
WarpGrid composed(const WarpGrid& first, const WarpGrid& then);

/// Node (i, j)'s displacement in composed(first, then).
Eigen::Vector2d composed_displacement(const WarpGrid& first, const WarpGrid& then, int i, int j);

/// The node positions a 16-bit warp map stores, as a shader decodes them:
/// each coordinate rounded to the nearest k / 65535 (UNORM16). Rest
/// positions round too (i / W is rarely a k / 65535), so this is the
/// identity only to within half a step: 1/131070 of the square.
WarpGrid unorm16_warp(const WarpGrid& grid);

/// Node (i, j)'s displacement in unorm16_warp(grid).
Eigen::Vector2d unorm16_displacement(const WarpGrid& grid, int i, int j);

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

/// Whether cell (i, j) is strictly convex and positively oriented, as the
/// rest cell is (exact orientation predicates): then the bilinear map's
/// Jacobian is positive over the whole cell.
bool is_convex_positive(const WarpGrid& grid, int i, int j);

/// Cells (i, j) that are not (is_convex_positive), row by row.
std::vector<std::pair<int, int>> folded_cells(const WarpGrid& grid);

/// `grid` as a float32 warp EXR stores it: every node rounded to float, a
/// node whose float equals its rest position's float exactly at rest (what
/// warp_from_image reads back).
WarpGrid stored_as_float32(const WarpGrid& grid);

/// The displacement stored_as_float32 gives a node resting at `rest` and displaced by `displacement`.
Eigen::Vector2d float32_displacement(const Eigen::Vector2d& rest, const Eigen::Vector2d& displacement);

/// Texels per cell side S of `grid` on a `width` × `height` lightmap:
/// width = S·Wc and height = S·Hc. Throws lm::Error(`path`, ...) when the
/// lattice does not divide the lightmap into square cells of whole texels.
int cell_texels(const WarpGrid& grid, int width, int height, const std::string& path);

/// Reads a warp EXR (through lm::exr) and checks that it was made for a
/// `width` × `height` lightmap (cell_texels; 0 accepts any size). Throws
/// lm::Error naming the file.
WarpGrid read_warp(const std::string& path, int width = 0, int height = 0);

/// read_warp of `path`, or none when `path` is empty: a tool's warp option
/// that was not given.
std::optional<WarpGrid> read_optional_warp(const std::string& path, int width = 0, int height = 0);

/// The image form of a warp (channels u, v, float): what `relax` writes.
Image warp_image(const WarpGrid& grid);

/// The 16-bit form of a warp map for engines: channels R = u, G = v as
/// UNORM16 values in [0, 1] (k / 65535), B = 0, to be written with
/// exr::write_png at PngDepth::Sixteen.
Image warp_png_image(const WarpGrid& grid);

/// Largest node displacement in warp cells (Chebyshev): texels for a warp of
/// one cell per texel, the only kind remap follows.
double max_displacement_texels(const WarpGrid& grid);

}  // namespace lm::warp
