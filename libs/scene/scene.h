// The in-memory scene every tool works on (docs/conventions.md "Scenes and
// meshes"): meshes with their lightmap UVs, materials, punctual lights, and
// the atlas settings recorded by `unwrap`. Read from glTF 2.0 (.gltf/.glb)
// or, through OpenMesh, OBJ/PLY/OFF/STL (OM written only); written back losslessly for
// everything a tool did not change (scene_io.h).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lm::scene {

using MatrixX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using MatrixX2d = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
using MatrixX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// How a texture coordinate outside [0, 1] wraps (a glTF sampler's wrapS, wrapT).
enum class Wrap { Repeat, ClampToEdge, MirroredRepeat };

/// A material's use of a texture: which image, through which UV set, wrap
/// mode and KHR_texture_transform. The image itself is decoded only by the
/// code that shades with it (lm::material).
struct TextureBinding {
  int image = -1;    ///< index into Scene::images; -1 = no texture
  int texcoord = 0;  ///< the TEXCOORD_n set it is looked up with
  Wrap wrap_u = Wrap::Repeat, wrap_v = Wrap::Repeat;
  /// KHR_texture_transform (offset · rotation · scale, as the extension
  /// composes them): the UV looked up is transform · (u, v, 1).
  Eigen::Matrix<double, 2, 3> transform = Eigen::Matrix<double, 2, 3>::Identity();
  bool is_set() const { return image >= 0; }
};

/// A material's light terms, glTF's metallic-roughness model read as a Lambertian surface.
struct Material {
  std::string name;
  Eigen::Vector3d albedo{1, 1, 1};    ///< baseColorFactor (RGB, linear); the texture and COLOR_0 multiply it
  Eigen::Vector3d emission{0, 0, 0};  ///< emissiveFactor × emissiveStrength, nits (cd/m²)
  /// Rendered from both sides; for light (docs/conventions.md): its back is a
  /// surface too, bouncing and emitting as its front does, lightmapped on the front only.
  bool double_sided = false;
  TextureBinding base_color_texture;  ///< the baseColorTexture, if any
  /// glTF writing: a material appended as a copy of read material `copy_of`,
  /// its JSON (textures, extensions, extras) kept and the fields above
  /// written over it as for a changed material; -1 = written from the fields.
  int copy_of = -1;
  bool is_emitter() const { return emission.maxCoeff() > 0.0; }
};

/// An image a material references, as the file holds it (PNG or JPEG bytes).
struct EncodedImage {
  /// Names it in messages: the image file's path for an external image,
  /// else "<scene file>: image <index>".
  std::string name;
  std::string bytes;  ///< empty when it could not be loaded (Scene::warnings says why)
};

/// A glTF perspective camera, placed in world space by its node.
struct Camera {
  std::string name;
  Eigen::Vector3d position{0, 0, 0};   ///< world, metres
  Eigen::Vector3d forward{0, 0, -1};   ///< unit view direction: the node's −Z
  Eigen::Vector3d up{0, 1, 0};         ///< unit, perpendicular to forward: the node's +Y
  double yfov = 0.7853981633974483;    ///< vertical field of view, radians
  double aspect_ratio = 0.0;           ///< width / height; 0 = not given
};

enum class LightType { Point, Spot, Directional };

/// A KHR_lights_punctual light placed in world space.
struct PunctualLight {
  std::string name;
  LightType type = LightType::Point;
  Eigen::Vector3d color{1, 1, 1};
  double intensity = 1.0;  ///< candela (point, spot) or lux (directional)
  Eigen::Vector3d position{0, 0, 0};    ///< world, metres (point, spot)
  Eigen::Vector3d direction{0, 0, -1};  ///< world, unit: the way the light travels (spot, directional)
  double range = 0.0;                   ///< metres; 0 = infinite
  double inner_cone_angle = 0.0;        ///< radians (spot)
  double outer_cone_angle = 0.7853981633974483;  ///< radians (spot)
};

/// One glTF primitive as placed by one node (or one OpenMesh file). Vertex
/// attributes are in the primitive's own (local) space, exactly as read, so
/// that writing back is lossless; `to_world` places them.
struct Mesh {
  std::string name;
  MatrixX3d V;    ///< #V×3 positions, metres, local space
  MatrixX3d N;    ///< #V×3 unit normals, local space, or empty
  MatrixX2d UV0;  ///< #V×2 TEXCOORD_0 (material UVs, never changed), or empty
  MatrixX2d UV1;  ///< #V×2 TEXCOORD_1 (lightmap UVs, glTF convention), or empty
  /// Other per-vertex attributes (TANGENT, COLOR_0, ...), #V rows each,
  /// carried through vertex splits and refinement.
  std::map<std::string, Eigen::MatrixXd> other_attributes;
  MatrixX3i F;  ///< #F×3 vertex indices, counter-clockwise = front
  int material = -1;  ///< index into Scene::materials, -1 = default white
  /// The lightmap page its TEXCOORD_1 lays it out on (glTF: the primitive's
  /// extras.lightmap_page); 0 when the atlas has one page.
  int lightmap_page = 0;
  Eigen::Affine3d to_world = Eigen::Affine3d::Identity();

  // Where the primitive came from, for writing it back (-1 when not glTF).
  int gltf_node = -1;
  int gltf_mesh = -1;
  int gltf_primitive = -1;

  Eigen::Index vertex_count() const { return V.rows(); }
  Eigen::Index triangle_count() const { return F.rows(); }
  bool has_lightmap_uvs() const { return UV1.rows() == V.rows() && V.rows() > 0; }
};

/// The most lightmap pages an atlas may have (a bound on what files may claim).
constexpr int kMaxLightmapPages = 4096;

/// Atlas settings recorded by `unwrap` (glTF: asset.extras.lightmap).
struct AtlasInfo {
  int resolution = 0;          ///< texels per side of the square atlas; 0 = unknown
  int padding = 0;             ///< gutter texels between charts
  double texels_per_unit = 0;  ///< texels per metre at the standard layout
  /// Lightmap pages, each resolution² texels: unwrap opens another when the
  /// charts at texels_per_unit do not fit one (docs/unwrap.md "Pages").
  int pages = 1;
  std::string lightmap;        ///< URI of the baked lightmap (EXR) relative to the glTF; empty = none
  std::string preview;         ///< URI of its 8-bit preview (PNG); empty = none
};

/// An image a glTF file references: a file beside a .gltf (`uri`), or
/// `bytes` in the BIN chunk of a .glb.
struct ImageFile {
  std::string uri;    ///< relative to the glTF file
  std::string bytes;  ///< the encoded PNG
};

/// The warp map of a warp layout (docs/conventions.md "Warp files"): the mesh
/// keeps its TEXCOORD_1 and a shader looks the lightmap up at warp(uv1).
struct WarpMap {
  ImageFile png;    ///< 16-bit PNG of the nodes: R = u, G = v (UNORM16), B = 0
  std::string exr;  ///< URI of the float EXR (channels u, v), relative to the glTF file
  int width = 0;    ///< nodes per row, Wc + 1
  int height = 0;   ///< node rows, Hc + 1
};

/// One page of the finished lightmap as engines load it (docs/compose.md
/// "What engines read"): referenced from every material of a receiver on
/// that page through MOZ_lightmap and FB_materials_lightmap, on TEXCOORD_1.
struct EngineLightmap {
  ImageFile png;           ///< 8-bit PNG, sRGB-encoded E / intensity
  double intensity = 1.0;  ///< irradiance E (lux) at a PNG value of 1
  std::optional<WarpMap> warp;  ///< set for a warp layout (ADLM_lightmap_warp, required)
  std::string image;       ///< URI of the page's float EXR, relative to the glTF (asset.extras.lightmap)
  std::string preview;     ///< URI of its 8-bit preview PNG; empty = none
};

struct GltfDocument;  // the original glTF, kept for lossless writing (scene_io.cpp)

struct Scene {
  std::string source_path;
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<PunctualLight> lights;
  std::vector<EncodedImage> images;  ///< glTF images, by index
  std::vector<Camera> cameras;       ///< perspective camera nodes, in scene order (depth first)
  AtlasInfo atlas;
  /// The lightmap page the tools work on (their --page, select_page()): only
  /// its meshes are in the lightmap; the others still occlude and reflect.
  int page = 0;
  /// One per page, in page order, written by compose --scene-out; empty =
  /// none. Never read back (the glTF keeps it as JSON).
  std::vector<EngineLightmap> engine_lightmaps;
  std::shared_ptr<const GltfDocument> gltf;  ///< null for non-glTF sources
  /// What the reader skipped, one line each (e.g. a primitive that is not
  /// TRIANGLES); tools print them as warnings.
  std::vector<std::string> warnings;

  /// The material of a mesh (a default white one for material -1).
  const Material& material_of(const Mesh& mesh) const;
  /// Receivers get lightmap texels; emitters are lights, not receivers.
  bool is_receiver(const Mesh& mesh) const { return !material_of(mesh).is_emitter(); }
  /// A receiver with lightmap UVs, on any page: what the atlas lays out (an
  /// emitter's TEXCOORD_1, if the file has one, is no part of it).
  bool is_lightmapped(const Mesh& mesh) const { return is_receiver(mesh) && mesh.has_lightmap_uvs(); }
  /// A receiver with lightmap UVs on the page worked on: what that page's atlas lays out.
  bool is_in_lightmap(const Mesh& mesh) const { return is_lightmapped(mesh) && mesh.lightmap_page == page; }
};

/// Makes `page` the page `scene`'s tools work on. Throws lm::Error naming
/// `path` when the atlas has no such page.
void select_page(Scene& scene, int page, const std::string& path);

/// Bytes a vertex of `mesh` takes as glTF stores it: every attribute it
/// carries as float32 (POSITION and NORMAL 12, TEXCOORD_n 8, the others
/// 4 a component).
std::size_t vertex_stride_bytes(const Mesh& mesh);

/// COLOR_0 of a mesh (#V × 3 or 4, linear RGB(A)), or null when it has none
/// of that shape; glTF multiplies the base colour by it.
const Eigen::MatrixXd* vertex_colors(const Mesh& mesh);
/// World-space positions of a mesh (#V×3, metres).
MatrixX3d world_positions(const Mesh& mesh);
/// World-space unit normals of a mesh (#V×3); from the faces when the mesh has none
/// (area-weighted, front side as world_faces() winds it).
MatrixX3d world_normals(const Mesh& mesh);
/// True when to_world mirrors (negative determinant): glTF then swaps the front face.
bool is_mirrored(const Mesh& mesh);
/// The faces wound counter-clockwise in world space: F, with two corners swapped
/// when to_world mirrors (glTF 2.0 §3.7.4: a negative determinant reverses the winding).
MatrixX3i world_faces(const Mesh& mesh);

}  // namespace lm::scene
