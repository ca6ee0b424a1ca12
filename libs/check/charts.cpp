#include "check/charts.h"

#include <algorithm>
#include <cstdint>
#include <numeric>

#include <tbb/parallel_sort.h>

namespace lm::check {
namespace {

int find_root(std::vector<int>& parent, int x) {
  while (parent[std::size_t(x)] != x) {
    parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];
    x = parent[std::size_t(x)];
  }
  return x;
}

}  // namespace

std::vector<int> connected_charts(const IndexMatrix& F, Eigen::Index vertex_count) {
  std::vector<int> parent(static_cast<std::size_t>(vertex_count));
  std::iota(parent.begin(), parent.end(), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int r0 = find_root(parent, F(f, 0));
    for (int k = 1; k < 3; ++k) {
      const int rk = find_root(parent, F(f, k));
      if (rk != r0) parent[std::size_t(rk)] = r0;
    }
  }
  std::vector<int> label(static_cast<std::size_t>(vertex_count), -1);
  std::vector<int> charts(std::size_t(F.rows()));
  int next = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    int& l = label[std::size_t(find_root(parent, F(f, 0)))];
    if (l < 0) l = next++;
    charts[std::size_t(f)] = l;
  }
  return charts;
}

int chart_count(const std::vector<int>& charts) {
  int n = 0;
  for (int c : charts) n = std::max(n, c + 1);
  return n;
}

std::vector<char> chart_boundary_triangles(const IndexMatrix& F, const std::vector<int>& charts) {
  struct HalfEdge {
    std::uint64_t key;  // (min vertex, max vertex)
    std::uint32_t face;
  };
  std::vector<HalfEdge> edges(std::size_t(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const auto a = std::uint32_t(F(f, k));
      const auto b = std::uint32_t(F(f, (k + 1) % 3));
      edges[std::size_t(f) * 3 + std::size_t(k)] =
          HalfEdge{(std::uint64_t(std::min(a, b)) << 32) | std::max(a, b), std::uint32_t(f)};
    }
  }
  tbb::parallel_sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.key != y.key ? x.key < y.key : x.face < y.face;
  });
  std::vector<char> boundary(std::size_t(F.rows()), 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    const bool interior = j - i == 2 && charts[edges[i].face] == charts[edges[i + 1].face];
    if (!interior) {
      for (std::size_t k = i; k < j; ++k) boundary[edges[k].face] = 1;
    }
    i = j;
  }
  return boundary;
}

}  // namespace lm::check
