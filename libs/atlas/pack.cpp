#include "atlas/pack.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <unordered_map>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "atlas/injectivity.h"
#include "atlas/occupancy.h"
#include "atlas/raster.h"
#include "core/error.h"

namespace lm::atlas {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFirstDensity = 0.8;       // of the density at which the charts alone would fill the atlas
constexpr double kDensityTolerance = 1.01;  // the density found is within 1% of the largest that fits
constexpr double kGuessWindow = 1.0049;     // tries either side of a guessed density, just under 1% apart

// The angle that turns the chart's minimal-area bounding box axis-aligned.
double min_area_box_angle(const ChartUV& c) {
  const std::vector<Eigen::Vector2d> hull = uv_hull(c);
  double best_area = HUGE_VAL, best_angle = 0;
  for (size_t i = 0; i < hull.size(); ++i) {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    const double angle = -std::atan2(b.y() - a.y(), b.x() - a.x());
    const double cs = std::cos(angle), sn = std::sin(angle);
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    for (const auto& p : hull) {
      const double x = cs * p.x() - sn * p.y(), y = sn * p.x() + cs * p.y();
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    if ((x1 - x0) * (y1 - y0) < best_area * (1 - 1e-9)) best_area = (x1 - x0) * (y1 - y0), best_angle = angle;
  }
  return best_angle;
}

std::vector<double> orientations(const ChartUV& c, int quarter_turns) {
  std::vector<double> angles;
  const double box = min_area_box_angle(c);
  for (double base : {0.0, box})
    for (int k = 0; k < quarter_turns; ++k) {
      const double a = std::fmod(base + k * kPi / 2 + 4 * kPi, 2 * kPi);
      bool seen = false;
      for (double b : angles) seen |= std::abs(std::remainder(a - b, 2 * kPi)) < 1e-6;
      if (!seen) angles.push_back(a);
    }
  return angles;
}

// What the packer needs of one chart, worked out once for all the densities tried.
struct Item {
  const ChartUV* chart = nullptr;
  std::vector<double> angles;              // orientations to try
  std::vector<std::array<int, 2>> border;  // its footprint is drawn from it
};

// One orientation of one chart at one density, in texel units.
struct Candidate {
  double angle = 0;
  Eigen::Vector2d shift;  // added after rotating and scaling: the raw footprint starts at (0, 0)
  Shape shape;
  std::uint64_t hash = 0;  // of the padded footprint: equal shapes, equal hashes
};

std::uint64_t footprint_hash(const Footprint& f) {
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&](std::uint64_t v) { h = (h ^ v) * 1099511628211ull; };
  add(std::uint64_t(f.width)), add(std::uint64_t(f.height));
  for (int row = 0; row < f.height; ++row) {
    add(f.row(row).size());
    for (const auto& r : f.row(row)) add(std::uint64_t(r[0]) << 32 | std::uint32_t(r[1]));
  }
  return h;
}

Candidate make_candidate(const Item& item, double angle, double density, const PackOptions& o) {
  const ChartUV& c = *item.chart;
  // The grown footprint must fit its grid: the chart starts two margins in.
  const double epsilon = footprint_epsilon(o.resolution), margin = 2 * epsilon;
  Candidate k;
  k.angle = angle;
  const double cs = std::cos(angle) * density, sn = std::sin(angle) * density;
  std::vector<Eigen::Vector2d> p(c.uv.size());
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(HUGE_VAL), hi = -lo;
  for (size_t v = 0; v < p.size(); ++v) {
    p[v] = {cs * c.uv[v].x() - sn * c.uv[v].y(), sn * c.uv[v].x() + cs * c.uv[v].y()};
    lo = lo.cwiseMin(p[v]), hi = hi.cwiseMax(p[v]);
  }
  k.shift = Eigen::Vector2d::Constant(margin) - lo;
  for (auto& q : p) q += k.shift;
  const int w = int(std::floor(hi.x() - lo.x() + 2 * margin)) + 1;
  const int h = int(std::floor(hi.y() - lo.y() + 2 * margin)) + 1;
  k.shape = make_shape(conservative_footprint(item.border, p, w, h, epsilon), o.padding);
  k.hash = footprint_hash(k.shape.padded);
  return k;
}

struct Placement {
  int candidate = -1;
  int x = 0, y = 0;
  int page = 0;
  double density = 0;  // of a chart shrunk to fit a page (fit_to_page); 0: the packing's
};

// The outcome of one chart's sweep down the rows.
struct Sweep {
  Placement placement;           // candidate -1: it fits nowhere
  std::vector<int> rejected_to;  // per orientation: it fits at no row above this one
};

// Where one chart fits on `atlas`, among its orientations `cands`, reaching
// least far down. Orientation k is tried from row start[k] on; all of them
// sweep the rows together.
Sweep lowest_placement(const std::vector<Candidate>& cands, const std::vector<int>& start, const Occupancy& atlas,
                           int resolution) {
  int min_height = INT_MAX;
  for (const Candidate& k : cands) min_height = std::min(min_height, k.shape.raw.height);
  Sweep sweep;
  Placement& best = sweep.placement;
  int best_bottom = INT_MAX;
  sweep.rejected_to = start;
  std::vector<int> hint(cands.size(), 0);
  for (int y = *std::min_element(start.begin(), start.end()); y + min_height <= resolution && y + min_height < best_bottom; ++y)
    for (size_t k = 0; k < cands.size(); ++k) {
      if (y < start[k] || sweep.rejected_to[k] < y || y + cands[k].shape.raw.height >= best_bottom) continue;
      const int x = atlas.first_fit_in_row(cands[k].shape, y, hint[k]);
      if (x < 0) {
        sweep.rejected_to[k] = y + 1;
        continue;
      }
      best_bottom = y + cands[k].shape.raw.height;
      best.candidate = int(k), best.x = x, best.y = y;
    }
  return sweep;
}

struct Attempt {
  bool fits = false;
  int bottom = 0;            // rows reached by the charts placed
  double placed_share = 0;   // of the charts' texels, placed
  std::vector<std::vector<Candidate>> candidates;  // per chart, per orientation
  std::vector<Placement> placement;                // per chart
};

// Packs the items at `density` into `atlas` (cleared first), in `order`.
Attempt try_pack(const std::vector<Item>& items, const std::vector<int>& order, double density, const PackOptions& o,
                 Occupancy& atlas) {
  Attempt a;
  a.candidates.resize(items.size());
  tbb::parallel_for(size_t(0), items.size(), [&](size_t i) {
    for (double angle : items[i].angles) a.candidates[i].push_back(make_candidate(items[i], angle, density, o));
  });
  std::vector<long long> texels(items.size());
  long long remaining = 0;
  for (size_t i = 0; i < items.size(); ++i) remaining += texels[i] = a.candidates[i][0].shape.raw.texels();
  atlas.clear();
  // Occupancy only grows, so a shape that did not fit above row y never will:
  // identical footprints (repeated objects) start where the last one ended.
  std::unordered_map<std::uint64_t, int> first_row;
  a.placement.resize(items.size());
  const long long total = remaining;
  for (int i : order) {
    a.placed_share = 1 - double(remaining) / double(total);
    if (remaining > atlas.free_texels()) return a;
    const auto& cands = a.candidates[i];
    std::vector<int> start(cands.size());
    for (size_t k = 0; k < cands.size(); ++k) start[k] = first_row.count(cands[k].hash) ? first_row[cands[k].hash] : 0;
    const Sweep sweep = lowest_placement(cands, start, atlas, o.resolution);
    const Placement& best = sweep.placement;
    if (best.candidate < 0) return a;
    for (size_t k = 0; k < cands.size(); ++k) first_row[cands[k].hash] = std::max(start[k], sweep.rejected_to[k]);
    atlas.mark(cands[best.candidate].shape.raw, best.x, best.y);
    remaining -= texels[i];
    a.placement[i] = best;
    a.bottom = std::max(a.bottom, best.y + cands[best.candidate].shape.raw.height);
  }
  a.fits = true;
  a.placed_share = 1;
  return a;
}

void apply(std::vector<ChartUV>& charts, const Attempt& a, double density, int resolution) {
  for (size_t i = 0; i < charts.size(); ++i) {
    const Placement& p = a.placement[i];
    const Candidate& k = a.candidates[i][p.candidate];
    const double d = p.density > 0 ? p.density : density;
    const double cs = std::cos(k.angle) * d, sn = std::sin(k.angle) * d;
    const Eigen::Vector2d offset = k.shift + Eigen::Vector2d(p.x, p.y);
    for (auto& uv : charts[i].uv)
      uv = (Eigen::Vector2d(cs * uv.x() - sn * uv.y(), sn * uv.x() + cs * uv.y()) + offset) / resolution;
    charts[i].page = p.page;
  }
}

// The charts of one mesh, which share its page, and the texels they cover.
struct MeshCharts {
  int mesh = -1;
  std::vector<int> charts;  // largest first
  long long texels = 0;
};

std::vector<MeshCharts> charts_by_mesh(const std::vector<Item>& items, const std::vector<int>& order, const Attempt& a) {
  std::map<int, MeshCharts> by_mesh;
  for (int i : order) {
    MeshCharts& m = by_mesh[items[std::size_t(i)].chart->mesh];
    m.mesh = items[std::size_t(i)].chart->mesh;
    m.charts.push_back(i);
    m.texels += a.candidates[std::size_t(i)][0].shape.raw.texels();
  }
  std::vector<MeshCharts> meshes;
  for (auto& [mesh, charts] : by_mesh) meshes.push_back(std::move(charts));
  std::stable_sort(meshes.begin(), meshes.end(), [](const MeshCharts& x, const MeshCharts& y) { return x.texels > y.texels; });
  return meshes;
}

// Places every chart of `mesh` on `page`, each at its lowest row, or none:
// when one does not fit, the charts placed before it are taken off again.
bool place_mesh(const MeshCharts& mesh, int page_index, Occupancy& page, Attempt& a, int resolution) {
  if (mesh.texels > page.free_texels()) return false;
  auto shape_of = [&](std::size_t c, const Placement& p) -> const Footprint& {
    return a.candidates[std::size_t(mesh.charts[c])][std::size_t(p.candidate)].shape.raw;
  };
  std::vector<Placement> placed;
  for (int i : mesh.charts) {
    const auto& cands = a.candidates[std::size_t(i)];
    Placement p = lowest_placement(cands, std::vector<int>(cands.size(), 0), page, resolution).placement;
    if (p.candidate < 0) {
      for (std::size_t c = placed.size(); c-- > 0;) page.unmark(shape_of(c, placed[c]), placed[c].x, placed[c].y);
      return false;
    }
    page.mark(cands[std::size_t(p.candidate)].shape.raw, p.x, p.y);
    p.page = page_index;
    placed.push_back(p);
  }
  for (std::size_t c = 0; c < mesh.charts.size(); ++c) a.placement[std::size_t(mesh.charts[c])] = placed[c];
  return true;
}

// The pages, opened as needed: `mesh` on the first open page that holds it
// whole. Pages fill largest mesh first, so an old page has little room
// left: only the last kOpenPages stay open, which bounds the memory of a
// level of many pages (an occupancy bitmap can take 32 MB).
class Pages {
 public:
  static constexpr std::size_t kOpenPages = 4;

  Pages(const PackOptions& o, Attempt& a) : o_(o), a_(a) {}

  bool place_on_open_page(const MeshCharts& mesh) {
    for (OpenPage& page : open_)
      if (place_mesh(mesh, page.index, page.occupancy, a_, o_.resolution)) return true;
    return false;
  }

  bool place_on_new_page(const MeshCharts& mesh) {
    Occupancy occupancy(o_.resolution);
    if (!place_mesh(mesh, count_, occupancy, a_, o_.resolution)) return false;
    if (count_ == o_.max_pages)
      throw Error(std::to_string(o_.max_pages) + " lightmap pages of " + std::to_string(o_.resolution) + "x" +
                  std::to_string(o_.resolution) + " cannot hold the charts at " + std::to_string(o_.texels_per_unit) +
                  " texels per unit (raise --max-pages or lower --texels-per-unit)");
    if (open_.size() == kOpenPages) open_.erase(open_.begin());
    open_.push_back({count_++, std::move(occupancy)});
    return true;
  }

  int count() const { return count_; }

 private:
  struct OpenPage {
    int index;
    Occupancy occupancy;
  };
  const PackOptions& o_;
  Attempt& a_;
  std::vector<OpenPage> open_;
  int count_ = 0;
};

// A chart no page holds at the packing's density is packed at the largest
// density, in steps of 5%, at which an empty page holds it (as a production
// baker scales down an object larger than its largest lightmap): its
// candidates are made again there. Returns that density, or 0 when the
// chart fits as it is.
double fit_to_page(const Item& item, std::vector<Candidate>& cands, double density, const PackOptions& o,
                   const Occupancy& empty) {
  auto fits = [&] { return lowest_placement(cands, std::vector<int>(cands.size(), 0), empty, o.resolution).placement.candidate >= 0; };
  if (fits()) return 0;
  int side = INT_MAX;
  for (const Candidate& k : cands) side = std::min(side, std::max(k.shape.padded.width, k.shape.padded.height));
  double scaled = density * std::min(1.0, 0.98 * o.resolution / side);
  for (;; scaled *= 0.95) {
    cands.clear();
    for (double angle : item.angles) cands.push_back(make_candidate(item, angle, scaled, o));
    if (fits()) return scaled;
  }
}

// Pages for charts that do not fit one atlas at their density: meshes,
// largest first, each on the first page that holds all its charts (a mesh
// on one page is drawn with one lightmap), a new page when none does. A
// mesh larger than a page is split between pages chart by chart (unwrap
// writes a primitive per page).
int pack_pages(const std::vector<Item>& items, const std::vector<int>& order, const PackOptions& o, Attempt& a,
               PackResult& result) {
  const Occupancy empty(o.resolution);
  std::vector<double> shrunk(items.size(), 0);
  for (std::size_t i = 0; i < items.size(); ++i) {
    shrunk[i] = fit_to_page(items[i], a.candidates[i], o.texels_per_unit, o, empty);
    if (shrunk[i] == 0) continue;
    ++result.shrunk_charts;
    result.least_density = result.least_density > 0 ? std::min(result.least_density, shrunk[i]) : shrunk[i];
  }
  Pages pages(o, a);
  for (const MeshCharts& mesh : charts_by_mesh(items, order, a)) {
    if (pages.place_on_open_page(mesh) || pages.place_on_new_page(mesh)) continue;
    for (int chart : mesh.charts) {
      const MeshCharts alone{mesh.mesh, {chart}, a.candidates[std::size_t(chart)][0].shape.raw.texels()};
      if (!pages.place_on_open_page(alone) && !pages.place_on_new_page(alone))
        throw Error("internal error: a chart fitted to a page does not fit an empty one");
    }
  }
  for (std::size_t i = 0; i < items.size(); ++i) a.placement[i].density = shrunk[i];
  return pages.count();
}

}  // namespace

PackResult pack_charts(std::vector<ChartUV>& charts, const PackOptions& o) {
  PackResult result;
  if (charts.empty()) return result;
  std::vector<double> area(charts.size());
  std::vector<Item> items(charts.size());
  tbb::parallel_for(size_t(0), charts.size(), [&](size_t i) {
    area[i] = charts[i].surface_area();
    items[i] = {&charts[i], orientations(charts[i], std::clamp(o.quarter_turns, 1, 4)), chart_border(charts[i].tri).edges};
  });
  std::vector<int> order(charts.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return area[a] > area[b]; });
  const std::string what = std::to_string(charts.size()) + " charts with " + std::to_string(o.padding) +
                           " texels of padding";
  if (o.texels_per_unit > 0) {
    // The charts' own area in texels (no padding, and a page at most: a larger
    // chart is scaled down to one) bounds the pages from below.
    const double page_texels = double(o.resolution) * o.resolution;
    double least_pages = 0;
    for (const double a : area) least_pages += std::min(a * o.texels_per_unit * o.texels_per_unit, page_texels) / page_texels;
    if (least_pages > o.max_pages)
      throw Error("the " + what + " need at least " + std::to_string(int(std::ceil(least_pages))) + " pages of " +
                  std::to_string(o.resolution) + "x" + std::to_string(o.resolution) + " at " +
                  std::to_string(o.texels_per_unit) + " texels per unit, more than --max-pages " +
                  std::to_string(o.max_pages));
    Occupancy atlas(o.resolution);
    Attempt a = try_pack(items, order, o.texels_per_unit, o, atlas);
    result.attempts = 1;
    if (!a.fits && o.max_pages == 1)
      throw Error("a " + std::to_string(o.resolution) + "x" + std::to_string(o.resolution) + " atlas cannot hold the " +
                  what + " at " + std::to_string(o.texels_per_unit) + " texels per unit");
    if (!a.fits) result.pages = pack_pages(items, order, o, a, result);
    apply(charts, a, o.texels_per_unit, o.resolution);
    result.texels_per_unit = o.texels_per_unit;
    return result;
  }
  // The largest density that fits, between `lo` (fits) and `hi` (does not, or predicted not to).
  const double total = std::accumulate(area.begin(), area.end(), 0.0);
  // At `full` density the charts alone would cover the whole atlas.
  const double full = o.resolution / std::sqrt(total);
  double lo = 0, hi = full, density = kFirstDensity * full;
  // One atlas for each of the two packings that run at once, reused: making one is a good part of a packing.
  Occupancy atlas(o.resolution), second_atlas(o.resolution);
  Attempt best;
  // A packing's height grows at least linearly with the density, so one that
  // reaches row `bottom` rules out densities past resolution / bottom times its own.
  auto narrow_by = [&](const Attempt& a, double d) { hi = std::min(hi, d * o.resolution / a.bottom * 1.01); };
  for (;;) {
    best = try_pack(items, order, density, o, atlas);
    ++result.attempts;
    if (best.fits) break;
    hi = density;
    // Guided by the share of texels placed: the area needed scales with density².
    density *= std::clamp(0.98 * std::sqrt(best.placed_share), 0.5, 0.98);
    if (density < 1e-4 * full)
      throw Error("a " + std::to_string(o.resolution) + "x" + std::to_string(o.resolution) +
                  " atlas cannot hold the " + what);
  }
  lo = density;
  narrow_by(best, lo);
  // The rows a packing reaches grow with the area it covers, as density²:
  // one that fits at d reaching row `bottom` guesses d·√(resolution / bottom) for the last row.
  auto guess_from = [&](const Attempt& a, double d) { return d * std::sqrt(double(o.resolution) / a.bottom); };
  double guess = guess_from(best, lo);
  // Two densities per round, packed side by side (the machine has two cores):
  // just either side of the guess while it lies in the bracket, which then
  // usually closes in one round, else the bracket's cube-root points. Which
  // bracket survives depends only on whether each density fits, so the
  // result is the same at any thread count.
  while (hi / lo > kDensityTolerance) {
    double d1 = guess / kGuessWindow, d2 = guess * kGuessWindow;
    if (!(d1 > lo && d2 < hi)) {
      const double step = std::cbrt(hi / lo);
      d1 = lo * step, d2 = lo * step * step;
    }
    Attempt a1, a2;
    tbb::parallel_invoke([&] { a1 = try_pack(items, order, d1, o, atlas); },
                         [&] { a2 = try_pack(items, order, d2, o, second_atlas); });
    result.attempts += 2;
    if (a2.fits)
      lo = d2, narrow_by(a2, d2), guess = guess_from(a2, d2), best = std::move(a2);
    else if (a1.fits)
      lo = d1, hi = d2, narrow_by(a1, d1), guess = guess_from(a1, d1), best = std::move(a1);
    else
      hi = d1;
  }
  apply(charts, best, lo, o.resolution);
  result.texels_per_unit = lo;
  return result;
}

}  // namespace lm::atlas
