// glTF 2.0 writing at the JSON level: the document as read is edited in
// place, so nodes, materials, textures, images, unknown extensions and
// extras pass through untouched. Only the triangle primitives read into
// Scene::meshes get new accessors (gltf_mesh_write.cpp); the accessors and
// buffer views nothing references any more are dropped, and every buffer is
// repacked into one (gltf_buffer.h). The finished lightmap, when the scene
// carries one, is referenced for engines (gltf_lightmap_write.cpp).
#include <filesystem>

#include "core/error.h"
#include "scene/gltf_buffer.h"
#include "scene/gltf_document.h"
#include "scene/gltf_write_steps.h"

namespace lm::scene {
namespace {

namespace fs = std::filesystem;

Json vector_json(const Eigen::Vector3d& v) { return Json::array({v[0], v[1], v[2]}); }

// emissiveFactor is clamped to [0, 1] by the spec; larger radiance goes to the strength.
void set_emission(Json& material, const Eigen::Vector3d& emission) {
  const double strength = emission.maxCoeff();
  if (strength <= 0.0) {
    material.erase("emissiveFactor");
    if (material.contains("extensions")) material["extensions"].erase("KHR_materials_emissive_strength");
    return;
  }
  const double scale = strength > 1.0 ? strength : 1.0;
  material["emissiveFactor"] = vector_json(emission / scale);
  if (scale > 1.0) material["extensions"]["KHR_materials_emissive_strength"] = Json{{"emissiveStrength", scale}};
  else if (material.contains("extensions")) material["extensions"].erase("KHR_materials_emissive_strength");
}

Json material_json(const Material& m) {
  Json out{{"name", m.name},
           {"pbrMetallicRoughness", Json{{"baseColorFactor", {m.albedo[0], m.albedo[1], m.albedo[2], 1.0}},
                                         {"metallicFactor", 0.0}}}};
  set_emission(out, m.emission);
  if (m.double_sided) out["doubleSided"] = true;
  return out;
}

// The material's JSON as read, with what a tool changed written over it.
void write_changes(Json& out, const Material& m, const Material& before) {
  if (m.albedo != before.albedo) {
    Json& factor = out["pbrMetallicRoughness"]["baseColorFactor"];
    const double alpha = factor.is_array() && factor.size() == 4 ? factor[3].get<double>() : 1.0;
    factor = {m.albedo[0], m.albedo[1], m.albedo[2], alpha};
  }
  if (m.emission != before.emission) set_emission(out, m.emission);
  if (m.double_sided != before.double_sided) out["doubleSided"] = m.double_sided;
}

void write_materials(Json& j, const Scene& scene, const std::vector<Material>& read) {
  Json& materials = j["materials"];
  if (!materials.is_array()) materials = Json::array();
  const Json as_read = materials;
  const auto is_read = [&](int i) { return i >= 0 && size_t(i) < read.size() && size_t(i) < as_read.size(); };
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    if (is_read(int(i))) {
      write_changes(materials[i], m, read[i]);
    } else if (is_read(m.copy_of)) {
      materials.push_back(as_read[size_t(m.copy_of)]);
      write_changes(materials.back(), m, read[size_t(m.copy_of)]);
    } else {
      materials.push_back(material_json(m));
    }
  }
  if (materials.empty()) j.erase("materials");
  for (const Json& m : j.value("materials", Json::array()))
    if (m.contains("extensions") && m["extensions"].contains("KHR_materials_emissive_strength"))
      add_extension_used(j, "KHR_materials_emissive_strength");
}

void write_new_lights(Json& j, const Scene& scene, size_t read_count) {
  for (size_t i = read_count; i < scene.lights.size(); ++i) {
    const PunctualLight& light = scene.lights[i];
    Json l{{"type", light.type == LightType::Point ? "point" : light.type == LightType::Spot ? "spot" : "directional"},
           {"color", vector_json(light.color)},
           {"intensity", light.intensity}};
    if (!light.name.empty()) l["name"] = light.name;
    if (light.range > 0 && light.type != LightType::Directional) l["range"] = light.range;
    if (light.type == LightType::Spot)
      l["spot"] = Json{{"innerConeAngle", light.inner_cone_angle}, {"outerConeAngle", light.outer_cone_angle}};
    Json& lights = j["extensions"]["KHR_lights_punctual"]["lights"];
    if (!lights.is_array()) lights = Json::array();
    lights.push_back(l);
    Json node{{"name", light.name.empty() ? "light" : light.name},
              {"extensions", Json{{"KHR_lights_punctual", Json{{"light", lights.size() - 1}}}}}};
    if (light.type != LightType::Directional) node["translation"] = vector_json(light.position);
    if (light.type != LightType::Point) {
      const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(0, 0, -1), light.direction.normalized());
      node["rotation"] = {q.x(), q.y(), q.z(), q.w()};
    }
    add_root_node(j, std::move(node));
    add_extension_used(j, "KHR_lights_punctual");
  }
}

// Relative image URIs are relative to the file: re-aim them when the file moves.
void rebase_images(Json& j, const std::string& from_dir, const std::string& to_dir) {
  if (!j.contains("images") || from_dir.empty()) return;
  std::error_code error;
  const fs::path from = fs::weakly_canonical(from_dir, error), to = fs::weakly_canonical(to_dir, error);
  if (error || from == to) return;
  for (Json& image : j["images"]) {
    if (!image.contains("uri")) continue;
    const std::string uri = image["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0 || uri.find(':') != std::string::npos || uri.find('%') != std::string::npos ||
        fs::path(uri).is_absolute())
      continue;
    image["uri"] = (from / uri).lexically_normal().lexically_relative(to).generic_string();
  }
}

void write_atlas(Json& j, const Scene& scene) {
  if (scene.atlas.resolution <= 0) return;
  j["asset"]["extras"]["lightmap"] = Json{{"resolution", scene.atlas.resolution},
                                          {"padding", scene.atlas.padding},
                                          {"texels_per_unit", scene.atlas.texels_per_unit}};
  if (scene.atlas.pages > 1) j["asset"]["extras"]["lightmap"]["pages"] = scene.atlas.pages;
  if (!scene.atlas.lightmap.empty()) j["asset"]["extras"]["lightmap"]["image"] = scene.atlas.lightmap;
  if (!scene.atlas.preview.empty()) j["asset"]["extras"]["lightmap"]["preview"] = scene.atlas.preview;
}

std::string document_bytes(const Scene& scene, bool binary, const std::string& out_dir) {
  Json j = scene.gltf ? scene.gltf->json : Json{{"asset", Json{{"version", "2.0"}, {"generator", "adaptive_lightmaps"}}}};
  if (scene.gltf) rebase_images(j, scene.gltf->base_dir, out_dir);
  GltfBuffer buffer;
  write_meshes(j, buffer, scene, scene.gltf ? scene.gltf->buffers : std::vector<std::string>{});
  write_materials(j, scene, scene.gltf ? scene.gltf->read_materials : std::vector<Material>{});
  write_new_lights(j, scene, scene.gltf ? scene.gltf->read_light_count : 0);
  write_atlas(j, scene);
  if (!scene.engine_lightmaps.empty()) write_engine_lightmaps(j, buffer, scene, binary);
  write_buffer(j, buffer, binary);
  const std::string json = j.dump(binary ? -1 : 2);
  return binary ? glb_container(json, buffer.bytes) : json + "\n";
}

}  // namespace

std::string gltf_bytes(const Scene& scene, bool binary, const std::string& out_dir) {
  try {
    return document_bytes(scene, binary, out_dir);
  } catch (const nlohmann::json::exception& e) {
    throw Error(scene.source_path, std::string("cannot write back the glTF as read: ") + e.what());
  }
}

}  // namespace lm::scene
