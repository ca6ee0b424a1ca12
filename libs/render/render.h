// Pictures of a scene lit by its lightmap, the way a game engine shows it:
// primary rays (Embree, through lm::trace), back faces of single-sided
// materials culled (glTF: doubleSided false), the hit's TEXCOORD_1, a
// bilinear lightmap lookup, radiance albedo × E / π with the albedo of
// lm::material (base colour factor × texture × COLOR_0), tone mapping. Used
// to compare the standard and adaptive layouts at the same texel budget.
#pragma once

#include <memory>
#include <vector>

#include "core/image.h"
#include "material/albedo.h"
#include "render/camera.h"
#include "scene/scene.h"
#include "warp/warp_grid.h"
#include "trace/trace_scene.h"
#include "trace/world_triangles.h"

namespace lm::render {

struct RenderOptions {
  bool texel_grid = false;    ///< darken texel borders, to show where texels lie on the surface
  int samples_per_side = 2;   ///< stratified primary rays per pixel side
};

/// One lightmap page as a shader reads it.
struct LightmapPage {
  const Image* lightmap = nullptr;  ///< R, G, B irradiance, lux
  /// The warp map the lightmap is read through (uv_lm = warp(uv1), bilinear
  /// in its cell, as docs/conventions.md's shader does); null: none.
  const warp::WarpGrid* warp = nullptr;
};

/// A scene ready to be pictured: its world triangles in one trace scene,
/// their albedo (textures decoded once) and what each mesh shows.
struct RenderScene {
  trace::WorldTriangles triangles;
  std::unique_ptr<trace::TraceScene> trace;
  material::SurfaceAlbedo albedo;        ///< albedo.warnings(): textures that could not be used
  std::vector<Eigen::Vector3d> emission;  ///< by scene mesh: an emitter's radiance (nits), else zero
  std::vector<char> double_sided;         ///< by scene mesh: seen from behind too
  std::vector<char> lightmapped;          ///< by scene mesh: a receiver with TEXCOORD_1
  std::vector<int> page;                  ///< by scene mesh: its lightmap page
  int pages = 1;                          ///< the atlas's lightmap pages
};

/// Flattens `scene` for render_radiance().
RenderScene prepare_render(const scene::Scene& scene);

/// Linear radiance (R, G, B in nits) of `scene` seen by `camera`, each
/// receiver lit by the lightmap of its page (`pages`, one per page of the
/// atlas, in page order) through its TEXCOORD_1 (and the page's warp map);
/// emitters show their own radiance, the background is black.
/// Throws lm::Error when a lightmap lacks R, G or B or `pages` does not hold
/// one entry per page.
Image render_radiance(const RenderScene& scene, const std::vector<LightmapPage>& pages, const Camera& camera,
                      const RenderOptions& options = {});

/// The scale that maps the 99th percentile of luminance to 0.9, times 2^ev
/// (so two pictures tone-mapped with one scale, by exr::srgb_picture, compare honestly).
double auto_exposure_scale(const Image& radiance, double ev = 0.0);

/// `left` and `right` next to each other with a `gap`-pixel black bar.
Image side_by_side(const Image& left, const Image& right, int gap = 8);

}  // namespace lm::render
