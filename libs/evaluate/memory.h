// What a layout costs a game, counted in bytes: the lightmap's texels, the
// warp map's nodes, and the vertices and indices a layout adds to the
// meshes over the standard atlas (a refined mesh pays for its adaptation in
// geometry; a warp map leaves the mesh as it is).
#pragma once

#include <cstddef>
#include <vector>

#include "evaluate/lookup.h"
#include "scene/scene.h"

namespace lm::evaluate {

/// Bytes a texel takes as RGBA16F (uncompressed HDR) and as BC6H (block-compressed HDR).
inline constexpr std::size_t kRgba16fTexelBytes = 8, kBc6hTexelBytes = 1;
/// Bytes a warp map node takes (R, G as UNORM16) and a triangle index (uint32).
inline constexpr std::size_t kWarpNodeBytes = 4, kIndexBytes = 4;

/// What one layout holds.
struct LayoutMemory {
  std::size_t texels = 0;         ///< lightmap texels, every page's
  std::size_t warp_nodes = 0;     ///< warp map nodes, every page's, 0 without one
  std::size_t vertices = 0;       ///< every mesh's
  std::size_t indices = 0;        ///< every mesh's, 3 a triangle
  std::size_t vertex_bytes = 0;   ///< Σ vertices × their stride (scene::vertex_stride_bytes)
};

/// The memory of `mesh`'s layout with its lightmap pages, each of its size
/// and read through its warp map when it has one.
LayoutMemory layout_memory(const scene::Scene& mesh, const std::vector<PageSampling>& pages);

/// Bytes of `layout` at `texel_bytes` a texel: its texels and warp nodes,
/// and the vertices and indices it holds beyond `standard` (none when it
/// holds fewer).
std::size_t layout_bytes(const LayoutMemory& layout, const LayoutMemory& standard, std::size_t texel_bytes);

}  // namespace lm::evaluate
