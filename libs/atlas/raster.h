// Texel rasterization of UV triangles (CONVENTIONS.md "Lightmap texels":
// texel (x, y) covers [x, x+1) × [y, y+1) in texel units). Footprints are
// conservative (every texel the triangle touches), for packing; coverage
// counts texel centres inside a triangle, for the report.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

namespace lm::atlas {

/// A set of texels stored as sorted, disjoint runs [first, last] per row.
struct Footprint {
  int width = 0, height = 0;
  std::vector<std::vector<std::array<int, 2>>> rows;  ///< #height rows of runs
  long long texels() const;
};

/// Every texel of a width × height grid that a triangle touches (closed
/// triangles, grown by `epsilon` texels so rounding never misses one).
/// Points are in texel units; parts outside the grid are dropped.
Footprint conservative_footprint(const std::vector<std::array<int, 3>>& tri, const std::vector<Eigen::Vector2d>& p,
                                 int width, int height, double epsilon = 1e-4);

/// The footprint grown by `radius` texels in x and y (Chebyshev distance),
/// in a grid larger by `radius` on every side.
Footprint dilate(const Footprint& footprint, int radius);

/// Marks in `covered` (row-major width × height) every texel whose centre
/// lies inside or on a triangle given in texel units.
void cover_texel_centres(const std::vector<std::array<int, 3>>& tri, const std::vector<Eigen::Vector2d>& p, int width,
                         int height, std::vector<char>& covered);

}  // namespace lm::atlas
