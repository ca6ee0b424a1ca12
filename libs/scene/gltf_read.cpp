// glTF 2.0 reading: tinygltf parses and validates the file and loads its
// buffers and images; the scene graph is walked here, applying every node
// transform, and the raw JSON is kept for lossless writing (gltf_write.cpp).
#include <tiny_gltf.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "scene/gltf_accessor.h"
#include "scene/gltf_document.h"

namespace lm::scene {
namespace {

// Images are kept as the file holds them and decoded only by the code that
// shades with them (lm::material), so reading a scene never decodes one.
// For images given by a URI (a data URI or a file) tinygltf hands over the
// bytes it loaded; an image in a bufferView is read by Reader::read_images,
// which checks the view against its buffer.
bool keep_encoded_image(tinygltf::Image* image, int, std::string*, std::string*, int, int, const unsigned char* bytes,
                        int size, void*) {
  if (image->bufferView < 0 && size > 0) image->image.assign(bytes, bytes + size);
  return true;
}

// tinygltf's own file access opens whatever a URI names: a FIFO blocks
// forever, /dev/zero never ends. Buffers and images are read from regular
// files only.
bool is_regular_file(const std::string& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error);
}

bool file_exists(const std::string& path, void*) {
  std::error_code error;
  return std::filesystem::exists(path, error);
}

std::string unexpanded_path(const std::string& path, void*) { return path; }

bool read_regular_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  // Checked before opening: opening a FIFO blocks until something writes to it.
  if (!is_regular_file(path)) {
    *err += "not a regular file: " + path + "\n";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (out->empty()) *err += "empty file " + path + "\n";
  return !out->empty();
}

tinygltf::FsCallbacks regular_files_only() {
  return tinygltf::FsCallbacks{file_exists, unexpanded_path, read_regular_file, tinygltf::WriteWholeFile, nullptr};
}

std::string first_line(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  return line.empty() ? "cannot parse" : line;
}

// Deeper node hierarchies are refused before the recursive walk runs out of stack.
constexpr int kMaxNodeDepth = 1024;

struct Reader {
  const std::string& path;
  const tinygltf::Model& model;
  Scene& scene;
  GltfDocument& doc;
  std::size_t file_bytes;  ///< of the glTF and its buffers: bounds what zero-filled accessors may claim

  [[noreturn]] void fail(const std::string& problem) const { throw Error(path, problem); }

  // The accessor's elements as rows of doubles (normalised integers decoded), sparse substitution applied.
  Eigen::MatrixXd accessor(int index, const std::string& what) const {
    if (index < 0 || index >= static_cast<int>(model.accessors.size()))
      fail(what + ": accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor& a = model.accessors[static_cast<size_t>(index)];
    const int components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
    const int size = gltf::component_size(a.componentType);
    if (components <= 0 || size == 0) fail(what + ": accessor " + std::to_string(index) + " has an unsupported type");
    // An accessor without data is zeros (glTF §3.6.2.3), but has no more elements than the files have bytes.
    if (a.bufferView < 0 && a.count > file_bytes) fail(what + ": accessor " + std::to_string(index) + " is too large");
    const unsigned char* data = nullptr;
    int stride = 0;
    if (a.bufferView >= 0) {
      if (a.bufferView >= static_cast<int>(model.bufferViews.size()))
        fail(what + ": bufferView " + std::to_string(a.bufferView) + " does not exist");
      stride = a.ByteStride(model.bufferViews[static_cast<size_t>(a.bufferView)]);
      data = view_data(a.bufferView, a.byteOffset, stride, a.count, static_cast<size_t>(components * size), what);
    }
    const auto count = static_cast<Eigen::Index>(a.count);
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(count, components);
    if (data) {
      for (Eigen::Index i = 0; i < count; ++i)
        for (int c = 0; c < components; ++c)
          out(i, c) = gltf::decode(data + i * stride + c * size, a.componentType, a.normalized);
    }
    if (a.sparse.isSparse) apply_sparse(a, components, size, out, what);
    return out;
  }

  const unsigned char* view_data(int view_index, size_t offset, int stride, size_t count, size_t element,
                                 const std::string& what) const {
    if (view_index >= static_cast<int>(model.bufferViews.size()) || stride <= 0)
      fail(what + ": bufferView " + std::to_string(view_index) + " does not exist");
    const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(view_index)];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size()))
      fail(what + ": bufferView " + std::to_string(view_index) + " names no buffer");
    const auto& buffer = model.buffers[static_cast<size_t>(view.buffer)].data;
    if (count > view.byteLength) fail(what + ": data runs past the end of its buffer (truncated file?)");
    const size_t end = count == 0 ? offset : offset + static_cast<size_t>(stride) * (count - 1) + element;
    if (end > view.byteLength || view.byteOffset + view.byteLength > buffer.size())
      fail(what + ": data runs past the end of its buffer (truncated file?)");
    return buffer.data() + view.byteOffset + offset;
  }

  void apply_sparse(const tinygltf::Accessor& a, int components, int size, Eigen::MatrixXd& out,
                    const std::string& what) const {
    const auto n = static_cast<size_t>(a.sparse.count);
    const int index_type = a.sparse.indices.componentType;
    const int index_size = gltf::component_size(index_type);
    const unsigned char* indices = view_data(a.sparse.indices.bufferView, static_cast<size_t>(a.sparse.indices.byteOffset),
                                             index_size, n, static_cast<size_t>(index_size), what);
    const unsigned char* values = view_data(a.sparse.values.bufferView, static_cast<size_t>(a.sparse.values.byteOffset),
                                            components * size, n, static_cast<size_t>(components * size), what);
    for (size_t k = 0; k < n; ++k) {
      const auto row = static_cast<Eigen::Index>(gltf::decode(indices + k * static_cast<size_t>(index_size), index_type, false));
      if (row < 0 || row >= out.rows()) fail(what + ": sparse index out of range");
      for (int c = 0; c < components; ++c)
        out(row, c) = gltf::decode(values + (k * static_cast<size_t>(components) + static_cast<size_t>(c)) * static_cast<size_t>(size),
                                   a.componentType, a.normalized);
    }
  }

  Eigen::Affine3d local_transform(const tinygltf::Node& node) const {
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    if (node.matrix.size() == 16) {
      Eigen::Matrix4d m;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m(r, c) = node.matrix[static_cast<size_t>(4 * c + r)];  // column-major
      t.matrix() = m;
      return t;
    }
    if (node.translation.size() == 3) t.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
    if (node.rotation.size() == 4)
      t.rotate(Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]).normalized());
    if (node.scale.size() == 3) t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
    return t;
  }

  // The bytes of bufferView `view_index`, or nothing when the view lies outside its buffer.
  std::optional<std::string> view_bytes(int view_index) const {
    if (view_index < 0 || view_index >= static_cast<int>(model.bufferViews.size())) return std::nullopt;
    const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(view_index)];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size())) return std::nullopt;
    const auto& buffer = model.buffers[static_cast<size_t>(view.buffer)].data;
    if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset) return std::nullopt;
    return std::string(reinterpret_cast<const char*>(buffer.data() + view.byteOffset), view.byteLength);
  }

  // A texture that cannot be loaded must not stop the scene from loading:
  // its bytes stay empty, and a warning says why.
  void read_images() {
    for (size_t i = 0; i < model.images.size(); ++i) {
      const tinygltf::Image& image = model.images[i];
      const std::string label = "image " + std::to_string(i);
      const bool is_file = image.bufferView < 0 && !image.uri.empty() && image.uri.rfind("data:", 0) != 0;
      EncodedImage out;
      out.name = is_file ? (std::filesystem::path(doc.base_dir) / image.uri).lexically_normal().generic_string()
                         : path + ": " + label;
      if (image.bufferView >= 0) {
        if (const auto bytes = view_bytes(image.bufferView)) out.bytes = *bytes;
        else scene.warnings.push_back(label + ": bufferView " + std::to_string(image.bufferView) + " lies outside its buffer");
      } else {
        out.bytes.assign(image.image.begin(), image.image.end());
        if (out.bytes.empty()) scene.warnings.push_back(label + ": cannot read \"" + image.uri + "\"");
      }
      scene.images.push_back(std::move(out));
    }
  }

  static Wrap wrap_mode(int gl_wrap) {
    if (gl_wrap == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return Wrap::ClampToEdge;
    if (gl_wrap == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return Wrap::MirroredRepeat;
    return Wrap::Repeat;
  }

  // KHR_texture_transform: T · R · S, the composition the extension defines;
  // nothing when its offset or scale is not a pair.
  static std::optional<Eigen::Matrix<double, 2, 3>> texture_transform(const Json& ext) {
    const Json offset = ext.value("offset", Json::array({0.0, 0.0}));
    const Json scale = ext.value("scale", Json::array({1.0, 1.0}));
    if (!offset.is_array() || offset.size() != 2 || !scale.is_array() || scale.size() != 2) return std::nullopt;
    const double rotation = ext.value("rotation", 0.0);
    const double c = std::cos(rotation), s = std::sin(rotation);
    const double sx = scale[0].get<double>(), sy = scale[1].get<double>();
    Eigen::Matrix<double, 2, 3> m;
    m << c * sx, s * sy, offset[0].get<double>(), -s * sx, c * sy, offset[1].get<double>();
    return m;
  }

  // The base colour texture of material `i`, or none (with a warning) when its references do not hold.
  TextureBinding base_color_texture(size_t i) {
    TextureBinding binding;
    const tinygltf::TextureInfo& info = model.materials[i].pbrMetallicRoughness.baseColorTexture;
    if (info.index < 0) return binding;
    const std::string label = "material " + std::to_string(i) + ": baseColorTexture";
    if (info.index >= static_cast<int>(model.textures.size())) {
      scene.warnings.push_back(label + ": texture " + std::to_string(info.index) + " does not exist, ignored");
      return binding;
    }
    const tinygltf::Texture& texture = model.textures[static_cast<size_t>(info.index)];
    if (texture.source < 0 || texture.source >= static_cast<int>(model.images.size())) {
      scene.warnings.push_back(label + ": texture " + std::to_string(info.index) + " has no PNG or JPEG image, ignored");
      return binding;
    }
    binding.image = texture.source;
    binding.texcoord = info.texCoord;
    if (texture.sampler >= 0 && texture.sampler < static_cast<int>(model.samplers.size())) {
      const tinygltf::Sampler& sampler = model.samplers[static_cast<size_t>(texture.sampler)];
      binding.wrap_u = wrap_mode(sampler.wrapS);
      binding.wrap_v = wrap_mode(sampler.wrapT);
    }
    const Json& materials = doc.json.at("materials");
    const Json ext = materials.at(i).value("pbrMetallicRoughness", Json::object()).value("baseColorTexture", Json::object())
                         .value("extensions", Json::object()).value("KHR_texture_transform", Json());
    if (ext.is_object()) {
      if (const auto transform = texture_transform(ext)) binding.transform = *transform;
      else scene.warnings.push_back(label + ": KHR_texture_transform's offset or scale is not a pair, ignored");
      binding.texcoord = ext.value("texCoord", binding.texcoord);
    }
    return binding;
  }

  void read_materials() {
    const Json& materials = doc.json.value("materials", Json::array());
    for (size_t i = 0; i < model.materials.size(); ++i) {
      const tinygltf::Material& m = model.materials[i];
      Material out;
      out.name = m.name;
      const auto& base = m.pbrMetallicRoughness.baseColorFactor;
      if (base.size() >= 3) out.albedo = Eigen::Vector3d(base[0], base[1], base[2]);
      out.base_color_texture = base_color_texture(i);
      double strength = 1.0;
      if (i < materials.size()) {
        const Json& ext = materials[i].value("extensions", Json::object());
        if (ext.contains("KHR_materials_emissive_strength"))
          strength = ext["KHR_materials_emissive_strength"].value("emissiveStrength", 1.0);
      }
      if (m.emissiveFactor.size() == 3)
        out.emission = strength * Eigen::Vector3d(m.emissiveFactor[0], m.emissiveFactor[1], m.emissiveFactor[2]);
      out.double_sided = m.doubleSided;
      scene.materials.push_back(out);
    }
  }

  std::string mesh_label(const tinygltf::Mesh& mesh, const tinygltf::Node& node, int index) const {
    if (!mesh.name.empty()) return mesh.name;
    if (!node.name.empty()) return node.name;
    return "mesh " + std::to_string(index);
  }

  // The primitive's extras.lightmap_page (written by unwrap when the atlas has several pages), else 0.
  int lightmap_page(int mesh_index, int primitive_index, const std::string& label) const {
    const Json& primitive = doc.json["meshes"][static_cast<size_t>(mesh_index)]["primitives"][static_cast<size_t>(primitive_index)];
    const Json extras = primitive.value("extras", Json::object());
    if (!extras.is_object() || !extras.contains("lightmap_page")) return 0;
    const Json& page = extras["lightmap_page"];
    if (!page.is_number_integer() || page.get<long long>() < 0 || page.get<long long>() > kMaxLightmapPages)
      fail(label + " primitive " + std::to_string(primitive_index) + ": extras.lightmap_page " + page.dump() +
           " is not a page number");
    return page.get<int>();
  }

  void read_primitive(int node_index, int mesh_index, int primitive_index, const Eigen::Affine3d& to_world) {
    const tinygltf::Node& node = model.nodes[static_cast<size_t>(node_index)];
    const tinygltf::Mesh& gmesh = model.meshes[static_cast<size_t>(mesh_index)];
    const tinygltf::Primitive& p = gmesh.primitives[static_cast<size_t>(primitive_index)];
    const std::string label = "mesh \"" + mesh_label(gmesh, node, mesh_index) + "\"";
    const int mode = p.mode < 0 ? gltf::kTriangles : p.mode;
    if (mode != gltf::kTriangles) {
      scene.warnings.push_back(label + " primitive " + std::to_string(primitive_index) + ": mode " + std::to_string(mode) +
                               " is not TRIANGLES, skipped");
      return;
    }
    if (!p.attributes.count("POSITION")) {
      scene.warnings.push_back(label + " primitive " + std::to_string(primitive_index) + ": no POSITION, skipped");
      return;
    }
    Mesh mesh;
    mesh.name = mesh_label(gmesh, node, mesh_index);
    mesh.to_world = to_world;
    mesh.material = p.material;
    mesh.gltf_node = node_index;
    mesh.gltf_mesh = mesh_index;
    mesh.gltf_primitive = primitive_index;
    mesh.lightmap_page = lightmap_page(mesh_index, primitive_index, label);
    for (const auto& attribute : p.attributes) {
      // A named copy: C++17 lambdas cannot capture structured bindings.
      const std::string& name = attribute.first;
      Eigen::MatrixXd values = accessor(attribute.second, label + " " + name);
      auto check_shape = [&](int columns) {
        if (values.cols() != columns) fail(label + ": " + name + " has " + std::to_string(values.cols()) + " components");
      };
      if (name == "POSITION") {
        check_shape(3);
        mesh.V = values;
      } else if (name == "NORMAL") {
        check_shape(3);
        mesh.N = values;
      } else if (name == "TEXCOORD_0") {
        check_shape(2);
        mesh.UV0 = values;
      } else if (name == "TEXCOORD_1") {
        check_shape(2);
        mesh.UV1 = values;
      } else {
        mesh.other_attributes[name] = std::move(values);
      }
    }
    const Eigen::Index n = mesh.V.rows();
    auto check_rows = [&](Eigen::Index rows, const std::string& name) {
      if (rows != 0 && rows != n)
        fail(label + ": " + name + " has " + std::to_string(rows) + " values for " + std::to_string(n) + " vertices");
    };
    check_rows(mesh.N.rows(), "NORMAL");
    check_rows(mesh.UV0.rows(), "TEXCOORD_0");
    check_rows(mesh.UV1.rows(), "TEXCOORD_1");
    for (const auto& [name, values] : mesh.other_attributes) check_rows(values.rows(), name);
    check_positions(mesh.V, label);
    read_indices(p, n, label, mesh);
    doc.read_primitives.insert({node_index, mesh_index, primitive_index});
    scene.meshes.push_back(std::move(mesh));
  }

  void check_positions(const MatrixX3d& V, const std::string& label) const {
    Eigen::Index nan = 0, infinite = 0;
    for (Eigen::Index v = 0; v < V.rows(); ++v) {
      if (V.row(v).array().isNaN().any()) ++nan;
      else if (!V.row(v).array().isFinite().all()) ++infinite;
    }
    if (nan > 0) fail(label + ": " + std::to_string(nan) + " vertices have NaN positions");
    if (infinite > 0) fail(label + ": " + std::to_string(infinite) + " vertices have infinite positions");
  }

  void read_indices(const tinygltf::Primitive& p, Eigen::Index n, const std::string& label, Mesh& mesh) const {
    Eigen::VectorXd indices;
    if (p.indices >= 0) {
      const Eigen::MatrixXd values = accessor(p.indices, label + " indices");
      if (values.cols() != 1) fail(label + ": indices are not scalars");
      indices = values.col(0);
    } else {
      indices = Eigen::VectorXd::LinSpaced(n, 0, static_cast<double>(n - 1));
    }
    if (indices.size() % 3 != 0)
      fail(label + ": " + std::to_string(indices.size()) + " indices do not make whole triangles");
    Eigen::Index bad = 0;
    double first_bad = 0;
    for (Eigen::Index i = 0; i < indices.size(); ++i)
      if (indices[i] >= static_cast<double>(n)) {
        if (bad++ == 0) first_bad = indices[i];
      }
    if (bad > 0)
      fail(label + ": " + std::to_string(bad) + " indices out of range (index " + std::to_string(static_cast<long long>(first_bad)) +
           ", " + std::to_string(n) + " vertices)");
    mesh.F.resize(indices.size() / 3, 3);
    for (Eigen::Index i = 0; i < indices.size(); ++i) mesh.F(i / 3, i % 3) = static_cast<int>(indices[i]);
  }

  void read_light(int node_index, const Eigen::Affine3d& to_world) {
    const Json& node = doc.json.at("nodes").at(static_cast<size_t>(node_index));
    if (!node.contains("extensions") || !node["extensions"].contains("KHR_lights_punctual")) return;
    const int index = node["extensions"]["KHR_lights_punctual"].value("light", -1);
    const Json lights = doc.json.value("extensions", Json::object())
                            .value("KHR_lights_punctual", Json::object())
                            .value("lights", Json::array());
    if (index < 0 || index >= static_cast<int>(lights.size()))
      fail("node " + std::to_string(node_index) + ": KHR_lights_punctual light " + std::to_string(index) + " does not exist");
    const Json& l = lights[static_cast<size_t>(index)];
    PunctualLight light;
    light.name = l.value("name", "");
    const std::string type = l.value("type", "");
    if (type == "point") light.type = LightType::Point;
    else if (type == "spot") light.type = LightType::Spot;
    else if (type == "directional") light.type = LightType::Directional;
    else fail("light " + std::to_string(index) + ": unknown type \"" + type + "\"");
    if (l.contains("color") && l["color"].size() == 3)
      light.color = Eigen::Vector3d(l["color"][0].get<double>(), l["color"][1].get<double>(), l["color"][2].get<double>());
    light.intensity = l.value("intensity", 1.0);
    light.range = l.value("range", 0.0);
    if (l.contains("spot")) {
      light.inner_cone_angle = l["spot"].value("innerConeAngle", 0.0);
      light.outer_cone_angle = l["spot"].value("outerConeAngle", 0.7853981633974483);
    }
    light.position = to_world.translation();
    light.direction = (to_world.linear() * Eigen::Vector3d(0, 0, -1)).normalized();
    scene.lights.push_back(light);
  }

  // A perspective camera looks down its node's −Z with +Y up, as glTF 2.0 defines cameras.
  void read_camera(const tinygltf::Node& node, const Eigen::Affine3d& to_world) {
    if (node.camera < 0) return;
    if (node.camera >= static_cast<int>(model.cameras.size()))
      fail("node \"" + node.name + "\": camera " + std::to_string(node.camera) + " does not exist");
    const tinygltf::Camera& c = model.cameras[static_cast<size_t>(node.camera)];
    if (c.type != "perspective") {
      scene.warnings.push_back("camera " + std::to_string(node.camera) + " is " + c.type + ": only perspective cameras are read");
      return;
    }
    const Eigen::Vector3d forward = to_world.linear() * Eigen::Vector3d(0, 0, -1);
    const Eigen::Vector3d up = to_world.linear() * Eigen::Vector3d(0, 1, 0);
    const Eigen::Vector3d upright = up - up.dot(forward.normalized()) * forward.normalized();
    if (!(forward.norm() > 0) || !(upright.norm() > 1e-9 * up.norm()) || !(c.perspective.yfov > 0 && c.perspective.yfov < M_PI)) {
      scene.warnings.push_back("camera " + std::to_string(node.camera) + ": degenerate transform or field of view, skipped");
      return;
    }
    Camera camera;
    camera.name = c.name.empty() ? node.name : c.name;
    camera.position = to_world.translation();
    camera.forward = forward.normalized();
    camera.up = upright.normalized();
    camera.yfov = c.perspective.yfov;
    camera.aspect_ratio = c.perspective.aspectRatio > 0 ? c.perspective.aspectRatio : 0.0;
    scene.cameras.push_back(camera);
  }

  void visit(int node_index, const Eigen::Affine3d& parent, int depth) {
    if (node_index < 0 || node_index >= static_cast<int>(model.nodes.size()))
      fail("node " + std::to_string(node_index) + " does not exist");
    if (depth > static_cast<int>(model.nodes.size())) fail("the node hierarchy has a cycle");
    if (depth > kMaxNodeDepth) fail("the node hierarchy is deeper than " + std::to_string(kMaxNodeDepth) + " levels");
    const tinygltf::Node& node = model.nodes[static_cast<size_t>(node_index)];
    const Eigen::Affine3d to_world = parent * local_transform(node);
    doc.read_nodes.insert(node_index);
    if (node.mesh >= 0) {
      if (node.mesh >= static_cast<int>(model.meshes.size())) fail("node " + std::to_string(node_index) + ": mesh does not exist");
      const auto& primitives = model.meshes[static_cast<size_t>(node.mesh)].primitives;
      for (size_t p = 0; p < primitives.size(); ++p) read_primitive(node_index, node.mesh, static_cast<int>(p), to_world);
    }
    read_light(node_index, to_world);
    read_camera(node, to_world);
    for (const int child : node.children) visit(child, to_world, depth + 1);
  }

  std::vector<int> root_nodes() const {
    if (!model.scenes.empty()) {
      const int s = model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size()) ? model.defaultScene : 0;
      return model.scenes[static_cast<size_t>(s)].nodes;
    }
    // No scene: every node that is nobody's child is a root.
    std::vector<bool> is_child(model.nodes.size(), false);
    for (const auto& node : model.nodes)
      for (const int c : node.children)
        if (c >= 0 && c < static_cast<int>(is_child.size())) is_child[static_cast<size_t>(c)] = true;
    std::vector<int> roots;
    for (size_t n = 0; n < is_child.size(); ++n)
      if (!is_child[n]) roots.push_back(static_cast<int>(n));
    return roots;
  }

  void read_atlas() {
    const Json lightmap = doc.json.value("asset", Json::object()).value("extras", Json::object()).value("lightmap", Json::object());
    if (!lightmap.is_object()) return;
    scene.atlas.resolution = lightmap.value("resolution", 0);
    scene.atlas.padding = lightmap.value("padding", 0);
    scene.atlas.texels_per_unit = lightmap.value("texels_per_unit", 0.0);
    scene.atlas.lightmap = lightmap.value("image", std::string());
    scene.atlas.preview = lightmap.value("preview", std::string());
    const Json pages = lightmap.value("pages", Json(1));
    if (!pages.is_number_integer() || pages.get<long long>() < 1 || pages.get<long long>() > kMaxLightmapPages)
      fail("asset.extras.lightmap.pages " + pages.dump() + " is not a page count");
    scene.atlas.pages = pages.get<int>();
  }

  void check_pages() const {
    for (const Mesh& mesh : scene.meshes)
      if (mesh.lightmap_page >= scene.atlas.pages)
        fail(mesh.name + " is on lightmap page " + std::to_string(mesh.lightmap_page) + " but the atlas has " +
             std::to_string(scene.atlas.pages) + (scene.atlas.pages == 1 ? " page" : " pages"));
  }
};

bool is_glb(const std::string& bytes) { return bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0; }

// The JSON chunk of a .glb (glTF 2.0 §4.4), for keeping the document as written.
std::string glb_json_chunk(const std::string& path, const std::string& bytes) {
  if (bytes.size() < 20) throw Error(path, "truncated .glb header");
  uint32_t length = 0, chunk_type = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  std::memcpy(&chunk_type, bytes.data() + 16, 4);
  if (chunk_type != 0x4E4F534Au || 20 + static_cast<size_t>(length) > bytes.size())
    throw Error(path, "malformed .glb: bad JSON chunk");
  return bytes.substr(20, length);
}

}  // namespace

Scene read_gltf(const std::string& path, const std::string& bytes) {
  const bool binary = is_glb(bytes);
  auto doc = std::make_shared<GltfDocument>();
  doc->base_dir = path == "-" ? std::string(".") : std::filesystem::path(path).parent_path().string();
  if (doc->base_dir.empty()) doc->base_dir = ".";
  try {
    doc->json = Json::parse(binary ? glb_json_chunk(path, bytes) : bytes);
    if (!doc->json.is_object()) throw Error(path, "malformed glTF: the top level is not a JSON object");
    // Compressed geometry would read as zeros (tinygltf leaves such accessors without data).
    for (const Json& required : doc->json.value("extensionsRequired", Json::array()))
      if (required == "KHR_draco_mesh_compression" || required == "EXT_meshopt_compression" ||
          required == "KHR_meshopt_compression")
        throw Error(path, "unsupported required extension " + required.get<std::string>() + " (decompress the file first)");
  } catch (const nlohmann::json::exception& e) {
    throw Error(path, std::string("malformed glTF JSON: ") + e.what());
  }

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_encoded_image, nullptr);
  loader.SetFsCallbacks(regular_files_only());
  std::string err, warn;
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                                       static_cast<unsigned>(bytes.size()), doc->base_dir)
                         : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()),
                                                      doc->base_dir);
  if (!ok) throw Error(path, "malformed glTF: " + first_line(err));

  Scene scene;
  scene.source_path = path;
  std::size_t file_bytes = bytes.size();
  for (const auto& buffer : model.buffers) file_bytes += buffer.data.size();
  Reader reader{path, model, scene, *doc, file_bytes};
  try {
    reader.read_images();
    reader.read_materials();
    for (const int root : reader.root_nodes()) reader.visit(root, Eigen::Affine3d::Identity(), 0);
    reader.read_atlas();
    reader.check_pages();
  } catch (const nlohmann::json::exception& e) {
    // A property of the wrong JSON type (say, a light's intensity given as a string).
    throw Error(path, std::string("malformed glTF: ") + e.what());
  }

  Eigen::Index triangles = 0;
  for (const Mesh& mesh : scene.meshes) triangles += mesh.triangle_count();
  if (triangles == 0) throw Error(path, "empty scene: no triangles");

  doc->read_materials = scene.materials;
  doc->read_light_count = scene.lights.size();
  for (auto& buffer : model.buffers) doc->buffers.emplace_back(buffer.data.begin(), buffer.data.end());
  scene.gltf = doc;
  return scene;
}

}  // namespace lm::scene
