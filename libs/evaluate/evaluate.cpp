#include "evaluate/evaluate.h"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "evaluate/lookup.h"

namespace lm::evaluate {

namespace {

LayoutResult evaluate_layout(const LayoutInput& input, const Evaluation& ev) {
  if (input.lightmap) {
    for (const char* name : {"R", "G", "B"}) {
      if (!input.lightmap->has_channel(name)) {
        throw Error(input.lightmap_path, std::string("missing channel ") + name);
      }
    }
  }
  const LayoutLookup lookup(*input.mesh, input.mesh_path, input.width, input.height);
  LayoutResult r;
  r.mesh_path = input.mesh_path;
  r.lightmap_path = input.lightmap_path;
  r.width = input.width;
  r.height = input.height;
  r.has_errors = input.lightmap != nullptr;
  const std::size_t n = ev.points.size();
  r.density.assign(n, 0.0);
  if (r.has_errors) r.value.assign(n, Vector3d::Zero());
  std::vector<double> distance(n, 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const LayoutPoint p = lookup.locate(ev.points[i]);
      r.density[i] = p.texel_density;
      distance[i] = p.distance;
      if (r.has_errors) r.value[i] = lightmap_value(*input.lightmap, p.uv);
    }
  });
  for (double d : distance) {
    r.max_distance = std::max(r.max_distance, d);
    if (d > kFarFraction * ev.scene_diagonal) ++r.far_points;
  }
  std::vector<char> elsewhere(n);
  for (std::size_t i = 0; i < n; ++i) elsewhere[i] = !ev.is_transition[i];
  if (r.has_errors) {
    r.all = error_stats(r.value, ev.reference);
    r.transition = error_stats(r.value, ev.reference, ev.is_transition);
    r.elsewhere = error_stats(r.value, ev.reference, elsewhere);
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
