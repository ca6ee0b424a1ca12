#include "scene/gltf_buffer.h"

#include <algorithm>
#include <map>
#include <set>

#include "core/error.h"
#include "core/float_store.h"
#include "scene/gltf_accessor.h"

namespace lm::scene {
namespace {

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

}  // namespace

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

void GltfBuffer::align(std::size_t to) {
  while (bytes.size() % to != 0) bytes.push_back('\0');
}

std::size_t GltfBuffer::add_view(Json& j, const std::string& data, int target, int stride) {
  align(8);
  Json view{{"buffer", 0}, {"byteOffset", bytes.size()}, {"byteLength", data.size()}};
  if (stride) view["byteStride"] = stride;
  if (target) view["target"] = target;
  bytes += data;
  Json& views = j["bufferViews"];
  if (!views.is_array()) views = Json::array();
  views.push_back(view);
  return views.size() - 1;
}

std::size_t GltfBuffer::add_accessor(Json& j, const Eigen::MatrixXd& values, int component_type, bool normalized,
                                     int target, bool bounds) {
  const int size = gltf::component_size(component_type);
  const auto components = static_cast<int>(values.cols());
  const int element = components * size;
  // Vertex attributes start each element on a 4-byte boundary (glTF §3.6.2.4).
  const int stride = target == gltf::kArrayBuffer ? (element + 3) / 4 * 4 : element;
  std::string data(static_cast<std::size_t>(stride) * static_cast<std::size_t>(values.rows()), '\0');
  auto* out = reinterpret_cast<unsigned char*>(data.data());
  for (Eigen::Index r = 0; r < values.rows(); ++r)
    for (int c = 0; c < components; ++c) gltf::encode(values(r, c), out + r * stride + c * size, component_type, normalized);
  const std::size_t view = add_view(j, data, target, stride != element ? stride : 0);
  Json accessor{{"bufferView", view}, {"componentType", component_type}, {"count", values.rows()},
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

void prune_accessors(Json& j) {
  if (!j.contains("accessors")) return;
  std::set<std::size_t> used;
  for_each_accessor_reference(j, [&](Json& ref) { used.insert(ref.get<std::size_t>()); });
  std::map<std::size_t, std::size_t> renumber;
  Json kept = Json::array();
  for (const std::size_t a : used)
    if (a < j["accessors"].size()) {
      renumber[a] = kept.size();
      kept.push_back(j["accessors"][a]);
    }
  for_each_accessor_reference(j, [&](Json& ref) { ref = renumber.at(ref.get<std::size_t>()); });
  j["accessors"] = kept;
}

void repack_views(Json& j, const std::vector<std::string>& in_buffers, GltfBuffer& buffer, const std::string& source) {
  if (!j.contains("bufferViews")) return;
  std::set<std::size_t> used;
  for_each_view_reference(j, [&](Json& ref) { used.insert(ref.get<std::size_t>()); });
  std::map<std::size_t, std::size_t> renumber;
  Json kept = Json::array();
  for (const std::size_t v : used) {
    if (v >= j["bufferViews"].size()) continue;
    Json view = j["bufferViews"][v];
    const std::size_t in = view.value("buffer", 0), offset = view.value("byteOffset", 0), length = view.value("byteLength", 0);
    if (in >= in_buffers.size() || offset + length > in_buffers[in].size())
      throw Error(source, "bufferView " + std::to_string(v) + " runs past its buffer");
    buffer.align(8);
    view["buffer"] = 0;
    view["byteOffset"] = buffer.bytes.size();
    buffer.bytes.append(in_buffers[in], offset, length);
    renumber[v] = kept.size();
    kept.push_back(view);
  }
  for_each_view_reference(j, [&](Json& ref) { ref = renumber.at(ref.get<std::size_t>()); });
  j["bufferViews"] = kept;
}

void write_buffer(Json& j, GltfBuffer& buffer, bool binary) {
  buffer.align(4);
  if (buffer.bytes.empty()) {
    j.erase("buffers");
    return;
  }
  Json out = j.contains("buffers") && !j["buffers"].empty() ? j["buffers"][0] : Json::object();
  out.erase("uri");
  out["byteLength"] = buffer.bytes.size();
  if (!binary) out["uri"] = "data:application/octet-stream;base64," + base64(buffer.bytes);
  j["buffers"] = Json::array({out});
}

namespace {

std::size_t padded_to_4(std::size_t bytes) { return (bytes + 3) / 4 * 4; }

}  // namespace

std::size_t glb_bytes(std::size_t json_bytes, std::size_t bin_bytes) {
  return 12 + 8 + padded_to_4(json_bytes) + (bin_bytes == 0 ? 0 : 8 + padded_to_4(bin_bytes));
}

std::string glb_container(const std::string& json, const std::string& bin) {
  if (glb_bytes(json.size(), bin.size()) > kMaxGlbBytes)
    throw GlbTooLarge("a .glb of " + std::to_string(glb_bytes(json.size(), bin.size())) +
                " bytes is over glTF's 4 GiB limit (its lengths are 32-bit)");
  std::string json_chunk = json;
  while (json_chunk.size() % 4) json_chunk.push_back(' ');
  std::string bin_chunk = bin;
  while (bin_chunk.size() % 4) bin_chunk.push_back('\0');
  auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const auto total = static_cast<uint32_t>(glb_bytes(json.size(), bin.size()));
  std::string out = "glTF" + u32(2) + u32(total) + u32(static_cast<uint32_t>(json_chunk.size())) + u32(0x4E4F534Au) + json_chunk;
  if (!bin_chunk.empty()) out += u32(static_cast<uint32_t>(bin_chunk.size())) + u32(0x004E4942u) + bin_chunk;
  return out;
}

void add_extension_used(Json& j, const std::string& name) {
  Json& used = j["extensionsUsed"];
  if (!used.is_array()) used = Json::array();
  if (std::find(used.begin(), used.end(), name) == used.end()) used.push_back(name);
}

void add_extension_required(Json& j, const std::string& name) {
  add_extension_used(j, name);
  Json& required = j["extensionsRequired"];
  if (!required.is_array()) required = Json::array();
  if (std::find(required.begin(), required.end(), name) == required.end()) required.push_back(name);
}

}  // namespace lm::scene
