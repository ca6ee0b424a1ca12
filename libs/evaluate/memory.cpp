#include "evaluate/memory.h"

#include <algorithm>

namespace lm::evaluate {

LayoutMemory layout_memory(const scene::Scene& mesh, const std::vector<PageSampling>& pages) {
  LayoutMemory m;
  for (const PageSampling& page : pages) {
    m.texels += std::size_t(page.width) * std::size_t(page.height);
    if (page.warp) m.warp_nodes += std::size_t(page.warp->width + 1) * std::size_t(page.warp->height + 1);
  }
  for (const scene::Mesh& part : mesh.meshes) {
    m.vertices += std::size_t(part.vertex_count());
    m.indices += 3 * std::size_t(part.triangle_count());
    m.vertex_bytes += std::size_t(part.vertex_count()) * scene::vertex_stride_bytes(part);
  }
  return m;
}

std::size_t layout_bytes(const LayoutMemory& layout, const LayoutMemory& standard, std::size_t texel_bytes) {
  const std::size_t added_vertex_bytes = layout.vertex_bytes - std::min(layout.vertex_bytes, standard.vertex_bytes);
  const std::size_t added_indices = layout.indices - std::min(layout.indices, standard.indices);
  return layout.texels * texel_bytes + layout.warp_nodes * kWarpNodeBytes + added_vertex_bytes +
         added_indices * kIndexBytes;
}

}  // namespace lm::evaluate
