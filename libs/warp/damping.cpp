#include "warp/damping.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <queue>
#include <utility>

namespace lm::warp {
namespace {

// Node displacements in texels (Euclidean).
std::vector<double> displacement_texels(const WarpGrid& warp) {
  std::vector<double> d(warp.du.size());
  for (std::size_t n = 0; n < d.size(); ++n) d[n] = std::hypot(warp.du[n] * warp.width, warp.dv[n] * warp.height);
  return d;
}

// Lowers `kept` to min(kept, limit[n] + path cost from n) for the nodes n
// whose limit was just lowered, where a step between neighbours
// (8-connected, length ℓ texels) costs ℓ·kDampingShearTexels / (larger
// displacement of the two): the fraction then changes by at most that much
// per step, so damping shifts neighbours against each other by at most
// kDampingShearTexels·ℓ. Limits only fall, so starting from the kept field
// of the limits before gives kept = min(1, min over all nodes m of limit[m]
// + path cost from m), the same field a Dijkstra from every limited node
// gives: with positive steps that field is the one fixed point of
// kept[m] = min(limit[m], min over neighbours n of kept[n] + step), in
// floating point as well, so neither the seeds nor the order in which ties
// are taken change a bit of it.
// The nodes whose kept value fell are listed in damping.moved.
void lower_kept(const WarpGrid& warp, Damping& damping, const std::vector<std::uint32_t>& lowered) {
  const std::vector<double>& d = damping.displacement;
  std::vector<double>& kept = damping.kept;
  damping.moved.clear();
  auto lower = [&](std::size_t n, double value) {
    kept[n] = value;
    damping.moved.push_back(std::uint32_t(n));
  };
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (const std::uint32_t n : lowered) {
    if (damping.limit[n] < kept[n]) {
      lower(n, damping.limit[n]);
      queue.push({kept[n], n});
    }
  }
  const int row = warp.width + 1;
  const double diagonal = std::hypot(1.0, 1.0);
  while (!queue.empty()) {
    const auto [value, n] = queue.top();
    queue.pop();
    if (value > kept[n]) continue;
    const int i = int(n % std::uint32_t(row)), j = int(n / std::uint32_t(row));
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int x = i + di, y = j + dj;
        if ((di == 0 && dj == 0) || x < 0 || y < 0 || x > warp.width || y > warp.height) continue;
        const std::size_t m = warp.node_index(x, y);
        const double largest = std::max(d[n], d[m]);
        const double length = di != 0 && dj != 0 ? diagonal : 1.0;
        const double step = largest == 0.0 ? 1.0 : length * kDampingShearTexels / largest;
        const double candidate = value + step;
        if (candidate < kept[m]) {
          lower(m, candidate);
          queue.push({candidate, std::uint32_t(m)});
        }
      }
    }
  }
}

}  // namespace

Damping no_damping(const WarpGrid& warp) {
  Damping d;
  d.limit.assign(warp.du.size(), 1.0);
  d.kept = d.limit;
  d.displacement = displacement_texels(warp);
  return d;
}

bool damp_around(Damping& damping, const WarpGrid& warp, const std::vector<UvBox>& boxes) {
  std::vector<char> marked(damping.limit.size(), 0);
  for (const UvBox& box : boxes) {
    const int i0 = std::max(0, int(std::floor(box.lo.x() * warp.width)) - 1);
    const int i1 = std::min(warp.width, int(std::ceil(box.hi.x() * warp.width)) + 1);
    const int j0 = std::max(0, int(std::floor(box.lo.y() * warp.height)) - 1);
    const int j1 = std::min(warp.height, int(std::ceil(box.hi.y() * warp.height)) + 1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) marked[warp.node_index(i, j)] = 1;
    }
  }
  std::vector<std::uint32_t> lowered;
  for (std::size_t n = 0; n < marked.size(); ++n) {
    double& limit = damping.limit[n];
    if (!marked[n] || limit == 0.0) continue;
    limit = damping.step * limit < kLeastDamping ? 0.0 : damping.step * limit;
    lowered.push_back(std::uint32_t(n));
  }
  lower_kept(warp, damping, lowered);
  return !lowered.empty();
}

Eigen::Vector2d damped_displacement(const WarpGrid& warp, const Damping& damping, std::size_t n) {
  const double k = damping.kept[n];
  if (k == 1.0) return {warp.du[n], warp.dv[n]};  // bit for bit the warp's own displacement
  return {warp.du[n] * k, warp.dv[n] * k};
}

WarpGrid damped_warp(const WarpGrid& warp, const Damping& damping) {
  WarpGrid out = warp;
  for (std::size_t n = 0; n < out.du.size(); ++n) {
    const Eigen::Vector2d d = damped_displacement(warp, damping, n);
    out.du[n] = d.x();
    out.dv[n] = d.y();
  }
  return out;
}

double kept_at(const WarpGrid& warp, const Damping& damping, const Eigen::Vector2d& uv) {
  const WarpGrid::CellPoint c = warp.cell_at(uv);
  const int i = c.i, j = c.j;
  const double s = std::clamp(c.s, 0.0, 1.0), t = std::clamp(c.t, 0.0, 1.0);
  const auto k = [&](int a, int b) { return damping.kept[warp.node_index(i + a, j + b)]; };
  // Equal corners give their value exactly (the weights need not sum to exactly 1).
  if (k(0, 0) == k(1, 0) && k(0, 0) == k(0, 1) && k(0, 0) == k(1, 1)) return k(0, 0);
  return (1 - s) * (1 - t) * k(0, 0) + s * (1 - t) * k(1, 0) + (1 - s) * t * k(0, 1) + s * t * k(1, 1);
}

}  // namespace lm::warp
