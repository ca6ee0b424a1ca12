// The finished lightmap where engines look for it (docs/compose.md "What
// engines read"): per page an image, a texture with a clamped linear
// sampler, and on every material of a mesh on that page
//   MOZ_lightmap          {index, texCoord: 1, intensity: I}        (three.js, Hubs: E = I * texel)
//   FB_materials_lightmap {lightmapTexture: {index, texCoord: 1}, lightmapFactor: [I/pi x3]}
// where the texel is the sRGB-decoded PNG value. FB multiplies the base
// colour by factor * texel, so I/pi makes that albedo * E / pi, the radiance.
// A warp layout adds ADLM_lightmap_warp to both texture infos (and to
// extensionsRequired): the lightmap UV is warp(TEXCOORD_1), which a loader
// that does not know it cannot draw.
#include <cassert>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "core/error.h"

#include "scene/gltf_buffer.h"
#include "scene/gltf_write_steps.h"

namespace lm::scene {
namespace {

constexpr int kNearest = 9728, kLinear = 9729, kClampToEdge = 33071;
constexpr const char* kWarpExtension = "ADLM_lightmap_warp";

std::size_t append(Json& j, const char* array, Json item) {
  Json& items = j[array];
  if (!items.is_array()) items = Json::array();
  items.push_back(std::move(item));
  return items.size() - 1;
}

// A URI reference for a relative file path: unreserved characters and '/'
// as they are, every other byte percent-encoded (RFC 3986 §2).
std::string uri_of_path(const std::string& path) {
  static const char* hex = "0123456789ABCDEF";
  std::string uri;
  for (const char c : path) {
    const auto byte = static_cast<unsigned char>(c);
    if (std::isalnum(byte) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') uri += c;
    else uri += {'%', hex[byte >> 4], hex[byte & 15]};
  }
  return uri;
}

// An image, and a texture sampling it with `filter`, clamped to the edge.
std::size_t add_texture(Json& j, GltfBuffer& buffer, const ImageFile& file, const std::string& name, int filter,
                        bool binary) {
  Json image{{"name", name}};
  if (binary) {
    image["bufferView"] = buffer.add_view(j, file.bytes);
    image["mimeType"] = "image/png";
  } else {
    image["uri"] = uri_of_path(file.uri);
  }
  const std::size_t source = append(j, "images", image);
  const std::size_t sampler = append(
      j, "samplers", Json{{"magFilter", filter}, {"minFilter", filter}, {"wrapS", kClampToEdge}, {"wrapT", kClampToEdge}});
  return append(j, "textures", Json{{"name", name}, {"sampler", sampler}, {"source", source}});
}

// The materials of the meshes on each lightmap page (compose gives each
// receiver one, and each page its own: a glTF material carries one lightmap).
std::vector<std::set<int>> page_materials(const Scene& scene) {
  std::vector<std::set<int>> materials(scene.engine_lightmaps.size());
  std::map<int, int> page_of;
  for (const Mesh& mesh : scene.meshes) {
    if (!scene.is_lightmapped(mesh)) continue;
    assert(mesh.material >= 0 && "compose gives every receiver a material before writing");
    const auto [it, is_new] = page_of.emplace(mesh.material, mesh.lightmap_page);
    if (!is_new && it->second != mesh.lightmap_page)
      throw Error(scene.source_path, "material \"" + scene.material_of(mesh).name + "\" is on lightmap pages " +
                                         std::to_string(it->second) + " and " + std::to_string(mesh.lightmap_page) +
                                         " (a glTF material carries one lightmap)");
    materials[static_cast<std::size_t>(mesh.lightmap_page)].insert(mesh.material);
  }
  return materials;
}

Json lightmap_texture_info(std::size_t texture, const Json& warp) {
  Json info{{"index", texture}, {"texCoord", 1}};
  if (!warp.is_null()) info["extensions"][kWarpExtension] = warp;
  return info;
}

// The page's files for the suite's tools (asset.extras.lightmap: at its top
// for one page, in page_files[page] for several).
void record_files(Json& record, const EngineLightmap& lightmap) {
  if (!lightmap.image.empty()) record["image"] = lightmap.image;
  if (!lightmap.preview.empty()) record["preview"] = lightmap.preview;
  if (lightmap.warp) {
    const WarpMap& map = *lightmap.warp;
    record["warp"] = Json{{"exr", uri_of_path(map.exr)}, {"png", uri_of_path(map.png.uri)}, {"width", map.width},
                          {"height", map.height}};
  }
}

// One page's lightmap: its texture (and warp map's) and the references from
// `materials`; `name` names the textures ("lightmap", "lightmap page 2").
void write_page(Json& j, GltfBuffer& buffer, const EngineLightmap& lightmap, const std::set<int>& materials,
                const std::string& name, bool binary) {
  const std::size_t texture = add_texture(j, buffer, lightmap.png, name, kLinear, binary);
  Json warp;  // null: no warp layout
  if (lightmap.warp) {
    const WarpMap& map = *lightmap.warp;
    // texelFetch reads the nodes exactly; NEAREST keeps other samplers from blending them.
    const std::size_t warp_texture = add_texture(j, buffer, map.png, name + " warp", kNearest, binary);
    warp = Json{{"warpTexture", Json{{"index", warp_texture}, {"texCoord", 1}}},
                {"width", map.width},
                {"height", map.height}};
    add_extension_required(j, kWarpExtension);
  }
  for (const int m : materials) {
    Json& extensions = j["materials"][static_cast<std::size_t>(m)]["extensions"];
    Json moz = lightmap_texture_info(texture, warp);
    moz["intensity"] = lightmap.intensity;
    extensions["MOZ_lightmap"] = moz;
    const double factor = lightmap.intensity / M_PI;
    extensions["FB_materials_lightmap"] =
        Json{{"lightmapTexture", lightmap_texture_info(texture, warp)}, {"lightmapFactor", {factor, factor, factor}}};
  }
}

}  // namespace

void write_engine_lightmaps(Json& j, GltfBuffer& buffer, const Scene& scene, bool binary) {
  const std::size_t pages = scene.engine_lightmaps.size();
  if (int(pages) != scene.atlas.pages)
    throw Error(scene.source_path, std::to_string(pages) + " engine lightmaps for an atlas of " +
                                       std::to_string(scene.atlas.pages) + " pages");
  const std::vector<std::set<int>> materials = page_materials(scene);
  for (std::size_t p = 0; p < pages; ++p)
    write_page(j, buffer, scene.engine_lightmaps[p], materials[p],
               pages == 1 ? "lightmap" : "lightmap page " + std::to_string(p), binary);
  // Looked up only now: adding the textures may move j's members (ordered_json keeps them in a vector).
  Json& record = j["asset"]["extras"]["lightmap"];
  if (pages == 1) {
    record_files(record, scene.engine_lightmaps[0]);
  } else {
    record.erase("image");
    record.erase("preview");
    Json& page_files = record["page_files"] = Json::array();
    for (const EngineLightmap& lightmap : scene.engine_lightmaps) record_files(page_files.emplace_back(Json::object()), lightmap);
  }
  add_extension_used(j, "MOZ_lightmap");
  add_extension_used(j, "FB_materials_lightmap");
}

}  // namespace lm::scene
