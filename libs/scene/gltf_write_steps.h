// The steps of writing a Scene as glTF (internal to lm_scene), each editing
// the document's JSON `j` and appending bytes to its one buffer.
#pragma once

#include <string>
#include <vector>

#include "scene/gltf_buffer.h"
#include "scene/gltf_document.h"

namespace lm::scene {

/// Writes every Scene::meshes entry back into the document (new meshes as
/// new root nodes), drops what no longer is referenced and repacks the
/// buffers as read (`in_buffers`) into `buffer`.
void write_meshes(Json& j, GltfBuffer& buffer, const Scene& scene, const std::vector<std::string>& in_buffers);

/// References each page's scene.engine_lightmaps entry from every material
/// of a mesh on that page (MOZ_lightmap, FB_materials_lightmap;
/// ADLM_lightmap_warp for a warp layout) and records the page's files in
/// asset.extras.lightmap (image, preview, warp: at its top for one page, in
/// page_files[page] for several). The images are embedded in `buffer` when
/// `binary`, else referenced by URI. Throws lm::Error when the count is not
/// the atlas's pages or a material is on two pages.
void write_engine_lightmaps(Json& j, GltfBuffer& buffer, const Scene& scene, bool binary);

/// Appends `node` to the nodes and to the roots of the default scene; returns its index.
int add_root_node(Json& j, Json node);

}  // namespace lm::scene
