// A picture of a lightmap UV layout: every chart in its own colour on black
// (unused texels and gutters), and optionally the relaxed warp grid drawn
// over it — the method's figures of the layout before and after.
#pragma once

#include "core/image.h"
#include "scene/scene.h"
#include "warp/warp_grid.h"

namespace lm::render {

struct LayoutPictureOptions {
  int size = 1024;            ///< picture width and height, pixels
  int grid_every = 8;         ///< draw every k-th warp grid line
  /// Show the layout as a lightmap read through this warp map holds it
  /// (each pixel pulled back through the warp); null: the atlas as it is.
  const warp::WarpGrid* through = nullptr;
};

/// The charts of every receiver's TEXCOORD_1 on lightmap page `scene.page`
/// (scene::select_page) in [0, 1]² (v down, as stored), through
/// options.through when set, and, when `warp` is given, its grid lines.
Image layout_picture(const scene::Scene& scene, const warp::WarpGrid* warp, const LayoutPictureOptions& options = {});

}  // namespace lm::render
