// preview: pictures of a lightmap on its scene, and of a UV layout.
#include <algorithm>
#include <cmath>
#include <optional>

#include "cli/page_files.h"
#include "cli/run_tool.h"
#include "core/error.h"
#include "exr/exr_io.h"
#include "exr/png_io.h"
#include "render/layout_picture.h"
#include "render/render.h"
#include "scene/scene_io.h"
#include "warp/lightmap_pages.h"

namespace {

// Every lightmap and warp map is given once per lightmap page, in page order.
struct PreviewOptions {
  std::string scene_path, output;
  std::vector<std::string> lightmaps;
  std::string compare_scene;                   ///< a second layout, shown on the right
  std::vector<std::string> compare_lightmaps;
  std::string camera;
  std::vector<std::string> warps, compare_warps;  ///< warp maps the lightmaps are read through (--layout: drawn)
  std::vector<std::string> warp_layouts;          ///< --layout: the layout as the lightmap holds it through these
  bool layout = false;
  int page = 0;  ///< --layout: the page drawn
  bool texel_grid = false;
  double exposure = 0.0;
  int width = 960, height = 720;
};

// Counts the command line alone shows are wrong (exit 2): a warp map per lightmap, or none.
void check_file_counts(const PreviewOptions& o) {
  if (o.layout) return;  // its warp maps go with the scene's pages
  lm::cli::require_file_count("--warp", o.warps.size(), o.lightmaps.size(), "lightmaps", /*optional=*/true);
  lm::cli::require_file_count("--compare-warp", o.compare_warps.size(), o.compare_lightmaps.size(),
                              "--compare-lightmap files", /*optional=*/true);
}

void add_preview_options(CLI::App& app, PreviewOptions& o) {
  app.add_option("scene", o.scene_path, "Scene (glTF) whose TEXCOORD_1 the lightmap uses")->required();
  app.add_option("lightmap", o.lightmaps,
                 "Lightmap EXRs (RGB irradiance, lux), one per lightmap page in page order; not with --layout");
  app.add_option("-o", o.output, "Output PNG")->required();
  app.add_option("--compare", o.compare_scene, "A second scene (other layout) shown on the right");
  app.add_option("--compare-lightmap", o.compare_lightmaps, "The second scene's lightmap; repeated, one per page")
      ->allow_extra_args(false);
  app.add_option("--camera", o.camera,
                 "ex,ey,ez,tx,ty,tz[,fov]: eye, target (metres), vertical field of view (degrees); default: the scene's "
                 "first glTF camera, else a view framing the scene");
  app.add_option("--size", o.width, "Picture width in pixels (height 3/4 of it, or as the glTF camera's aspect ratio; --layout: square)")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  app.add_option("--exposure", o.exposure, "Exposure offset in stops over the automatic exposure")->capture_default_str();
  app.add_flag("--texel-grid", o.texel_grid, "Draw the lightmap's texel borders on the surface");
  CLI::Option* layout = app.add_flag("--layout", o.layout, "Draw the UV layout (charts, gutters) instead of a view");
  lm::cli::add_page_option(app, o.page)->needs(layout)->description("With --layout: the lightmap page drawn");
  app.add_option("--warp", o.warps,
                 "Warp map (EXR) the lightmap is read through, as a shader does, repeated, one per page; with "
                 "--layout: the drawn page's grid is drawn")
      ->allow_extra_args(false);
  app.add_option("--compare-warp", o.compare_warps, "Warp map of the --compare lightmap; repeated, one per page")
      ->allow_extra_args(false);
  app.add_option("--warp-layout", o.warp_layouts,
                 "With --layout: draw the layout as a lightmap read through this warp map holds it, with its grid; "
                 "repeated, one per page")
      ->allow_extra_args(false);
  app.footer("Example: preview out/demo/final.gltf out/demo/final.exr --texel-grid -o view.png\n"
             "A scene of several lightmap pages (unwrap --texels-per-unit) takes one lightmap (and warp map) per "
             "page: preview atlas.glb page0.exr page1.exr -o view.png; preview --layout atlas.glb --page 1 -o "
             "layout.png");
  app.callback([&o] { check_file_counts(o); });
}

// --camera, else the scene's first glTF camera (so that an interior is seen from inside), else a view framing it.
lm::render::Camera default_camera(const lm::scene::Scene& scene, const PreviewOptions& o) {
  if (o.camera.empty() && !scene.cameras.empty()) {
    const lm::scene::Camera& camera = scene.cameras.front();
    const long height = camera.aspect_ratio > 0 ? std::lround(o.width / camera.aspect_ratio) : o.width * 3 / 4;
    return lm::render::scene_camera(camera, o.width, int(std::clamp(height, 16L, 8192L)));
  }
  const lm::render::Camera framing = lm::render::framing_camera(scene, o.width, o.width * 3 / 4);
  return o.camera.empty() ? framing : lm::render::parse_camera(o.camera, framing);
}

lm::Image view_of(const std::string& scene_path, const std::vector<std::string>& lightmap_paths,
                  const std::string& lightmap_option, const std::vector<std::string>& warp_paths,
                  const lm::render::Camera* fixed, const PreviewOptions& o, lm::render::Camera* used) {
  const lm::scene::Scene scene = lm::scene::read_scene(scene_path);
  lm::cli::require_file_per_page(scene_path, scene.atlas.pages, lightmap_option, lightmap_paths.size());
  const std::vector<lm::warp::LightmapPageFile> files = lm::warp::read_lightmap_pages(lightmap_paths, warp_paths);
  std::vector<lm::render::LightmapPage> pages;
  for (const lm::warp::LightmapPageFile& file : files) pages.push_back({&file.lightmap, file.warp ? &*file.warp : nullptr});
  const lm::render::Camera camera = fixed ? *fixed : default_camera(scene, o);
  if (used) *used = camera;
  const lm::render::RenderScene prepared = lm::render::prepare_render(scene);
  for (const std::string& warning : prepared.albedo.warnings()) lm::cli::warn(warning);
  lm::render::RenderOptions render;
  render.texel_grid = o.texel_grid;
  return lm::render::render_radiance(prepared, pages, camera, render);
}

// The warp map of `scene`'s page drawn, of `paths` given one per page (none when empty).
std::optional<lm::warp::WarpGrid> page_warp(const lm::scene::Scene& scene, const PreviewOptions& o,
                                            const std::string& option, const std::vector<std::string>& paths) {
  if (paths.empty()) return std::nullopt;
  lm::cli::require_file_per_page(o.scene_path, scene.atlas.pages, option, paths.size());
  return lm::warp::read_warp(paths[std::size_t(scene.page)]);
}

void write_layout_picture(const PreviewOptions& o) {
  lm::scene::Scene scene = lm::scene::read_scene(o.scene_path);
  lm::scene::select_page(scene, o.page, o.scene_path);
  const std::optional<lm::warp::WarpGrid> warp = page_warp(scene, o, "--warp", o.warps),
                                          through = page_warp(scene, o, "--warp-layout", o.warp_layouts);
  lm::render::LayoutPictureOptions options;
  options.size = o.width;
  options.through = through ? &*through : nullptr;
  const lm::warp::WarpGrid* lines = warp ? &*warp : through ? &*through : nullptr;
  lm::exr::write_png(o.output, lm::render::layout_picture(scene, lines, options));
}

void run_preview(const PreviewOptions& o) {
  if (o.layout) return write_layout_picture(o);
  if (o.lightmaps.empty()) throw lm::Error(o.scene_path, "a view needs a lightmap EXR (or --layout)");
  lm::render::Camera camera;
  const lm::Image left = view_of(o.scene_path, o.lightmaps, "lightmap", o.warps, nullptr, o, &camera);
  const double scale = lm::render::auto_exposure_scale(left, o.exposure);
  lm::Image picture = lm::exr::srgb_picture(left, scale);
  if (!o.compare_scene.empty()) {
    if (o.compare_lightmaps.empty()) throw lm::Error(o.compare_scene, "--compare needs --compare-lightmap");
    // One camera and one exposure for both, so the two layouts compare honestly.
    const lm::Image right =
        view_of(o.compare_scene, o.compare_lightmaps, "--compare-lightmap", o.compare_warps, &camera, o, nullptr);
    picture = lm::render::side_by_side(picture, lm::exr::srgb_picture(right, scale));
  }
  lm::exr::write_png(o.output, picture);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Pictures of a scene lit by its lightmap (optionally two layouts side by side), or of a UV layout."};
  PreviewOptions options;
  add_preview_options(app, options);
  return lm::cli::run_tool(app, argc, argv, [&] { run_preview(options); });
}
