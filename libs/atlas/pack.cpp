#include "atlas/pack.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "atlas/raster.h"
#include "core/error.h"

namespace lm::atlas {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMargin = 1e-3;  // texels between a chart's bounding box and its first texel column/row

// The angle that turns the chart's minimal-area bounding box axis-aligned.
double min_area_box_angle(const ChartUV& c) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_2> points, hull;
  for (const auto& p : c.uv) points.emplace_back(p.x(), p.y());
  CGAL::convex_hull_2(points.begin(), points.end(), std::back_inserter(hull));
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

// One orientation of one chart at one density, in texel units.
struct Candidate {
  double angle = 0;
  Eigen::Vector2d shift;  // added after rotating and scaling: the raw footprint starts at (0, 0)
  Footprint raw;
  Footprint padded;       // raw grown by the padding; raw's (0, 0) is padded's (padding, padding)
  std::vector<int> row_texels;
  std::vector<int> row_longest_run;  // longest run of each raw row
  std::uint64_t hash = 0;            // of the padded footprint: equal shapes, equal hashes
};

std::uint64_t footprint_hash(const Footprint& f) {
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&](std::uint64_t v) { h = (h ^ v) * 1099511628211ull; };
  add(std::uint64_t(f.width)), add(std::uint64_t(f.height));
  for (const auto& row : f.rows) {
    add(row.size());
    for (const auto& r : row) add(std::uint64_t(r[0]) << 32 | std::uint32_t(r[1]));
  }
  return h;
}

Candidate make_candidate(const ChartUV& c, double angle, double density, int padding) {
  Candidate k;
  k.angle = angle;
  const double cs = std::cos(angle) * density, sn = std::sin(angle) * density;
  std::vector<Eigen::Vector2d> p(c.uv.size());
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(HUGE_VAL), hi = -lo;
  for (size_t v = 0; v < p.size(); ++v) {
    p[v] = {cs * c.uv[v].x() - sn * c.uv[v].y(), sn * c.uv[v].x() + cs * c.uv[v].y()};
    lo = lo.cwiseMin(p[v]), hi = hi.cwiseMax(p[v]);
  }
  k.shift = Eigen::Vector2d::Constant(kMargin) - lo;
  for (auto& q : p) q += k.shift;
  const int w = int(std::floor(hi.x() - lo.x() + 2 * kMargin)) + 1;
  const int h = int(std::floor(hi.y() - lo.y() + 2 * kMargin)) + 1;
  k.raw = conservative_footprint(c.tri, p, w, h);
  k.padded = dilate(k.raw, padding);
  k.hash = footprint_hash(k.padded);
  for (const auto& row : k.raw.rows) {
    int n = 0;
    for (const auto& r : row) n += r[1] - r[0] + 1;
    k.row_texels.push_back(n);
    int longest = 0;
    for (const auto& r : row) longest = std::max(longest, r[1] - r[0] + 1);
    k.row_longest_run.push_back(longest);
  }
  return k;
}

// Occupied texels of the atlas, one bit each, plus free counts per row.
class Occupancy {
 public:
  explicit Occupancy(int resolution)
      : n_(resolution),
        words_((resolution + 63) / 64),
        bits_(size_t(words_) * resolution, 0),
        free_(resolution, resolution),
        longest_free_(resolution, resolution) {}

  // The first x at which the candidate fits in row y, or -1.
  int first_fit_in_row(const Candidate& k, int pad, int y) const {
    if (k.raw.width > n_ || y + k.raw.height > n_ || !rows_have_room(k, y)) return -1;
    int hint = 0;
    for (int x = 0; x + k.raw.width <= n_;) {
      const int next = collision(k, pad, x, y, hint);
      if (next < 0) return x;
      x = std::max(next, x + 1);
    }
    return -1;
  }

  long long free_texels() const { return free_total_; }

  void mark(const Footprint& raw, int x, int y) {
    for (int r = 0; r < raw.height; ++r)
      for (const auto& run : raw.rows[r])
        for (int c = x + run[0]; c <= x + run[1]; ++c) {
          std::uint64_t& word = bits_[size_t(y + r) * words_ + c / 64];
          const std::uint64_t bit = std::uint64_t(1) << (c % 64);
          if (!(word & bit)) --free_[y + r], --free_total_;
          word |= bit;
        }
    for (int r = 0; r < raw.height; ++r) longest_free_[y + r] = longest_free_run(y + r);
  }

 private:
  // Fast row occupancy: every row needs as many free texels, and as long a free run, as the chart's row.
  bool rows_have_room(const Candidate& k, int y) const {
    if (longest_free_[y] < k.row_longest_run[0]) return false;
    for (int r = 1; r < k.raw.height; ++r)
      if (free_[y + r] < k.row_texels[r] || longest_free_[y + r] < k.row_longest_run[r]) return false;
    return true;
  }

  int longest_free_run(int row) const {
    const std::uint64_t* r = &bits_[size_t(row) * words_];
    int longest = 0, run = 0;
    for (int w = 0; w < words_; ++w) {
      const int bits = std::min(64, n_ - 64 * w);
      if (r[w] == 0) {
        run += bits;
        continue;
      }
      for (int b = 0; b < bits; ++b)
        if (r[w] >> b & 1) {
          longest = std::max(longest, run);
          run = 0;
        } else {
          ++run;
        }
    }
    return std::max(longest, run);
  }

  // Raw footprint at (x, y): -1 when its padded footprint meets no occupied
  // texel, else the least x that can clear the collision found.
  int collision(const Candidate& k, int pad, int x, int y, int& hint) const {
    // The row that blocked the last spot most likely blocks this one too.
    const int quick = row_collision(k, pad, x, y, hint);
    if (quick >= 0) return quick;
    // Any row's bound is a valid one, so take the largest (the fewest spots tried).
    int next = -1;
    for (int r = 0; r < k.padded.height; ++r) {
      const int bound = row_collision(k, pad, x, y, r);
      if (bound > next) next = bound, hint = r;
    }
    return next;
  }

  int row_collision(const Candidate& k, int pad, int x, int y, int r) const {
    const int row = y - pad + r;
    if (row < 0 || row >= n_) return -1;
    for (const auto& run : k.padded.rows[r]) {
      const int lo = std::max(0, x - pad + run[0]), hi = std::min(n_ - 1, x - pad + run[1]);
      if (lo > hi) continue;
      const int c = last_set(row, lo, hi);
      // Past the occupied texels that follow c: the run must start at a free one.
      if (c >= 0) return next_free(row, c + 1) - (run[0] - pad);
    }
    return -1;
  }

  int last_set(int row, int lo, int hi) const {
    const std::uint64_t* r = &bits_[size_t(row) * words_];
    for (int w = hi / 64; w >= lo / 64; --w) {
      std::uint64_t m = r[w];
      if (w == hi / 64 && hi % 64 != 63) m &= (std::uint64_t(1) << (hi % 64 + 1)) - 1;
      if (w == lo / 64) m &= ~((std::uint64_t(1) << (lo % 64)) - 1);
      if (m) return w * 64 + 63 - __builtin_clzll(m);
    }
    return -1;
  }

  // The first free column at or after `from` in `row` (n_ when there is none).
  int next_free(int row, int from) const {
    const std::uint64_t* r = &bits_[size_t(row) * words_];
    for (int w = from / 64; w < words_ && from < n_; ++w) {
      std::uint64_t m = ~r[w];
      if (w == from / 64) m &= ~((std::uint64_t(1) << (from % 64)) - 1);
      if (m) return std::min(n_, w * 64 + __builtin_ctzll(m));
    }
    return n_;
  }

  int n_, words_;
  std::vector<std::uint64_t> bits_;
  long long free_total_ = (long long)n_ * n_;
  std::vector<int> free_;          // free texels per row
  std::vector<int> longest_free_;  // longest run of free texels per row
};

struct Placement {
  int candidate = -1;
  int x = 0, y = 0;
};

struct Attempt {
  bool fits = false;
  std::vector<std::vector<Candidate>> candidates;  // per chart, per orientation
  std::vector<Placement> placement;                // per chart
};

Attempt try_pack(const std::vector<ChartUV>& charts, const std::vector<std::vector<double>>& angles,
                 const std::vector<int>& order, double density, const PackOptions& o) {
  Attempt a;
  a.candidates.resize(charts.size());
  tbb::parallel_for(size_t(0), charts.size(), [&](size_t i) {
    for (double angle : angles[i]) a.candidates[i].push_back(make_candidate(charts[i], angle, density, o.padding));
  });
  std::vector<long long> texels(charts.size());
  long long remaining = 0;
  for (size_t i = 0; i < charts.size(); ++i) remaining += texels[i] = a.candidates[i][0].raw.texels();
  Occupancy atlas(o.resolution);
  // Occupancy only grows, so a shape that did not fit above row y never will:
  // identical footprints (repeated objects) start where the last one ended.
  std::unordered_map<std::uint64_t, int> first_row;
  a.placement.resize(charts.size());
  for (int i : order) {
    if (remaining > atlas.free_texels()) return a;
    const auto& cands = a.candidates[i];
    std::vector<int> start(cands.size());
    int min_height = INT_MAX;
    for (size_t k = 0; k < cands.size(); ++k) {
      start[k] = first_row.count(cands[k].hash) ? first_row[cands[k].hash] : 0;
      min_height = std::min(min_height, cands[k].raw.height);
    }
    // All orientations sweep the rows together; keep the one that reaches least far down.
    Placement best;
    int best_bottom = INT_MAX;
    std::vector<int> rejected_to = start;
    for (int y = *std::min_element(start.begin(), start.end()); y + min_height <= o.resolution && y + min_height < best_bottom; ++y)
      for (size_t k = 0; k < cands.size(); ++k) {
        if (y < start[k] || rejected_to[k] < y || y + cands[k].raw.height >= best_bottom) continue;
        const int x = atlas.first_fit_in_row(cands[k], o.padding, y);
        if (x < 0) {
          rejected_to[k] = y + 1;
          continue;
        }
        best_bottom = y + cands[k].raw.height;
        best = {int(k), x, y};
      }
    if (best.candidate < 0) return a;
    for (size_t k = 0; k < cands.size(); ++k) first_row[cands[k].hash] = std::max(start[k], rejected_to[k]);
    atlas.mark(cands[best.candidate].raw, best.x, best.y);
    remaining -= texels[i];
    a.placement[i] = best;
  }
  a.fits = true;
  return a;
}

void apply(std::vector<ChartUV>& charts, const Attempt& a, double density, int resolution) {
  for (size_t i = 0; i < charts.size(); ++i) {
    const Placement& p = a.placement[i];
    const Candidate& k = a.candidates[i][p.candidate];
    const double cs = std::cos(k.angle) * density, sn = std::sin(k.angle) * density;
    const Eigen::Vector2d offset = k.shift + Eigen::Vector2d(p.x, p.y);
    for (auto& uv : charts[i].uv)
      uv = (Eigen::Vector2d(cs * uv.x() - sn * uv.y(), sn * uv.x() + cs * uv.y()) + offset) / resolution;
  }
}

}  // namespace

PackResult pack_charts(std::vector<ChartUV>& charts, const PackOptions& o) {
  PackResult result;
  if (charts.empty()) return result;
  std::vector<double> area(charts.size());
  std::vector<std::vector<double>> angles(charts.size());
  tbb::parallel_for(size_t(0), charts.size(), [&](size_t i) {
    area[i] = charts[i].surface_area();
    angles[i] = orientations(charts[i], std::clamp(o.quarter_turns, 1, 4));
  });
  std::vector<int> order(charts.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return area[a] > area[b]; });
  const std::string what = std::to_string(charts.size()) + " charts with " + std::to_string(o.padding) +
                           " texels of padding";
  if (o.texels_per_unit > 0) {
    const Attempt a = try_pack(charts, angles, order, o.texels_per_unit, o);
    result.attempts = 1;
    if (!a.fits)
      throw Error("a " + std::to_string(o.resolution) + "x" + std::to_string(o.resolution) + " atlas cannot hold the " +
                  what + " at " + std::to_string(o.texels_per_unit) + " texels per unit");
    apply(charts, a, o.texels_per_unit, o.resolution);
    result.texels_per_unit = o.texels_per_unit;
    return result;
  }
  // Bisection on density between one that fits and one that does not.
  const double total = std::accumulate(area.begin(), area.end(), 0.0);
  // At `full` density the charts alone would cover the whole atlas.
  const double full = o.resolution / std::sqrt(total);
  double hi = full, lo = 0.85 * full;
  Attempt best;
  for (;;) {
    best = try_pack(charts, angles, order, lo, o);
    ++result.attempts;
    if (best.fits) break;
    hi = lo;
    lo *= 0.8;
    if (lo < 1e-4 * o.resolution / std::sqrt(total))
      throw Error("a " + std::to_string(o.resolution) + "x" + std::to_string(o.resolution) +
                  " atlas cannot hold the " + what);
  }
  // Two densities per round, packed side by side (the machine has two cores):
  // the bracket shrinks threefold a round. Which bracket survives depends
  // only on whether each density fits, so the result is the same at any
  // thread count.
  while (hi / lo > 1.005) {
    const double step = std::cbrt(hi / lo), d1 = lo * step, d2 = lo * step * step;
    Attempt a1, a2;
    tbb::parallel_invoke([&] { a1 = try_pack(charts, angles, order, d1, o); },
                         [&] { a2 = try_pack(charts, angles, order, d2, o); });
    result.attempts += 2;
    if (a2.fits)
      lo = d2, best = std::move(a2);
    else if (a1.fits)
      lo = d1, hi = d2, best = std::move(a1);
    else
      hi = d1;
  }
  apply(charts, best, lo, o.resolution);
  result.texels_per_unit = lo;
  return result;
}

}  // namespace lm::atlas
