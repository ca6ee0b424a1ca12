#include "atlas/report.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "atlas/injectivity.h"
#include "atlas/raster.h"
#include "atlas/stretch.h"

namespace lm::atlas {
namespace {

double seam_length(const std::vector<ChartUV>& charts) {
  // Border edges keyed by mesh and end positions (in a fixed order); an edge on two charts' borders is a seam.
  using Key = std::array<double, 7>;
  std::vector<Key> border;
  for (const ChartUV& c : charts)
    for (const auto& e : chart_border(c.tri).edges) {
      Eigen::Vector3d a = c.xyz[e[0]], b = c.xyz[e[1]];
      if (std::lexicographical_compare(b.data(), b.data() + 3, a.data(), a.data() + 3)) std::swap(a, b);
      border.push_back({double(c.mesh), a.x(), a.y(), a.z(), b.x(), b.y(), b.z()});
    }
  std::sort(border.begin(), border.end());
  double length = 0;
  for (size_t i = 0; i < border.size();) {
    size_t j = i + 1;
    while (j < border.size() && border[j] == border[i]) ++j;
    const Key& k = border[i];
    if (j - i >= 2) length += (Eigen::Vector3d(k[1], k[2], k[3]) - Eigen::Vector3d(k[4], k[5], k[6])).norm();
    i = j;
  }
  return length;
}

}  // namespace

double coverage(const std::vector<ChartUV>& charts, int resolution, int page) {
  std::vector<char> covered(size_t(resolution) * resolution, 0);
  for (const ChartUV& c : charts) {
    if (c.page != page) continue;
    std::vector<Eigen::Vector2d> texel(c.uv.size());
    for (size_t v = 0; v < c.uv.size(); ++v) texel[v] = c.uv[v] * resolution;
    cover_texel_centres(c.tri, texel, resolution, resolution, covered);
  }
  return double(std::count(covered.begin(), covered.end(), 1)) / double(covered.size());
}

void measure_atlas(const std::vector<ChartUV>& charts, UnwrapReport& r) {
  r.page_coverage.clear();
  for (int page = 0; page < r.pages; ++page) r.page_coverage.push_back(coverage(charts, r.resolution, page));
  r.coverage = std::accumulate(r.page_coverage.begin(), r.page_coverage.end(), 0.0) / r.pages;
  StretchSums s;
  double area = 0, mean = 0, second = 0;
  r.density_min = HUGE_VAL;
  r.density_max = 0;
  for (const ChartUV& c : charts) {
    s.add(c);
    for (const auto& t : c.tri) {
      const double a3 = 0.5 * (c.xyz[t[1]] - c.xyz[t[0]]).cross(c.xyz[t[2]] - c.xyz[t[0]]).norm();
      const Eigen::Vector2d e1 = c.uv[t[1]] - c.uv[t[0]], e2 = c.uv[t[2]] - c.uv[t[0]];
      const double a2 = 0.5 * std::abs(e1.x() * e2.y() - e1.y() * e2.x()) * r.resolution * r.resolution;
      const double d = std::sqrt(a2 / a3);
      area += a3, mean += a3 * d, second += a3 * d * d;
      r.density_min = std::min(r.density_min, d);
      r.density_max = std::max(r.density_max, d);
    }
  }
  r.l2_stretch = s.l2();
  r.linf_stretch = s.linf();
  if (area > 0) {
    mean /= area;
    r.density_cv = std::sqrt(std::max(0.0, second / area - mean * mean)) / mean;
  } else {
    r.density_min = 0;
  }
  r.seam_length = seam_length(charts);
}

std::string report_json(const UnwrapReport& r) {
  nlohmann::ordered_json j;
  j["atlas"] = {{"resolution", r.resolution}, {"padding", r.padding}, {"texels_per_unit", r.texels_per_unit}};
  j["atlas"]["pages"] = r.pages;
  j["charts"] = r.charts;
  j["methods"] = {{"planar", r.methods.planar}, {"lscm", r.methods.lscm}, {"arap", r.methods.arap},
                  {"splits", r.methods.splits}};
  const TriangleCounts& t = r.triangles;
  j["triangles"] = {{"receivers", r.receiver_triangles},
                    {"charted", r.receiver_triangles - t.left_out()},
                    {"left_out", {{"zero_area", t.zero_area}, {"sliver", t.sliver}, {"sliver_in_uv", t.sliver_in_uv},
                                  {"duplicate", t.duplicate}}},
                    {"non_manifold", t.non_manifold}};
  j["coverage"] = r.coverage;
  if (r.pages > 1) j["page_coverage"] = r.page_coverage;
  j["stretch"] = {{"l2", r.l2_stretch}, {"linf", r.linf_stretch}};
  j["texel_density"] = {{"target", r.texels_per_unit}, {"min", r.density_min}, {"max", r.density_max},
                        {"cv", r.density_cv}, {"charts_below_target", r.shrunk_charts}};
  j["seam_length"] = r.seam_length;
  j["pack_attempts"] = r.pack_attempts;
  j["seconds"] = {{"charts", r.seconds_charts}, {"parameterize", r.seconds_parameterize}, {"pack", r.seconds_pack},
                  {"total", r.seconds_total}};
  return j.dump(2) + "\n";
}

}  // namespace lm::atlas
