// Finding a point on a lightmap layout and reading the lightmap there, as
// a GPU would: the closest point on the layout's mesh (which may have split
// or refined triangles), its TEXCOORD_1 by barycentric interpolation, and
// the R, G, B channels of its mesh's lightmap page bilinear between texel
// centres, clamped at the border (docs/conventions.md "Lightmap texels",
// core/bilinear.h).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "evaluate/closest_point.h"
#include "evaluate/sampling.h"
#include "scene/scene.h"
#include "warp/warp_grid.h"

namespace lm::evaluate {

/// A point as the layout sees it.
struct LayoutPoint {
  int triangle = -1;         ///< triangle of the layout's receiver surface
  int page = 0;              ///< the lightmap page of its mesh (scene::Mesh::lightmap_page)
  Vector2d uv{0, 0};         ///< lightmap UV (through the warp map, when the layout has one)
  double distance = 0;       ///< metres from the queried point to the layout's surface
  double texel_density = 0;  ///< texels per m² of the triangle: W·H·(UV area) / (world area)
};

/// Texels per m² of a triangle: `width`·`height`·(UV area) / (world area).
double texel_density(const Vector2d& uv0, const Vector2d& uv1, const Vector2d& uv2, double world_area,
                     int width, int height);

/// R, G, B of `lightmap` at `uv`, bilinear between texel centres, clamped.
Vector3d lightmap_value(const Image& lightmap, const Vector2d& uv);

/// One of the texels a bilinear lookup blends.
struct TexelRead {
  int x = 0, y = 0;     ///< column and row
  double weight = 0;    ///< its bilinear weight; the four sum to 1
  double coverage = 0;  ///< its A (1 chart, 0 gutter); NaN when the lightmap has no A
  Vector3d value{0, 0, 0};  ///< its R, G, B, lux
};

/// The four texels `lightmap_value(lightmap, uv)` blends, in the order
/// (x0, y0), (x1, y0), (x0, y1), (x1, y1) of core/bilinear.h: where a value
/// comes from, and whether gutter texels took part.
std::array<TexelRead, 4> texels_read(const Image& lightmap, const Vector2d& uv);

/// How one lightmap page is read: its size and the warp map it is read
/// through (uv_lm = warp(uv1), as a shader does; null: directly).
struct PageSampling {
  int width = 0, height = 0;
  const warp::WarpGrid* warp = nullptr;
};

/// A layout: the receivers of a mesh with lightmap UVs, each read on its
/// mesh's lightmap page at that page's resolution, directly or through the
/// page's warp map.
class LayoutLookup {
 public:
  /// `pages`: one per page of `mesh`'s atlas, in page order. Throws
  /// lm::Error(`path`, ...) when a receiver has no TEXCOORD_1, the mesh has
  /// no receiver triangle or `pages` does not hold one entry per page. The
  /// warp maps must outlive the lookup.
  LayoutLookup(const lm::scene::Scene& mesh, const std::string& path, std::vector<PageSampling> pages);
  /// A layout of one page, `width` × `height`.
  LayoutLookup(const lm::scene::Scene& mesh, const std::string& path, int width, int height,
               const warp::WarpGrid* warp = nullptr)
      : LayoutLookup(mesh, path, std::vector<PageSampling>{{width, height, warp}}) {}
  LayoutLookup(const LayoutLookup&) = delete;
  LayoutLookup& operator=(const LayoutLookup&) = delete;

  LayoutPoint locate(const SurfacePoint& point) const;

 private:
  Surface surface_;
  std::unique_ptr<ClosestPointSearch> closest_;
  std::vector<PageSampling> pages_;
  std::vector<int> mesh_page_;  ///< by scene mesh, its lightmap page
};

}  // namespace lm::evaluate
