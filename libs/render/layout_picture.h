// A picture of a lightmap UV layout: every chart in its own colour on black
// (unused texels and gutters), and optionally the relaxed warp grid drawn
// over it — the method's figures of the layout before and after.
#pragma once

#include "core/image.h"
#include "scene/scene.h"

namespace lm::render {

struct LayoutPictureOptions {
  int size = 1024;            ///< picture width and height, pixels
  int grid_every = 8;         ///< draw every k-th warp grid line
};

/// The charts of every receiver's TEXCOORD_1 in [0, 1]² (v down, as stored),
/// and, when `warp` is given (a warp EXR's `u`, `v` nodes), its grid lines.
Image layout_picture(const scene::Scene& scene, const Image* warp, const LayoutPictureOptions& options = {});

}  // namespace lm::render
