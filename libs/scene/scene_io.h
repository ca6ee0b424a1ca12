// Reading and writing scenes: glTF 2.0 (.gltf, .glb) through tinygltf, and
// OBJ, PLY, OFF, STL through OpenMesh (OM written, not read).
//
// glTF reading: the default scene (else scene 0, else every root node) is
// walked and every node transform applied through Mesh::to_world; a mesh
// used by two nodes becomes two Mesh entries. Only TRIANGLES primitives are
// read; others are skipped with a line in Scene::warnings (and written back
// untouched). Accessors of every component type (float, normalised or plain
// byte/short, uint) and sparse accessors are decoded; indices of any type or
// none. Material albedo = baseColorFactor, with baseColorTexture as a
// TextureBinding (image, UV set, sampler wrap modes, KHR_texture_transform);
// emission = emissiveFactor × KHR_materials_emissive_strength. Images are
// kept encoded (Scene::images: a bufferView's bytes, a data URI's, or an
// external file's relative to the .gltf or .glb), never decoded here; one
// that cannot be loaded gets a line in Scene::warnings and no bytes.
// KHR_lights_punctual lights are placed by their nodes (direction = the
// node's −Z), and so are perspective cameras (Scene::cameras, in the order
// the scene is walked). asset.extras.lightmap gives Scene::atlas.
//
// glTF writing edits the document as read at the JSON level, so nodes,
// materials, textures, images, unknown extensions and extras survive
// unchanged (key order included). The primitives read into Scene::meshes
// get new accessors in their original component types when the values fit
// exactly (else float); accessors and buffer views nothing uses any more
// are dropped and every buffer is repacked into one: embedded base64 in a
// .gltf, the BIN chunk of a .glb. Nodes sharing a mesh keep sharing it while
// their data stay equal and get their own copies when they differ. Relative
// image URIs are re-aimed when the file moves to another folder. A changed
// material (albedo, emission, double-sidedness) is written back; lights and
// meshes beyond those read are appended as new root nodes. Node transforms
// and lights that were read are written as read. A mesh with TEXCOORD_1 and
// no TEXCOORD_0 gets TEXCOORD_0 = its TEXCOORD_1 (glTF wants the indices
// continuous). Each page's Scene::engine_lightmaps entry, when set, is referenced from
// every receiving material on that page (MOZ_lightmap, FB_materials_lightmap;
// a warp layout's ADLM_lightmap_warp, required), its images by URI in a
// .gltf and in the BIN chunk of a .glb. A material appended with
// Material::copy_of is written as a copy of that material's JSON.
#pragma once

#include <string>

#include "scene/scene.h"

namespace lm::scene {

/// Reads a scene, choosing the format by extension ("-" reads a .glb from
/// standard input). Every node transform is applied through Mesh::to_world.
/// OBJ/PLY/OFF/STL files give one mesh, polygons triangulated, the
/// file's texture coordinates as UV1 (vertices split where they have
/// several), in file vertex order.
/// Throws lm::Error("<path>: <problem>") for a missing, malformed or empty
/// file, NaN or infinite positions ("mesh \"floor\": 12 vertices have NaN
/// positions"), out-of-range indices, an unknown extension, or a required
/// glTF extension that compresses geometry (Draco, meshopt), or an .om file.
Scene read_scene(const std::string& path);

/// Writes `scene` atomically, choosing the format by extension ("-" writes
/// .glb to standard output). For a scene read from glTF, everything a tool
/// did not change (nodes, materials, textures, unknown extensions, extras)
/// is written back as it was read; the meshes' attributes and indices are
/// written from Scene::meshes, and the atlas settings to asset.extras.lightmap.
/// OBJ/PLY/OFF/STL/OM get every mesh merged in world space (UV1 as texture
/// coordinates and normals when every mesh has them; STL positions only).
/// Throws lm::Error naming `path`; nothing is left at `path` on failure.
void write_scene(const std::string& path, const Scene& scene);

/// True for a scene read from OBJ, PLY, OFF or STL: its file holds at
/// most one UV set (an OBJ's `vt`), and that set is the lightmap set,
/// Mesh::UV1 (docs/conventions.md "Scenes and meshes" says why).
bool has_single_uv_set(const Scene& scene);

/// What the scene's file calls the lightmap UV set, for messages:
/// "texture coordinates" when has_single_uv_set, else "TEXCOORD_1" (glTF,
/// and scenes made in memory, which are written as glTF).
std::string lightmap_uv_name(const Scene& scene);

}  // namespace lm::scene
