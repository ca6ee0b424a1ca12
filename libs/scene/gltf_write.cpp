// glTF 2.0 writing at the JSON level: the document as read is edited in
// place, so nodes, materials, textures, images, unknown extensions and
// extras pass through untouched. Only the triangle primitives read into
// Scene::meshes get new accessors; the accessors and buffer views nothing
// references any more are dropped, and every buffer is repacked into one.
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "core/error.h"
#include "core/float_store.h"
#include "scene/gltf_accessor.h"
#include "scene/gltf_document.h"

namespace lm::scene {
namespace {

namespace fs = std::filesystem;
using Key = std::tuple<int, int, int>;  // node, mesh, primitive

bool same_matrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
}

template <class A, class B>
bool same(const A& a, const B& b) {
  return same_matrix(Eigen::MatrixXd(a.template cast<double>()), Eigen::MatrixXd(b.template cast<double>()));
}

bool same_data(const Mesh& a, const Mesh& b) {
  if (a.material != b.material || !same(a.V, b.V) || !same(a.N, b.N) || !same(a.UV0, b.UV0) || !same(a.UV1, b.UV1) ||
      !same(a.F, b.F) || a.other_attributes.size() != b.other_attributes.size())
    return false;
  for (const auto& [name, values] : a.other_attributes) {
    const auto it = b.other_attributes.find(name);
    if (it == b.other_attributes.end() || !same_matrix(values, it->second)) return false;
  }
  return true;
}

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t a = static_cast<unsigned char>(bytes[i]);
    const uint32_t b = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0;
    const uint32_t c = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0;
    const uint32_t triple = (a << 16) | (b << 8) | c;
    out += table[(triple >> 18) & 63];
    out += table[(triple >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(triple >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[triple & 63] : '=';
  }
  return out;
}

Json matrix_json(const Eigen::Affine3d& t) {
  Json m = Json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m.push_back(t.matrix()(r, c));
  return m;
}

Json vector_json(const Eigen::Vector3d& v) { return Json::array({v[0], v[1], v[2]}); }

void add_extension_used(Json& j, const std::string& name) {
  Json& used = j["extensionsUsed"];
  if (!used.is_array()) used = Json::array();
  if (std::find(used.begin(), used.end(), name) == used.end()) used.push_back(name);
}

// Calls `visit(reference)` for every JSON value that holds an accessor index.
template <class Visit>
void for_each_accessor_reference(Json& j, Visit visit) {
  if (j.contains("meshes"))
    for (Json& mesh : j["meshes"]) {
      if (!mesh.contains("primitives")) continue;
      for (Json& p : mesh["primitives"]) {
        if (p.contains("attributes"))
          for (auto& [name, ref] : p["attributes"].items()) visit(ref);
        if (p.contains("indices")) visit(p["indices"]);
        if (p.contains("targets"))
          for (Json& target : p["targets"])
            for (auto& [name, ref] : target.items()) visit(ref);
      }
    }
  if (j.contains("skins"))
    for (Json& skin : j["skins"])
      if (skin.contains("inverseBindMatrices")) visit(skin["inverseBindMatrices"]);
  if (j.contains("animations"))
    for (Json& animation : j["animations"])
      if (animation.contains("samplers"))
        for (Json& sampler : animation["samplers"]) {
          if (sampler.contains("input")) visit(sampler["input"]);
          if (sampler.contains("output")) visit(sampler["output"]);
        }
  if (j.contains("nodes"))
    for (Json& node : j["nodes"]) {
      if (!node.contains("extensions") || !node["extensions"].contains("EXT_mesh_gpu_instancing")) continue;
      Json& instancing = node["extensions"]["EXT_mesh_gpu_instancing"];
      if (instancing.contains("attributes"))
        for (auto& [name, ref] : instancing["attributes"].items()) visit(ref);
    }
}

template <class Visit>
void for_each_view_reference(Json& j, Visit visit) {
  if (j.contains("accessors"))
    for (Json& a : j["accessors"]) {
      if (a.contains("bufferView")) visit(a["bufferView"]);
      if (a.contains("sparse")) {
        if (a["sparse"].contains("indices")) visit(a["sparse"]["indices"]["bufferView"]);
        if (a["sparse"].contains("values")) visit(a["sparse"]["values"]["bufferView"]);
      }
    }
  if (j.contains("images"))
    for (Json& image : j["images"])
      if (image.contains("bufferView")) visit(image["bufferView"]);
}

// A primitive waiting for its accessors: `json` is its final place in the document.
struct Pending {
  size_t mesh_index;
  size_t primitive_index;
  const Mesh* mesh;
  Json original_attributes;  // the attribute formats it was read with (accessor JSON by name)
  int original_index_type;
};

struct Writer {
  const Scene& scene;
  Json j;
  std::vector<std::string> in_buffers;
  std::set<Key> read_primitives;
  std::set<int> read_nodes;
  std::string bin;
  std::vector<Pending> pending;

  void align(size_t to) {
    while (bin.size() % to != 0) bin.push_back('\0');
  }

  int add_root_node(Json node) {
    Json& nodes = j["nodes"];
    if (!nodes.is_array()) nodes = Json::array();
    nodes.push_back(std::move(node));
    const int index = static_cast<int>(nodes.size()) - 1;
    if (!j.contains("scenes") || j["scenes"].empty()) {
      j["scenes"] = Json::array({Json{{"nodes", Json::array()}}});
      j["scene"] = 0;
    }
    const size_t s = j.value("scene", 0);
    Json& roots = j["scenes"][s < j["scenes"].size() ? s : 0]["nodes"];
    if (!roots.is_array()) roots = Json::array();
    roots.push_back(index);
    read_nodes.insert(index);
    return index;
  }

  // Gives a mesh that the document does not know yet its own glTF node and mesh.
  Key place_new_mesh(const Mesh& mesh) {
    Json& meshes = j["meshes"];
    if (!meshes.is_array()) meshes = Json::array();
    Json primitive{{"attributes", Json::object()}};
    meshes.push_back(Json{{"name", mesh.name}, {"primitives", Json::array({primitive})}});
    const int mesh_index = static_cast<int>(meshes.size()) - 1;
    Json node{{"name", mesh.name}, {"mesh", mesh_index}};
    if (!mesh.to_world.matrix().isIdentity(0.0)) node["matrix"] = matrix_json(mesh.to_world);
    const Key key{add_root_node(std::move(node)), mesh_index, 0};
    read_primitives.insert(key);
    return key;
  }

  std::map<Key, const Mesh*> place_meshes() {
    std::map<Key, const Mesh*> placed;
    for (const Mesh& mesh : scene.meshes) {
      const Key key{mesh.gltf_node, mesh.gltf_mesh, mesh.gltf_primitive};
      if (read_primitives.count(key) && !placed.count(key)) placed[key] = &mesh;
      else placed[place_new_mesh(mesh)] = &mesh;
    }
    return placed;
  }

  // One glTF mesh: its nodes with the same primitive data share it, the others get copies.
  void rewrite_mesh(int m, const std::map<Key, const Mesh*>& placed) {
    const Json original = j["meshes"][static_cast<size_t>(m)];
    const Json primitives = original.value("primitives", Json::array());
    std::vector<int> users;
    bool needs_original = false;
    for (size_t n = 0; n < j["nodes"].size(); ++n) {
      if (j["nodes"][n].value("mesh", -1) != m) continue;
      if (read_nodes.count(static_cast<int>(n))) users.push_back(static_cast<int>(n));
      else needs_original = true;
    }
    // Per user node: for each original primitive, its mesh (nullptr = kept verbatim), or dropped.
    using Entry = std::pair<bool, const Mesh*>;  // (present, data)
    std::vector<std::pair<std::vector<Entry>, std::vector<int>>> groups;
    for (const int n : users) {
      std::vector<Entry> entries;
      for (size_t p = 0; p < primitives.size(); ++p) {
        const Key key{n, m, static_cast<int>(p)};
        if (!read_primitives.count(key)) entries.push_back({true, nullptr});
        else if (const auto it = placed.find(key); it != placed.end()) entries.push_back({true, it->second});
        else entries.push_back({false, nullptr});
      }
      auto same_entries = [&](const std::vector<Entry>& other) {
        for (size_t p = 0; p < entries.size(); ++p) {
          if (entries[p].first != other[p].first || (entries[p].second == nullptr) != (other[p].second == nullptr)) return false;
          if (entries[p].second && !same_data(*entries[p].second, *other[p].second)) return false;
        }
        return true;
      };
      auto group = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return same_entries(g.first); });
      if (group == groups.end()) groups.push_back({entries, {n}});
      else group->second.push_back(n);
    }
    for (size_t g = 0; g < groups.size(); ++g) {
      size_t target = static_cast<size_t>(m);
      if (g > 0 || needs_original) {
        j["meshes"].push_back(original);
        target = j["meshes"].size() - 1;
      }
      for (const int n : groups[g].second) j["nodes"][static_cast<size_t>(n)]["mesh"] = target;
      Json out = Json::array();
      for (size_t p = 0; p < primitives.size(); ++p) {
        const auto& [present, data] = groups[g].first[p];
        if (!present) continue;
        if (!data) {
          out.push_back(primitives[p]);
          continue;
        }
        out.push_back(rewritten_primitive(primitives[p], *data));
        pending.push_back({target, out.size() - 1, data, original_formats(primitives[p]), original_index_type(primitives[p])});
      }
      j["meshes"][target]["primitives"] = out;
    }
  }

  Json original_formats(const Json& primitive) const {
    Json formats = Json::object();
    const Json attributes = primitive.value("attributes", Json::object());
    const size_t accessor_count = j.contains("accessors") ? j["accessors"].size() : 0;
    for (const auto& [name, ref] : attributes.items())
      if (ref.is_number_integer() && ref.get<size_t>() < accessor_count)
        formats[name] = j["accessors"][ref.get<size_t>()];
    return formats;
  }

  int original_index_type(const Json& primitive) const {
    if (!primitive.contains("indices") || !j.contains("accessors")) return 0;
    const size_t ref = primitive["indices"].get<size_t>();
    return ref < j["accessors"].size() ? j["accessors"][ref].value("componentType", 0) : 0;
  }

  Json rewritten_primitive(const Json& original, const Mesh& mesh) const {
    Json p = original;
    p["attributes"] = Json::object();
    p.erase("indices");
    if (mesh.material >= 0) p["material"] = mesh.material;
    else p.erase("material");
    // Morph targets stay only while the vertices they displace are still the same ones.
    if (p.contains("targets")) {
      const Json formats = original_formats(original);
      const bool same_count = formats.contains("POSITION") && formats["POSITION"].value("count", -1) == mesh.vertex_count();
      if (!same_count) p.erase("targets");
    }
    return p;
  }

  // Drops the accessors nothing references and renumbers the references.
  void prune_accessors() {
    if (!j.contains("accessors")) return;
    std::set<size_t> used;
    for_each_accessor_reference(j, [&](Json& ref) { used.insert(ref.get<size_t>()); });
    std::map<size_t, size_t> renumber;
    Json kept = Json::array();
    for (const size_t a : used)
      if (a < j["accessors"].size()) {
        renumber[a] = kept.size();
        kept.push_back(j["accessors"][a]);
      }
    for_each_accessor_reference(j, [&](Json& ref) { ref = renumber.at(ref.get<size_t>()); });
    j["accessors"] = kept;
  }

  // Keeps the referenced buffer views, copying their bytes into the one new buffer.
  void repack_views() {
    if (!j.contains("bufferViews")) return;
    std::set<size_t> used;
    for_each_view_reference(j, [&](Json& ref) { used.insert(ref.get<size_t>()); });
    std::map<size_t, size_t> renumber;
    Json kept = Json::array();
    for (const size_t v : used) {
      if (v >= j["bufferViews"].size()) continue;
      Json view = j["bufferViews"][v];
      const size_t buffer = view.value("buffer", 0), offset = view.value("byteOffset", 0), length = view.value("byteLength", 0);
      if (buffer >= in_buffers.size() || offset + length > in_buffers[buffer].size())
        throw Error(scene.source_path, "bufferView " + std::to_string(v) + " runs past its buffer");
      align(8);
      view["buffer"] = 0;
      view["byteOffset"] = bin.size();
      bin.append(in_buffers[buffer], offset, length);
      renumber[v] = kept.size();
      kept.push_back(view);
    }
    for_each_view_reference(j, [&](Json& ref) { ref = renumber.at(ref.get<size_t>()); });
    j["bufferViews"] = kept;
  }

  // Appends one accessor (with its own buffer view) holding `values` in the given format.
  size_t add_accessor(const Eigen::MatrixXd& values, int component_type, bool normalized, int target, bool bounds) {
    const int size = gltf::component_size(component_type);
    const auto components = static_cast<int>(values.cols());
    int element = components * size;
    // Vertex attributes start each element on a 4-byte boundary (glTF §3.6.2.4).
    const int stride = target == gltf::kArrayBuffer ? (element + 3) / 4 * 4 : element;
    align(8);
    const size_t offset = bin.size();
    bin.resize(offset + static_cast<size_t>(stride) * static_cast<size_t>(values.rows()), '\0');
    auto* out = reinterpret_cast<unsigned char*>(bin.data() + offset);
    for (Eigen::Index r = 0; r < values.rows(); ++r)
      for (int c = 0; c < components; ++c) gltf::encode(values(r, c), out + r * stride + c * size, component_type, normalized);
    Json view{{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bin.size() - offset}};
    if (stride != element) view["byteStride"] = stride;
    if (target) view["target"] = target;
    Json& views = j["bufferViews"];
    if (!views.is_array()) views = Json::array();
    views.push_back(view);
    Json accessor{{"bufferView", views.size() - 1}, {"componentType", component_type}, {"count", values.rows()},
                  {"type", gltf::type_name(components)}};
    if (normalized) accessor["normalized"] = true;
    if (bounds && values.rows() > 0) {
      // min/max of the values as stored, as the spec requires for POSITION.
      const Eigen::MatrixXd stored = stored_as_float(values);
      Json lo = Json::array(), hi = Json::array();
      for (int c = 0; c < components; ++c) {
        lo.push_back(stored.col(c).minCoeff());
        hi.push_back(stored.col(c).maxCoeff());
      }
      accessor["min"] = lo;
      accessor["max"] = hi;
    }
    Json& accessors = j["accessors"];
    if (!accessors.is_array()) accessors = Json::array();
    accessors.push_back(accessor);
    return accessors.size() - 1;
  }

  // The original accessor format when every value survives it exactly, else float.
  size_t add_attribute(const std::string& name, const Eigen::MatrixXd& values, const Json& formats) {
    int type = gltf::kFloat;
    bool normalized = false;
    if (formats.contains(name) && gltf::component_count(formats[name].value("type", "")) == values.cols()) {
      const int original = formats[name].value("componentType", gltf::kFloat);
      const bool original_normalized = formats[name].value("normalized", false);
      const bool exact = gltf::component_size(original) > 0 &&
                         std::all_of(values.data(), values.data() + values.size(),
                                     [&](double x) { return gltf::is_exact(x, original, original_normalized); });
      if (exact) {
        type = original;
        normalized = original_normalized;
      }
    } else if (name.rfind("JOINTS_", 0) == 0) {
      type = gltf::kUnsignedShort;
    }
    return add_accessor(values, type, normalized, gltf::kArrayBuffer, name == "POSITION");
  }

  void write_pending() {
    for (const Pending& p : pending) {
      const Mesh& mesh = *p.mesh;
      Json attributes = Json::object();
      attributes["POSITION"] = add_attribute("POSITION", mesh.V, p.original_attributes);
      if (mesh.N.rows() == mesh.V.rows() && mesh.V.rows() > 0) attributes["NORMAL"] = add_attribute("NORMAL", mesh.N, p.original_attributes);
      if (mesh.UV0.rows() == mesh.V.rows() && mesh.V.rows() > 0)
        attributes["TEXCOORD_0"] = add_attribute("TEXCOORD_0", mesh.UV0, p.original_attributes);
      if (mesh.has_lightmap_uvs()) attributes["TEXCOORD_1"] = add_attribute("TEXCOORD_1", mesh.UV1, p.original_attributes);
      for (const auto& [name, values] : mesh.other_attributes)
        if (values.rows() == mesh.V.rows()) attributes[name] = add_attribute(name, values, p.original_attributes);
      Eigen::MatrixXd indices(mesh.F.size(), 1);
      for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
        for (int k = 0; k < 3; ++k) indices(3 * f + k, 0) = mesh.F(f, k);
      const double max_index = mesh.F.size() ? indices.maxCoeff() : 0;
      int type = max_index < 65535 ? gltf::kUnsignedShort : gltf::kUnsignedInt;
      if (p.original_index_type == gltf::kUnsignedByte && max_index < 255) type = gltf::kUnsignedByte;
      if (p.original_index_type == gltf::kUnsignedInt) type = gltf::kUnsignedInt;
      Json& primitive = j["meshes"][p.mesh_index]["primitives"][p.primitive_index];
      // Keep the original attribute order, then any new ones.
      Json ordered = Json::object();
      for (const auto& [name, ref] : p.original_attributes.items())
        if (attributes.contains(name)) ordered[name] = attributes[name];
      for (const auto& [name, ref] : attributes.items())
        if (!ordered.contains(name)) ordered[name] = ref;
      primitive["attributes"] = ordered;
      primitive["indices"] = add_accessor(indices, type, false, gltf::kElementArrayBuffer, false);
    }
  }

  Json material_json(const Material& m) const {
    Json out{{"name", m.name},
             {"pbrMetallicRoughness", Json{{"baseColorFactor", {m.albedo[0], m.albedo[1], m.albedo[2], 1.0}},
                                           {"metallicFactor", 0.0}}}};
    set_emission(out, m.emission);
    if (m.double_sided) out["doubleSided"] = true;
    return out;
  }

  // emissiveFactor is clamped to [0, 1] by the spec; larger radiance goes to the strength.
  static void set_emission(Json& material, const Eigen::Vector3d& emission) {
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

  void write_materials(const std::vector<Material>& read) {
    Json& materials = j["materials"];
    if (!materials.is_array()) materials = Json::array();
    for (size_t i = 0; i < scene.materials.size(); ++i) {
      const Material& m = scene.materials[i];
      if (i >= read.size() || i >= materials.size()) {
        materials.push_back(material_json(m));
        continue;
      }
      const Material& before = read[i];
      Json& out = materials[i];
      if (m.albedo != before.albedo) {
        Json& factor = out["pbrMetallicRoughness"]["baseColorFactor"];
        const double alpha = factor.is_array() && factor.size() == 4 ? factor[3].get<double>() : 1.0;
        factor = {m.albedo[0], m.albedo[1], m.albedo[2], alpha};
      }
      if (m.emission != before.emission) set_emission(out, m.emission);
      if (m.double_sided != before.double_sided) out["doubleSided"] = m.double_sided;
    }
    if (materials.empty()) j.erase("materials");
    for (const Json& m : j.value("materials", Json::array()))
      if (m.contains("extensions") && m["extensions"].contains("KHR_materials_emissive_strength"))
        add_extension_used(j, "KHR_materials_emissive_strength");
  }

  void write_new_lights(size_t read_count) {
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
      add_root_node(std::move(node));
      add_extension_used(j, "KHR_lights_punctual");
    }
  }

  // Relative image URIs are relative to the file: re-aim them when the file moves.
  void rebase_images(const std::string& from_dir, const std::string& to_dir) {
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

  void write_atlas() {
    if (scene.atlas.resolution <= 0) return;
    j["asset"]["extras"]["lightmap"] = Json{{"resolution", scene.atlas.resolution},
                                            {"padding", scene.atlas.padding},
                                            {"texels_per_unit", scene.atlas.texels_per_unit}};
    if (!scene.atlas.lightmap.empty()) j["asset"]["extras"]["lightmap"]["image"] = scene.atlas.lightmap;
    if (!scene.atlas.preview.empty()) j["asset"]["extras"]["lightmap"]["preview"] = scene.atlas.preview;
  }

  void write_buffer(bool binary) {
    align(4);
    if (bin.empty()) {
      j.erase("buffers");
      return;
    }
    Json buffer = j.contains("buffers") && !j["buffers"].empty() ? j["buffers"][0] : Json::object();
    buffer.erase("uri");
    buffer["byteLength"] = bin.size();
    if (!binary) buffer["uri"] = "data:application/octet-stream;base64," + base64(bin);
    j["buffers"] = Json::array({buffer});
  }
};

std::string glb_container(const std::string& json, const std::string& bin) {
  std::string json_chunk = json;
  while (json_chunk.size() % 4) json_chunk.push_back(' ');
  std::string bin_chunk = bin;
  while (bin_chunk.size() % 4) bin_chunk.push_back('\0');
  auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const size_t bin_part = bin_chunk.empty() ? 0 : 8 + bin_chunk.size();
  const auto total = static_cast<uint32_t>(12 + 8 + json_chunk.size() + bin_part);
  std::string out = "glTF" + u32(2) + u32(total) + u32(static_cast<uint32_t>(json_chunk.size())) + u32(0x4E4F534Au) + json_chunk;
  if (!bin_chunk.empty()) out += u32(static_cast<uint32_t>(bin_chunk.size())) + u32(0x004E4942u) + bin_chunk;
  return out;
}

std::string document_bytes(const Scene& scene, bool binary, const std::string& out_dir) {
  Writer w{scene, {}, {}, {}, {}, {}, {}};
  std::vector<Material> read_materials;
  size_t read_lights = 0;
  if (scene.gltf) {
    w.j = scene.gltf->json;
    w.in_buffers = scene.gltf->buffers;
    w.read_primitives = scene.gltf->read_primitives;
    w.read_nodes = scene.gltf->read_nodes;
    read_materials = scene.gltf->read_materials;
    read_lights = scene.gltf->read_light_count;
    w.rebase_images(scene.gltf->base_dir, out_dir);
  } else {
    w.j = Json{{"asset", Json{{"version", "2.0"}, {"generator", "adaptive_lightmaps"}}}};
  }
  const std::map<Key, const Mesh*> placed = w.place_meshes();
  const int mesh_count = static_cast<int>(w.j.value("meshes", Json::array()).size());
  for (int m = 0; m < mesh_count; ++m) w.rewrite_mesh(m, placed);
  w.prune_accessors();
  w.repack_views();
  w.write_pending();
  w.write_materials(read_materials);
  w.write_new_lights(read_lights);
  w.write_atlas();
  w.write_buffer(binary);
  const std::string json = w.j.dump(binary ? -1 : 2);
  return binary ? glb_container(json, w.bin) : json + "\n";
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
