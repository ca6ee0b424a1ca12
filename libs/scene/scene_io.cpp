#include "scene/scene_io.h"

#include <filesystem>

#include "core/atomic_write.h"
#include "core/error.h"
#include "scene/gltf_buffer.h"
#include "scene/gltf_document.h"
#include "scene/mesh_io.h"

namespace lm::scene {
namespace {

enum class Format { Gltf, Glb, OpenMesh };

std::string lowercase_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool is_openmesh_extension(const std::string& ext) {
  return ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".stl" || ext == ".om";
}

Format format_of(const std::string& path) {
  if (path == "-") return Format::Glb;
  const std::string ext = lowercase_extension(path);
  if (ext == ".gltf") return Format::Gltf;
  if (ext == ".glb") return Format::Glb;
  if (is_openmesh_extension(ext)) return Format::OpenMesh;
  throw Error(path, "unknown scene format \"" + ext + "\" (expected .gltf, .glb, .obj, .ply, .off, .stl or .om)");
}

}  // namespace

bool has_single_uv_set(const Scene& scene) {
  return scene.source_path != "-" && is_openmesh_extension(lowercase_extension(scene.source_path));
}

std::string lightmap_uv_name(const Scene& scene) {
  return has_single_uv_set(scene) ? "texture coordinates" : "TEXCOORD_1";
}

Scene read_scene(const std::string& path) {
  if (format_of(path) == Format::OpenMesh) return read_openmesh_file(path);
  return read_gltf(path, read_file_bytes(path));
}

void write_scene(const std::string& path, const Scene& scene) {
  const Format format = format_of(path);
  if (format == Format::OpenMesh) {
    write_atomically(path, [&](const std::string& temporary) { write_openmesh_file(temporary, scene, path); });
    return;
  }
  const std::filesystem::path target = path == "-" ? std::filesystem::current_path() : std::filesystem::path(path);
  std::string out_dir = path == "-" ? target.string() : target.parent_path().string();
  if (out_dir.empty()) out_dir = ".";
  std::string bytes;
  try {
    bytes = gltf_bytes(scene, format == Format::Glb, out_dir);
  } catch (const GlbTooLarge& e) {
    throw Error(path, e.what());
  }
  write_file_bytes(path, bytes);
}

}  // namespace lm::scene
