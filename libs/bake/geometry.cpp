#include "bake/geometry.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "scene/scene_io.h"

namespace lm::bake {

namespace {

std::string mesh_label(const lm::scene::Mesh& mesh, std::size_t index) {
  return "mesh \"" + (mesh.name.empty() ? std::to_string(index) : mesh.name) + "\"";
}

void check_mesh(const lm::scene::Mesh& mesh, std::size_t index, bool receiver, const std::string& uv_set,
                const std::string& path) {
  if (!mesh.V.allFinite()) throw Error(path, mesh_label(mesh, index) + " has NaN or infinite positions");
  if (mesh.F.size() > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.V.rows())) {
    throw Error(path, mesh_label(mesh, index) + " has triangle indices out of range");
  }
  if (!receiver || mesh.F.rows() == 0) return;
  if (!mesh.has_lightmap_uvs()) {
    throw Error(path, mesh_label(mesh, index) + " has no lightmap UVs (" + uv_set + "); run unwrap first");
  }
  if (!mesh.UV1.allFinite() || mesh.UV1.minCoeff() < 0.0 || mesh.UV1.maxCoeff() > 1.0) {
    throw Error(path, mesh_label(mesh, index) + " has lightmap UVs (" + uv_set + ") outside [0, 1]");
  }
}

}  // namespace

Geometry flatten_scene(const lm::scene::Scene& scene, const std::string& path, lm::material::Textures textures) {
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const lm::scene::Mesh& mesh = scene.meshes[m];
    check_mesh(mesh, m, scene.is_receiver(mesh), lm::scene::lightmap_uv_name(scene), path);
  }
  Geometry g;
  static_cast<lm::trace::WorldTriangles&>(g) = lm::trace::world_triangles(scene);
  g.albedo = lm::material::SurfaceAlbedo(scene, textures);
  for (int t = 0; t < g.triangle_count(); ++t) {
    const lm::scene::Mesh& mesh = scene.meshes[std::size_t(g.mesh[std::size_t(t)])];
    const lm::scene::Material& material = scene.material_of(mesh);
    g.emission.push_back(material.is_emitter() ? material.emission : Vector3d::Zero());
    g.double_sided.push_back(material.double_sided);
    // Receivers on other pages of the atlas shade and occlude but get no texels here.
    g.receiver.push_back(scene.is_in_lightmap(mesh) && g.area[std::size_t(t)] > 0);
  }
  for (std::size_t v = 0; v < g.P.size(); ++v) {
    g.lower = v == 0 ? g.P[v] : g.lower.cwiseMin(g.P[v]);
    g.upper = v == 0 ? g.P[v] : g.upper.cwiseMax(g.P[v]);
  }
  return g;
}

}  // namespace lm::bake
