#include "evaluate/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

namespace lm::evaluate {

namespace {

double ratio(double a, double b) { return b != 0 ? a / b : std::numeric_limits<double>::quiet_NaN(); }

std::string number(double x, const char* format = "%.6g") {
  if (!std::isfinite(x)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}

std::string times(double x) { return std::isfinite(x) ? number(x, "%.4g") + "x" : "n/a"; }

nlohmann::json finite(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

std::string row(const char* label, const ErrorStats& s, bool has_errors, double density) {
  char buffer[256];
  if (has_errors && s.count > 0) {
    std::snprintf(buffer, sizeof buffer, "  %-12s %8d %12s %10s %12s %12s %12s %12s\n", label, s.count,
                  number(s.rmse).c_str(), number(s.relative_rmse, "%.4f").c_str(), number(s.mean_abs).c_str(),
                  number(s.p99).c_str(), number(s.mean_reference).c_str(), number(density).c_str());
  } else {
    const std::string count = has_errors ? std::to_string(s.count) : std::string();
    std::snprintf(buffer, sizeof buffer, "  %-12s %8s %12s %10s %12s %12s %12s %12s\n", label, count.c_str(), "-", "-",
                  "-", "-", "-", number(density).c_str());
  }
  return buffer;
}

nlohmann::json stats_json(const ErrorStats& s) {
  return {{"points", s.count},          {"rmse", finite(s.rmse)},
          {"relative_rmse", finite(s.relative_rmse)}, {"mean_abs", finite(s.mean_abs)},
          {"p99", finite(s.p99)},        {"mean_reference", finite(s.mean_reference)}};
}

nlohmann::json texel_json(const TexelRead& t) {
  return {{"x", t.x}, {"y", t.y}, {"weight", t.weight}, {"coverage", finite(t.coverage)}, {"value", t.value.mean()}};
}

std::string size_text(const PageSize& size) { return std::to_string(size.width) + "x" + std::to_string(size.height); }

// "256x256 texels", or with pages "4 pages of 256x256 texels" (each size when they differ).
std::string pages_text(const LayoutResult& layout) {
  const std::vector<PageSize>& sizes = layout.page_sizes;
  if (sizes.size() == 1) return size_text(sizes[0]) + " texels";
  const bool same = std::all_of(sizes.begin(), sizes.end(), [&](const PageSize& s) {
    return s.width == sizes[0].width && s.height == sizes[0].height;
  });
  std::string text = std::to_string(sizes.size()) + " pages of " + size_text(sizes[0]);
  for (std::size_t k = 1; k < sizes.size() && !same; ++k) text += ", " + size_text(sizes[k]);
  return text + " texels";
}

std::string joined(const std::vector<std::string>& paths) {
  std::string text;
  for (const std::string& path : paths) text += (text.empty() ? "" : ", ") + path;
  return text;
}

nlohmann::json worst_json(const Evaluation& ev, const LayoutResult& layout) {
  nlohmann::json worst = nlohmann::json::array();
  for (const WorstPoint& w : layout.worst) {
    const std::size_t i = std::size_t(w.point);
    const Vector3d& p = ev.points[i].position;
    nlohmann::json texels = nlohmann::json::array();
    for (const TexelRead& t : w.texels) texels.push_back(texel_json(t));
    nlohmann::json entry = {{"point", w.point},
                     {"position", {p.x(), p.y(), p.z()}},
                     {"transition", bool(ev.is_transition[i])},
                     {"reference", ev.reference[i].mean()},
                     {"value", layout.value[i].mean()},
                     {"error", w.error},
                     {"triangle", w.located.triangle},
                     {"uv", {w.located.uv.x(), w.located.uv.y()}},
                     {"texels", texels}};
    if (layout.page_sizes.size() > 1) entry["page"] = w.located.page;
    worst.push_back(entry);
  }
  return worst;
}

}  // namespace

Comparison compare(const LayoutResult& first, const LayoutResult& second) {
  Comparison c;
  c.density_transition = ratio(first.density_transition, second.density_transition);
  c.density_elsewhere = ratio(first.density_elsewhere, second.density_elsewhere);
  c.density_all = ratio(first.density_all, second.density_all);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool both = first.has_errors && second.has_errors;
  c.rmse_all = both ? ratio(first.all.rmse, second.all.rmse) : nan;
  c.rmse_transition = both ? ratio(first.transition.rmse, second.transition.rmse) : nan;
  c.rmse_elsewhere = both ? ratio(first.elsewhere.rmse, second.elsewhere.rmse) : nan;
  c.bytes_rgba16f[0] = layout_bytes(first.memory, second.memory, kRgba16fTexelBytes);
  c.bytes_rgba16f[1] = layout_bytes(second.memory, second.memory, kRgba16fTexelBytes);
  c.bytes_bc6h[0] = layout_bytes(first.memory, second.memory, kBc6hTexelBytes);
  c.bytes_bc6h[1] = layout_bytes(second.memory, second.memory, kBc6hTexelBytes);
  return c;
}

std::string format_table(const Evaluation& ev) {
  std::string out = ev.scene_path + ": " + std::to_string(ev.points.size()) + " points, " +
                    std::to_string(ev.transition_count) + " at transitions (radius " +
                    number(ev.transition_radius) + " m), " + std::to_string(ev.options.reference.area_samples) +
                    " samples per emitter triangle, seed " + std::to_string(ev.options.reference.seed) + "\n";
  for (const LayoutResult& layout : ev.layouts) {
    out += "\nlayout " + layout.mesh_path +
           (layout.has_errors ? " with " + joined(layout.lightmap_paths) : std::string(" (texel density only)")) +
           ", " + pages_text(layout) + "\n";
    char header[256];
    std::snprintf(header, sizeof header, "  %-12s %8s %12s %10s %12s %12s %12s %12s\n", "", "points", "RMSE lx",
                  "rel RMSE", "mean|e| lx", "p99 lx", "mean E lx", "texels/m2");
    out += header;
    out += row("all", layout.all, layout.has_errors, layout.density_all);
    out += row("transitions", layout.transition, layout.has_errors, layout.density_transition);
    out += row("elsewhere", layout.elsewhere, layout.has_errors, layout.density_elsewhere);
  }
  if (ev.layouts.size() >= 2) {
    const Comparison c = compare(ev.layouts[0], ev.layouts[1]);
    out += "\nfirst / second layout: texel density at transitions " + times(c.density_transition) + ", elsewhere " +
           times(c.density_elsewhere) + ", overall " + times(c.density_all) + "\n";
    if (ev.layouts[0].has_errors && ev.layouts[1].has_errors) {
      out += "first / second layout: RMSE at transitions " + times(c.rmse_transition) + ", elsewhere " +
             times(c.rmse_elsewhere) + ", overall " + times(c.rmse_all) + "\n";
    }
    out += "bytes (texels, warp map, geometry added over the second): RGBA16F " + std::to_string(c.bytes_rgba16f[0]) +
           " / " + std::to_string(c.bytes_rgba16f[1]) + " = " + times(ratio(c.bytes_rgba16f[0], c.bytes_rgba16f[1])) +
           ", BC6H " + std::to_string(c.bytes_bc6h[0]) + " / " + std::to_string(c.bytes_bc6h[1]) + " = " +
           times(ratio(c.bytes_bc6h[0], c.bytes_bc6h[1])) + "\n";
  }
  return out;
}

std::string format_json(const Evaluation& ev) {
  nlohmann::json doc;
  doc["scene"] = ev.scene_path;
  doc["points"] = ev.points.size();
  doc["transition_points"] = ev.transition_count;
  doc["transition_radius_m"] = ev.transition_radius;
  doc["reference_samples"] = ev.options.reference.area_samples;
  doc["seed"] = ev.options.reference.seed;
  nlohmann::json layouts = nlohmann::json::array();
  for (const LayoutResult& layout : ev.layouts) {
    nlohmann::json l;
    l["mesh"] = layout.mesh_path;
    l["lightmap"] = layout.has_errors ? nlohmann::json(layout.lightmap_paths[0]) : nlohmann::json(nullptr);
    l["width"] = layout.page_sizes[0].width;
    l["height"] = layout.page_sizes[0].height;
    if (layout.page_sizes.size() > 1) {
      l["pages"] = layout.page_sizes.size();
      l["lightmaps"] = layout.has_errors ? nlohmann::json(layout.lightmap_paths) : nlohmann::json(nullptr);
      nlohmann::json sizes = nlohmann::json::array();
      for (const PageSize& size : layout.page_sizes) sizes.push_back({size.width, size.height});
      l["page_sizes"] = sizes;
    }
    if (layout.has_errors) {
      l["all"] = stats_json(layout.all);
      l["transition"] = stats_json(layout.transition);
      l["elsewhere"] = stats_json(layout.elsewhere);
    }
    l["texel_density"] = {{"all", finite(layout.density_all)},
                          {"transition", finite(layout.density_transition)},
                          {"elsewhere", finite(layout.density_elsewhere)}};
    l["memory"] = {{"texels", layout.memory.texels},
                   {"warp_nodes", layout.memory.warp_nodes},
                   {"vertices", layout.memory.vertices},
                   {"indices", layout.memory.indices},
                   {"vertex_bytes", layout.memory.vertex_bytes}};
    l["max_distance_m"] = layout.max_distance;
    l["far_points"] = layout.far_points;
    if (ev.options.worst > 0 && layout.has_errors) l["worst"] = worst_json(ev, layout);
    layouts.push_back(l);
  }
  doc["layouts"] = layouts;
  if (ev.layouts.size() >= 2) {
    const Comparison c = compare(ev.layouts[0], ev.layouts[1]);
    doc["comparison"] = {{"density_ratio_transition", finite(c.density_transition)},
                         {"density_ratio_elsewhere", finite(c.density_elsewhere)},
                         {"density_ratio_all", finite(c.density_all)},
                         {"rmse_ratio_transition", finite(c.rmse_transition)},
                         {"rmse_ratio_elsewhere", finite(c.rmse_elsewhere)},
                         {"rmse_ratio_all", finite(c.rmse_all)},
                         {"bytes_rgba16f", {c.bytes_rgba16f[0], c.bytes_rgba16f[1]}},
                         {"bytes_bc6h", {c.bytes_bc6h[0], c.bytes_bc6h[1]}}};
  }
  return doc.dump(2) + "\n";
}

std::string format_csv(const Evaluation& ev) {
  std::string out = "x,y,z,transition,reference";
  for (std::size_t l = 0; l < ev.layouts.size(); ++l) {
    const std::string k = std::to_string(l);
    out += ",value" + k + ",error" + k + ",density" + k;
  }
  out += "\n";
  char buffer[96];
  for (std::size_t i = 0; i < ev.points.size(); ++i) {
    const Vector3d& p = ev.points[i].position;
    std::snprintf(buffer, sizeof buffer, "%.9g,%.9g,%.9g,%d,%.9g", p.x(), p.y(), p.z(), int(ev.is_transition[i]),
                  ev.reference[i].mean());
    out += buffer;
    for (const LayoutResult& layout : ev.layouts) {
      if (layout.has_errors) {
        std::snprintf(buffer, sizeof buffer, ",%.9g,%.9g", layout.value[i].mean(),
                      point_error(layout.value[i], ev.reference[i]));
        out += buffer;
      } else {
        out += ",,";
      }
      std::snprintf(buffer, sizeof buffer, ",%.9g", layout.density[i]);
      out += buffer;
    }
    out += "\n";
  }
  return out;
}

}  // namespace lm::evaluate
