// What `compose --scene-out` gives engines (docs/compose.md "What engines
// read"): the lightmap as an 8-bit PNG whose value times an intensity is the
// irradiance, and a material on every receiver to carry the lightmap
// reference, one material per page (the warp map's 16-bit PNG:
// warp::warp_png_image).
#pragma once

#include <string>

#include "core/image.h"
#include "scene/scene.h"

namespace lm::compose {

/// The lightmap for engines: `picture` R, G, B = sRGB(E / intensity), in
/// [0, 1], for an 8-bit PNG; decoded, E (lux) = intensity × sRGB⁻¹(texel).
struct EngineImage {
  Image picture;
  double intensity = 1.0;  ///< the largest R, G or B of the lightmap (1 for a black one): nothing clips
};

/// `lightmap`'s R, G, B (lux) as an EngineImage. Throws lm::Error when R, G or B is missing.
EngineImage engine_image(const Image& lightmap);

/// `scene` with a plain white material (albedo 1, as Scene::material_of
/// gives) on every receiver that has none: a lightmap reference lives on a
/// material. Returns how many meshes got it.
int give_receivers_materials(scene::Scene& scene);

/// `scene` with one material per lightmap page (a glTF material carries one
/// lightmap): a material on receivers of several pages stays with the lowest
/// page, and each other page gets a copy (Material::copy_of, so a glTF
/// material keeps its JSON) that its receivers take. Returns how many copies
/// it made. Call after give_receivers_materials.
int give_pages_own_materials(scene::Scene& scene);

}  // namespace lm::compose
