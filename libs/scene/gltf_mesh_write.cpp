// Writing Scene::meshes into the glTF as read: each mesh goes back to the
// primitive it came from (new meshes get new root nodes), nodes that share a
// glTF mesh keep sharing it while their data agree, and every written
// primitive gets new accessors in its original formats where exact.
#include <algorithm>
#include <map>
#include <set>

#include "scene/gltf_accessor.h"
#include "scene/gltf_buffer.h"
#include "scene/gltf_write_steps.h"

namespace lm::scene {
namespace {

using Key = std::tuple<int, int, int>;  // node, mesh, primitive

bool same_matrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
}

template <class A, class B>
bool same(const A& a, const B& b) {
  return same_matrix(Eigen::MatrixXd(a.template cast<double>()), Eigen::MatrixXd(b.template cast<double>()));
}

bool same_data(const Mesh& a, const Mesh& b) {
  if (a.material != b.material || a.lightmap_page != b.lightmap_page || !same(a.V, b.V) || !same(a.N, b.N) || !same(a.UV0, b.UV0) || !same(a.UV1, b.UV1) ||
      !same(a.F, b.F) || a.other_attributes.size() != b.other_attributes.size())
    return false;
  for (const auto& [name, values] : a.other_attributes) {
    const auto it = b.other_attributes.find(name);
    if (it == b.other_attributes.end() || !same_matrix(values, it->second)) return false;
  }
  return true;
}

Json matrix_json(const Eigen::Affine3d& t) {
  Json m = Json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m.push_back(t.matrix()(r, c));
  return m;
}

// A primitive waiting for its accessors: `json` is its final place in the document.
struct Pending {
  size_t mesh_index;
  size_t primitive_index;
  const Mesh* mesh;
  Json original_attributes;  // the attribute formats it was read with (accessor JSON by name)
  int original_index_type;
};

struct MeshWriter {
  const Scene& scene;
  Json& j;
  GltfBuffer& buffer;
  std::set<Key> read_primitives;
  std::set<int> read_nodes;
  std::vector<Pending> pending;

  int add_node(Json node) {
    const int index = add_root_node(j, std::move(node));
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
    const Key key{add_node(std::move(node)), mesh_index, 0};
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

  // extras.lightmap_page on every primitive of an atlas with several pages, none on one page.
  void write_lightmap_page(Json& primitive, const Mesh& mesh) const {
    if (scene.atlas.pages > 1 && mesh.has_lightmap_uvs()) {
      if (!primitive["extras"].is_object()) primitive["extras"] = Json::object();
      primitive["extras"]["lightmap_page"] = mesh.lightmap_page;
    } else if (primitive.contains("extras") && primitive["extras"].is_object() && primitive["extras"].contains("lightmap_page")) {
      primitive["extras"].erase("lightmap_page");
      if (primitive["extras"].empty()) primitive.erase("extras");
    }
  }

  Json rewritten_primitive(const Json& original, const Mesh& mesh) const {
    Json p = original;
    p["attributes"] = Json::object();
    p.erase("indices");
    if (mesh.material >= 0) p["material"] = mesh.material;
    else p.erase("material");
    write_lightmap_page(p, mesh);
    // Morph targets stay only while the vertices they displace are still the same ones.
    if (p.contains("targets")) {
      const Json formats = original_formats(original);
      const bool same_count = formats.contains("POSITION") && formats["POSITION"].value("count", -1) == mesh.vertex_count();
      if (!same_count) p.erase("targets");
    }
    return p;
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
    return buffer.add_accessor(j, values, type, normalized, gltf::kArrayBuffer, name == "POSITION");
  }

  // TEXCOORD indices must run from 0 without a gap (glTF 2.0 §3.7.2.1): a
  // mesh without material UVs gets TEXCOORD_0 = its lightmap UVs as written.
  void write_pending() {
    for (const Pending& p : pending) {
      const Mesh& mesh = *p.mesh;
      Json attributes = Json::object();
      attributes["POSITION"] = add_attribute("POSITION", mesh.V, p.original_attributes);
      if (mesh.N.rows() == mesh.V.rows() && mesh.V.rows() > 0) attributes["NORMAL"] = add_attribute("NORMAL", mesh.N, p.original_attributes);
      if (mesh.UV0.rows() == mesh.V.rows() && mesh.V.rows() > 0)
        attributes["TEXCOORD_0"] = add_attribute("TEXCOORD_0", mesh.UV0, p.original_attributes);
      else if (mesh.has_lightmap_uvs())
        attributes["TEXCOORD_0"] = add_attribute("TEXCOORD_0", mesh.UV1, p.original_attributes);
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
      primitive["indices"] = buffer.add_accessor(j, indices, type, false, gltf::kElementArrayBuffer, false);
    }
  }
};

}  // namespace

void write_meshes(Json& j, GltfBuffer& buffer, const Scene& scene, const std::vector<std::string>& in_buffers) {
  MeshWriter w{scene, j, buffer, {}, {}, {}};
  if (scene.gltf) {
    w.read_primitives = scene.gltf->read_primitives;
    w.read_nodes = scene.gltf->read_nodes;
  }
  const std::map<Key, const Mesh*> placed = w.place_meshes();
  const int mesh_count = static_cast<int>(j.value("meshes", Json::array()).size());
  for (int m = 0; m < mesh_count; ++m) w.rewrite_mesh(m, placed);
  prune_accessors(j);
  repack_views(j, in_buffers, buffer, scene.source_path);
  w.write_pending();
}

int add_root_node(Json& j, Json node) {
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
  return index;
}

}  // namespace lm::scene
