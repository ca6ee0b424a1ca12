#include "compose/seams.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <tuple>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <nanoflann.hpp>

#include "core/bilinear.h"

namespace lm::compose {

namespace {

// The welded receiver vertices: world positions and lightmap UVs of every mesh, one array.
struct VertexCloud {
  std::vector<Eigen::Vector3d> position;
  std::vector<Eigen::Vector2d> uv;

  // nanoflann's dataset interface.
  std::size_t kdtree_get_point_count() const { return position.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return position[i][int(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, VertexCloud>, VertexCloud, 3,
                                                   std::size_t>;

std::size_t find_root(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Welded id of every vertex: the smallest index among the vertices it is chained to within `radius`.
std::vector<std::size_t> weld(const VertexCloud& cloud, double radius) {
  std::vector<std::size_t> parent(cloud.position.size());
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  if (cloud.position.empty()) return parent;
  KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  std::vector<std::pair<std::size_t, double>> found;
  for (std::size_t i = 0; i < cloud.position.size(); ++i) {
    found.clear();
    tree.radiusSearch(cloud.position[i].data(), radius * radius, found, nanoflann::SearchParams());
    for (const auto& [j, distance] : found) {
      const std::size_t a = find_root(parent, i), b = find_root(parent, j);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = find_root(parent, i);
  return parent;
}

// A triangle edge between vertices `from` and `to`, oriented so that weld[from] < weld[to].
struct EdgeRecord {
  std::size_t key_from, key_to;
  std::size_t from, to;
  std::size_t triangle;
};

// A bilinear lookup minus another, as up to 8 (texel, weight) terms.
struct Sample {
  int count = 0;
  std::array<std::size_t, 8> texel{};
  std::array<double, 8> weight{};

  void add(std::size_t t, double w) {
    if (w == 0.0) return;
    for (int k = 0; k < count; ++k)
      if (texel[std::size_t(k)] == t) {
        weight[std::size_t(k)] += w;
        return;
      }
    texel[std::size_t(count)] = t;
    weight[std::size_t(count++)] = w;
  }
};

void add_footprint(Sample& sample, const Image& image, const Eigen::Vector2d& uv, double sign) {
  const BilinearFootprint f = bilinear_footprint(image.width, image.height, uv.x(), uv.y());
  sample.add(image.offset(f.x0, f.y0), sign * (1 - f.tx) * (1 - f.ty));
  sample.add(image.offset(f.x1, f.y0), sign * f.tx * (1 - f.ty));
  sample.add(image.offset(f.x0, f.y1), sign * (1 - f.tx) * f.ty);
  sample.add(image.offset(f.x1, f.y1), sign * f.tx * f.ty);
}

// Points along every seam, at most `step_texels` apart, as (bilerp_a − bilerp_b) terms.
std::vector<Sample> seam_samples(const Image& image, const std::vector<SeamEdge>& seams, double step_texels) {
  const Eigen::Vector2d texels(image.width, image.height);
  std::vector<Sample> samples;
  for (const SeamEdge& seam : seams) {
    const double length = std::max((seam.a1 - seam.a0).cwiseProduct(texels).norm(),
                                   (seam.b1 - seam.b0).cwiseProduct(texels).norm());
    const int n = std::max(2, int(std::ceil(length / step_texels)) + 1);
    for (int k = 0; k < n; ++k) {
      const double t = double(k) / (n - 1);
      Sample sample;
      add_footprint(sample, image, seam.a0 + t * (seam.a1 - seam.a0), 1.0);
      add_footprint(sample, image, seam.b0 + t * (seam.b1 - seam.b0), -1.0);
      const bool is_trivial = std::all_of(sample.weight.begin(), sample.weight.begin() + sample.count,
                                          [](double w) { return std::abs(w) < 1e-12; });
      if (!is_trivial) samples.push_back(sample);
    }
  }
  return samples;
}

// The warp bends a seam edge into quadratic arcs, one per cell it crosses; a
// piece spanning (ds, dt) of its cell leaves its chord by ds·dt/4 of the
// cell's twist (the corners' departure from a parallelogram), so quarter
// texels keep the chords within 1/64 of a one-texel cell's twist.
constexpr double kWarpedPieceTexels = 0.25;

double residual(const Sample& sample, const Texels<float>& x) {
  double r = 0.0;
  for (int k = 0; k < sample.count; ++k) r += sample.weight[std::size_t(k)] * x[sample.texel[std::size_t(k)]];
  return r;
}

}  // namespace

std::vector<SeamEdge> through_warp(const std::vector<SeamEdge>& seams, const warp::WarpGrid& warp, int width,
                                   int height) {
  const Eigen::Vector2d texels(width, height);
  std::vector<SeamEdge> pieces;
  for (const SeamEdge& seam : seams) {
    auto longer_side = [&](double t0, double t1) {
      auto side = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
        return (warp.map(p + t1 * (q - p)) - warp.map(p + t0 * (q - p))).cwiseProduct(texels).norm();
      };
      return std::max(side(seam.a0, seam.a1), side(seam.b0, seam.b1));
    };
    // Eight chords measure the curved edge closely enough to choose an even step.
    double length = 0;
    for (int k = 0; k < 8; ++k) length += longer_side(k / 8.0, (k + 1) / 8.0);
    const int n = std::max(1, int(std::ceil(length / kWarpedPieceTexels)));
    for (int k = 0; k < n; ++k) {
      const double t0 = double(k) / n, t1 = double(k + 1) / n;
      SeamEdge piece = seam;
      piece.a0 = warp.map(seam.a0 + t0 * (seam.a1 - seam.a0));
      piece.a1 = warp.map(seam.a0 + t1 * (seam.a1 - seam.a0));
      piece.b0 = warp.map(seam.b0 + t0 * (seam.b1 - seam.b0));
      piece.b1 = warp.map(seam.b0 + t1 * (seam.b1 - seam.b0));
      pieces.push_back(piece);
    }
  }
  return pieces;
}

bool is_blended(const SeamEdge& seam, const SeamSearch& search) {
  return seam.crease_deg <= search.max_crease_deg + 1e-9;
}

std::vector<SeamEdge> find_seams(const scene::Scene& scene, const SeamSearch& search) {
  VertexCloud cloud;
  std::vector<std::array<std::size_t, 3>> triangles;
  for (const scene::Mesh& mesh : scene.meshes) {
    if (!scene.is_in_lightmap(mesh)) continue;
    const std::size_t base = cloud.position.size();
    const scene::MatrixX3d world = scene::world_positions(mesh);
    for (Eigen::Index v = 0; v < world.rows(); ++v) {
      cloud.position.emplace_back(world.row(v).transpose());
      cloud.uv.emplace_back(mesh.UV1.row(v).transpose());
    }
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
      triangles.push_back({base + std::size_t(mesh.F(f, 0)), base + std::size_t(mesh.F(f, 1)),
                           base + std::size_t(mesh.F(f, 2))});
  }
  if (cloud.position.empty()) return {};
  Eigen::Vector3d lo = cloud.position[0], hi = cloud.position[0];
  for (const Eigen::Vector3d& p : cloud.position) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const std::vector<std::size_t> id = weld(cloud, std::max(search.weld_tolerance * (hi - lo).norm(), 1e-12));

  std::vector<Eigen::Vector3d> normal;  // unnormalised is enough for the angle; orientation does not matter
  std::vector<EdgeRecord> edges;
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const auto& t = triangles[f];
    normal.push_back((cloud.position[t[1]] - cloud.position[t[0]]).cross(cloud.position[t[2]] - cloud.position[t[0]]));
    for (int k = 0; k < 3; ++k) {
      std::size_t from = t[std::size_t(k)], to = t[std::size_t((k + 1) % 3)];
      if (id[from] == id[to]) continue;  // degenerate in world space
      if (id[from] > id[to]) std::swap(from, to);
      edges.push_back({id[from], id[to], from, to, f});
    }
  }
  // Faces meeting at an edge are consistently oriented when they traverse it in opposite directions;
  // the crease angle is then the angle between their normals (0 for a flat continuation).
  auto crease_deg = [&](const EdgeRecord& a, const EdgeRecord& b) {
    const Eigen::Vector3d &na = normal[a.triangle], &nb = normal[b.triangle];
    const double length = na.norm() * nb.norm();
    if (length == 0.0) return 0.0;
    return std::acos(std::clamp(na.dot(nb) / length, -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
  };
  std::sort(edges.begin(), edges.end(), [](const EdgeRecord& a, const EdgeRecord& b) {
    return std::tie(a.key_from, a.key_to, a.from, a.to) < std::tie(b.key_from, b.key_to, b.from, b.to);
  });

  constexpr double kSameUv = 1e-9;
  std::vector<SeamEdge> seams;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].key_from == edges[i].key_from && edges[j].key_to == edges[i].key_to) ++j;
    if (j - i == 2) {
      const EdgeRecord &a = edges[i], &b = edges[i + 1];
      const SeamEdge seam{cloud.uv[a.from], cloud.uv[a.to], cloud.uv[b.from], cloud.uv[b.to], crease_deg(a, b)};
      const bool is_split = (seam.a0 - seam.b0).norm() > kSameUv || (seam.a1 - seam.b1).norm() > kSameUv;
      if (is_split && is_blended(seam, search)) seams.push_back(seam);
    }
    i = j;
  }
  return seams;
}

double seam_mismatch(const Image& lightmap, const std::vector<SeamEdge>& seams, double step_texels) {
  const std::vector<Sample> samples = seam_samples(lightmap, seams, step_texels);
  const int alpha = lightmap.channel_index("A");
  double worst = 0.0;
  for (std::size_t c = 0; c < lightmap.channels.size(); ++c)
    if (int(c) != alpha)
      for (const Sample& s : samples) worst = std::max(worst, std::abs(residual(s, lightmap.channels[c].texels)));
  return worst;
}

SeamBlend blend_seams(const Image& lightmap, const std::vector<SeamEdge>& seams, const SeamOptions& options) {
  SeamBlend result{lightmap, {}};
  const std::vector<Sample> samples = seam_samples(lightmap, seams, options.step_texels);
  const Texels<float>& alpha = lightmap.channel("A").texels;
  const int a = lightmap.channel_index("A");

  // The unknowns: every texel of a footprint.
  std::vector<std::size_t> texels;
  for (const Sample& s : samples) texels.insert(texels.end(), s.texel.begin(), s.texel.begin() + s.count);
  std::sort(texels.begin(), texels.end());
  texels.erase(std::unique(texels.begin(), texels.end()), texels.end());
  result.report = {seams.size(), samples.size(), texels.size(), 0.0, 0.0};
  if (samples.empty()) return result;

  // C: one row per sample, bilerp_a − bilerp_b over the unknowns. Normal equations of
  // |C (x0 + d)|² + Σ λ_i d_i²:  (CᵀC + Λ) d = −Cᵀ C x0.
  std::vector<Eigen::Triplet<double>> entries;
  for (std::size_t s = 0; s < samples.size(); ++s)
    for (int k = 0; k < samples[s].count; ++k) {
      const auto it = std::lower_bound(texels.begin(), texels.end(), samples[s].texel[std::size_t(k)]);
      entries.emplace_back(int(s), int(it - texels.begin()), samples[s].weight[std::size_t(k)]);
    }
  Eigen::SparseMatrix<double> C(Eigen::Index(samples.size()), Eigen::Index(texels.size()));
  C.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseMatrix<double> normal = C.transpose() * C;
  for (std::size_t i = 0; i < texels.size(); ++i)
    normal.coeffRef(Eigen::Index(i), Eigen::Index(i)) +=
        alpha[texels[i]] > 0.0f ? options.chart_weight : options.gutter_weight;
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> solver;
  solver.setMaxIterations(options.iterations);
  solver.setTolerance(options.tolerance);
  solver.compute(normal);

  for (std::size_t c = 0; c < lightmap.channels.size(); ++c) {
    if (int(c) == a) continue;
    Texels<float>& x = result.image.channels[c].texels;
    Eigen::VectorXd x0(Eigen::Index(texels.size()));
    for (std::size_t i = 0; i < texels.size(); ++i) x0[Eigen::Index(i)] = x[texels[i]];
    const Eigen::VectorXd r0 = C * x0;
    result.report.mismatch_before = std::max(result.report.mismatch_before, r0.cwiseAbs().maxCoeff());
    const Eigen::VectorXd change = solver.solve(-(C.transpose() * r0));
    for (std::size_t i = 0; i < texels.size(); ++i) x[texels[i]] = float(x0[Eigen::Index(i)] + change[Eigen::Index(i)]);
    for (const Sample& s : samples)
      result.report.mismatch_after = std::max(result.report.mismatch_after, std::abs(residual(s, x)));
  }
  return result;
}

}  // namespace lm::compose
