#include "evaluate/evaluate.h"

#include <algorithm>
#include <numeric>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "evaluate/lookup.h"

namespace lm::evaluate {

namespace {

void require_rgb(const PageInput& page) {
  if (!page.lightmap) return;
  for (const char* name : {"R", "G", "B"}) {
    if (!page.lightmap->has_channel(name)) throw Error(page.lightmap_path, std::string("missing channel ") + name);
  }
}

// A layout's pages have lightmaps all or none: its errors are of the whole scene.
bool has_lightmaps(const LayoutInput& input) {
  const auto with_map = std::count_if(input.pages.begin(), input.pages.end(),
                                      [](const PageInput& page) { return page.lightmap != nullptr; });
  if (with_map != 0 && std::size_t(with_map) != input.pages.size()) {
    throw Error(input.mesh_path, "lightmaps for " + std::to_string(with_map) + " of its " +
                                     std::to_string(input.pages.size()) + " pages: give all or none");
  }
  return with_map != 0;
}

std::vector<PageSampling> sampling_of(const LayoutInput& input) {
  std::vector<PageSampling> pages;
  for (const PageInput& page : input.pages) pages.push_back(page.sampling);
  return pages;
}

std::vector<LayoutPoint> locate_all(const LayoutLookup& lookup, const std::vector<SurfacePoint>& points) {
  std::vector<LayoutPoint> located(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 64),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) located[i] = lookup.locate(points[i]);
                    });
  return located;
}

// The `count` points of largest error, ties broken by point index so the order is deterministic.
std::vector<WorstPoint> worst_points(const std::vector<Vector3d>& value, const std::vector<Vector3d>& reference,
                                     const std::vector<LayoutPoint>& located, const std::vector<PageInput>& pages,
                                     int count) {
  std::vector<double> error(located.size());
  for (std::size_t i = 0; i < located.size(); ++i) error[i] = point_error(value[i], reference[i]);
  std::vector<int> order(located.size());
  std::iota(order.begin(), order.end(), 0);
  const auto kept = order.begin() + std::min<std::ptrdiff_t>(count, std::ptrdiff_t(order.size()));
  std::partial_sort(order.begin(), kept, order.end(),
                    [&](int a, int b) { return error[a] != error[b] ? error[a] > error[b] : a < b; });
  std::vector<WorstPoint> worst;
  for (auto it = order.begin(); it != kept; ++it) {
    const LayoutPoint& p = located[std::size_t(*it)];
    worst.push_back({*it, error[std::size_t(*it)], p, texels_read(*pages[std::size_t(p.page)].lightmap, p.uv)});
  }
  return worst;
}

LayoutResult evaluate_layout(const LayoutInput& input, const Evaluation& ev) {
  for (const PageInput& page : input.pages) require_rgb(page);
  const std::vector<PageSampling> sampling = sampling_of(input);
  const LayoutLookup lookup(*input.mesh, input.mesh_path, sampling);
  const std::vector<LayoutPoint> located = locate_all(lookup, ev.points);
  LayoutResult r;
  r.mesh_path = input.mesh_path;
  for (const PageInput& page : input.pages) {
    r.lightmap_paths.push_back(page.lightmap_path);
    r.page_sizes.push_back({page.sampling.width, page.sampling.height});
  }
  r.has_errors = has_lightmaps(input);
  r.memory = layout_memory(*input.mesh, sampling);
  for (const LayoutPoint& p : located) {
    r.density.push_back(p.texel_density);
    if (r.has_errors) r.value.push_back(lightmap_value(*input.pages[std::size_t(p.page)].lightmap, p.uv));
    r.max_distance = std::max(r.max_distance, p.distance);
    if (p.distance > kFarFraction * ev.scene_diagonal) ++r.far_points;
  }
  std::vector<char> elsewhere(located.size());
  for (std::size_t i = 0; i < located.size(); ++i) elsewhere[i] = !ev.is_transition[i];
  if (r.has_errors) {
    r.all = error_stats(r.value, ev.reference);
    r.transition = error_stats(r.value, ev.reference, ev.is_transition);
    r.elsewhere = error_stats(r.value, ev.reference, elsewhere);
    r.worst = worst_points(r.value, ev.reference, located, input.pages, ev.options.worst);
  }
  r.density_all = selected_mean(r.density);
  r.density_transition = selected_mean(r.density, ev.is_transition);
  r.density_elsewhere = selected_mean(r.density, elsewhere);
  return r;
}

}  // namespace

Evaluation evaluate(const lm::scene::Scene& scene, const std::string& scene_path,
                    const std::vector<LayoutInput>& layouts, const EvaluateOptions& options) {
  Evaluation ev;
  ev.scene_path = scene_path;
  ev.options = options;
  const Surface receivers = receiver_surface(scene, scene_path, /*with_uvs=*/false);
  if (receivers.triangle_count() == 0) throw Error(scene_path, "no receiver triangles to evaluate on");
  ev.points = sample_surface(receivers, options.points, options.reference.seed);
  const ReferenceScene reference(scene, options.reference);
  ev.transition_radius = reference.transition_radius();
  ev.scene_diagonal = reference.diagonal();
  const std::size_t n = ev.points.size();
  ev.reference.assign(n, Vector3d::Zero());
  ev.is_transition.assign(n, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const PointReference p = reference.at(ev.points[i], i);
      ev.reference[i] = p.irradiance;
      ev.is_transition[i] = p.is_transition;
    }
  });
  for (char t : ev.is_transition) ev.transition_count += t ? 1 : 0;
  for (const LayoutInput& layout : layouts) ev.layouts.push_back(evaluate_layout(layout, ev));
  return ev;
}

}  // namespace lm::evaluate
