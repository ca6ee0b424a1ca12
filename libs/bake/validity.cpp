#include "bake/validity.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>
#include <vector>

#include "bake/sampling.h"
#include "core/random.h"

namespace lm::bake {

namespace {

// Cosine-distributed directions in a local frame (z = normal), stratified by
// the (0,2) sequence; each point turns the set by its own random angle.
const std::vector<Vector3d>& local_directions(int count) {
  thread_local std::vector<Vector3d> directions;
  if (int(directions.size()) != count) {
    directions.clear();
    for (int i = 0; i < count; ++i) directions.push_back(cosine_direction(Vector3d(0, 0, 1), sample_02(std::uint32_t(i), 0, 0)));
  }
  return directions;
}

// An edge of a scene mesh by its corners' positions (meshes split vertices
// at seams, so indices would not meet), the mesh first, so that a box
// standing on a floor whose grid shares its bottom edges stays apart; the
// corners in ascending order, with the direction the triangle runs it.
struct EdgeUse {
  std::array<double, 7> key;
  bool forward;  ///< the triangle runs it from key's first corner to its second
  int triangle;
  bool operator<(const EdgeUse& o) const { return key < o.key; }
};

EdgeUse edge_use(const Geometry& g, int t, int i) {
  const Vector3d& a = g.P[std::size_t(g.F[std::size_t(t)][i])];
  const Vector3d& b = g.P[std::size_t(g.F[std::size_t(t)][(i + 1) % 3])];
  const bool forward = std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
  const Vector3d& lo = forward ? a : b;
  const Vector3d& hi = forward ? b : a;
  return {{double(g.mesh[std::size_t(t)]), lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()}, forward, t};
}

int find_root(std::vector<int>& parent, int t) {
  while (parent[std::size_t(t)] != t) t = parent[std::size_t(t)] = parent[std::size_t(parent[std::size_t(t)])];
  return t;
}

// The mesh components (triangles of one scene mesh joined across shared edges), each with
// whether it is a closed solid: every directed edge used exactly once and
// its reverse once, and a volume above 1e-6 of its bounding box's cube (a
// sheet of two faces back to back encloses nothing). Indexed by root triangle.
struct Components {
  std::vector<int> root;          ///< #F the component's root triangle
  std::vector<char> solid;        ///< by root
  std::vector<Vector3d> lower, upper;  ///< by root: bounding box, metres
};

Components components(const Geometry& g) {
  const auto n = std::size_t(g.triangle_count());
  std::vector<EdgeUse> uses;
  uses.reserve(3 * n);
  for (int t = 0; t < int(n); ++t) {
    for (int i = 0; i < 3; ++i) uses.push_back(edge_use(g, t, i));
  }
  std::sort(uses.begin(), uses.end());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::pair<std::size_t, std::size_t>> groups;  // uses of one edge: [first, last)
  for (std::size_t first = 0; first < uses.size();) {
    std::size_t last = first + 1;
    for (; last < uses.size() && uses[last].key == uses[first].key; ++last) {
      parent[std::size_t(find_root(parent, uses[last].triangle))] = find_root(parent, uses[first].triangle);
    }
    groups.emplace_back(first, last);
    first = last;
  }
  Components c;
  c.solid.assign(n, 1);
  c.lower.assign(n, Vector3d::Constant(INFINITY));
  c.upper.assign(n, Vector3d::Constant(-INFINITY));
  std::vector<double> volume(n, 0.0);
  for (int t = 0; t < int(n); ++t) c.root.push_back(find_root(parent, t));
  // Closed: every edge used exactly twice, once in each direction.
  for (const auto& [first, last] : groups) {
    if (last - first != 2 || uses[first].forward == uses[first + 1].forward) {
      c.solid[std::size_t(c.root[std::size_t(uses[first].triangle)])] = 0;
    }
  }
  for (std::size_t t = 0; t < n; ++t) {
    const auto r = std::size_t(c.root[t]);
    const Vector3d& o = g.P[std::size_t(g.F[r][0])];  // a corner of the component: small numbers
    const Vector3d a = g.P[std::size_t(g.F[t][0])] - o, b = g.P[std::size_t(g.F[t][1])] - o,
                   d = g.P[std::size_t(g.F[t][2])] - o;
    volume[r] += a.dot(b.cross(d)) / 6.0;
    for (const Vector3d& v : {a, b, d}) {
      c.lower[r] = c.lower[r].cwiseMin(v + o);
      c.upper[r] = c.upper[r].cwiseMax(v + o);
    }
  }
  for (std::size_t r = 0; r < n; ++r) {
    const double size = (c.upper[r] - c.lower[r]).norm();
    c.solid[r] = c.solid[r] && volume[r] > 1e-6 * size * size * size;
  }
  return c;
}

using PlaneKey = std::tuple<double, double, double, double>;  // normal, offset: sortable

void sort_unique(std::vector<PlaneKey>& planes) {
  std::sort(planes.begin(), planes.end());
  planes.erase(std::unique(planes.begin(), planes.end()), planes.end());
}

PlaneKey plane_of(const Geometry& g, std::size_t t) {
  const Vector3d& n = g.face_normal[t];
  return {n.x(), n.y(), n.z(), n.dot(g.P[std::size_t(g.F[t][0])])};
}

std::vector<BackFaceReach::Plane> planes_of(std::vector<PlaneKey> keys) {
  sort_unique(keys);
  std::vector<BackFaceReach::Plane> planes;
  for (const PlaneKey& k : keys) planes.push_back({{std::get<0>(k), std::get<1>(k), std::get<2>(k)}, std::get<3>(k)});
  return planes;
}

bool boxes_overlap(const Vector3d& lo0, const Vector3d& hi0, const Vector3d& lo1, const Vector3d& hi1, double margin) {
  return (lo0.array() <= hi1.array() + margin).all() && (lo1.array() <= hi0.array() + margin).all();
}

}  // namespace

BackFaceReach::BackFaceReach(const Geometry& g, double ray_offset) : margin_(0.5 * ray_offset) {
  if (std::size_t(g.triangle_count()) > kMostTriangles) return;
  const Components c = components(g);
  const auto n = std::size_t(g.triangle_count());
  std::vector<PlaneKey> open;
  std::vector<std::vector<PlaneKey>> faces(n);  // by root
  std::vector<char> one_sided(n, 1);         // by root
  for (std::size_t t = 0; t < n; ++t) {
    const auto r = std::size_t(c.root[t]);
    if (c.solid[r]) {
      faces[r].push_back(plane_of(g, t));
      one_sided[r] = one_sided[r] && !g.double_sided[t] && !g.face_normal[t].isZero();
    } else if (!g.double_sided[t] && !g.face_normal[t].isZero()) {  // else never a back face, or never hit
      open.push_back(plane_of(g, t));
    }
  }
  planes_ = planes_of(open);
  for (std::size_t r = 0; r < n; ++r) {
    if (!c.solid[r] || c.root[r] != int(r)) continue;
    Solid s{int(r), c.lower[r], c.upper[r], {}};
    if (one_sided[r]) s.faces = planes_of(faces[r]);
    if (s.faces.size() > kMostPlanes) s.faces.clear();
    solids_.push_back(s);
  }
  everywhere_ = planes_.size() > kMostPlanes || solids_.size() > kMostBoxes;
  if (everywhere_) return;
  for (std::size_t t = 0; t < n; ++t) {
    const Vector3d &a = g.P[std::size_t(g.F[t][0])], &b = g.P[std::size_t(g.F[t][1])], &d = g.P[std::size_t(g.F[t][2])];
    const Vector3d lo = a.cwiseMin(b).cwiseMin(d), hi = a.cwiseMax(b).cwiseMax(d);
    for (Solid& s : solids_) {
      if (s.faces.empty() || c.root[t] == s.root || !boxes_overlap(lo, hi, s.lower, s.upper, margin_)) continue;
      s.others_lower = s.others_lower.cwiseMin(lo);
      s.others_upper = s.others_upper.cwiseMax(hi);
    }
  }
}

bool BackFaceReach::is_possible_from(const Vector3d& origin) const {
  if (everywhere_) return true;
  for (const Plane& p : planes_) {
    if (p.normal.dot(origin) - p.offset < margin_) return true;
  }
  for (const Solid& s : solids_) {
    if ((origin.array() > s.lower.array() - margin_).all() && (origin.array() < s.upper.array() + margin_).all()) {
      return true;
    }
  }
  return false;
}

bool BackFaceReach::is_certain_from(const Vector3d& origin, const Vector3d& ng) const {
  if (everywhere_) return false;
  for (const Solid& s : solids_) {
    if (s.faces.empty()) continue;
    const bool inside = std::all_of(s.faces.begin(), s.faces.end(),
                                    [&](const Plane& p) { return p.normal.dot(origin) - p.offset < -margin_; });
    if (!inside) continue;
    if ((s.others_lower.array() > s.others_upper.array()).any()) return true;  // nothing else there
    // The highest point of the others' box along ng, from its centre and half extent.
    const Vector3d centre = 0.5 * (s.others_lower + s.others_upper), half = 0.5 * (s.others_upper - s.others_lower);
    if (ng.dot(centre - origin) + ng.cwiseAbs().dot(half) < -margin_) return true;
  }
  return false;
}

bool is_valid_point(const lm::trace::TraceScene& scene, const Geometry& geometry, const BackFaceReach& reach,
                    const SurfacePoint& point, const ValidityOptions& options, std::uint64_t seed,
                    std::uint64_t key, std::uint64_t& rays_traced) {
  if (options.rays <= 0) return true;
  // Every direction leaves on the side of ng, so all rays share one origin.
  const Vector3d origin = point.p + scene.ray_offset() * point.ng;
  if (options.skip_unreachable && !reach.is_possible_from(origin)) return true;
  const int limit = int(options.backface_fraction * options.rays);
  if (options.skip_unreachable && reach.is_certain_from(origin, point.ng)) return options.rays <= limit;
  Rng rng(seed ^ 0x76616c6964ull, key);  // its own stream: validity never shifts the lighting samples
  const double angle = 2.0 * M_PI * rng.uniform();
  const double c = std::cos(angle), s = std::sin(angle);
  Vector3d t, b;
  orthonormal_basis(point.ng, t, b);
  const Vector3d tu = c * t + s * b, bu = -s * t + c * b;
  const std::vector<Vector3d>& local = local_directions(options.rays);
  thread_local std::vector<lm::trace::HitRay> rays(64);  // scratch: no allocation per point
  int back = 0;
  // Batches sized so that a batch without back faces decides "valid":
  // after n rays with no back face, the rest cannot exceed the limit.
  for (int begin = 0; begin < options.rays;) {
    const int n = std::min({options.rays - begin, std::max(1, options.rays - limit - back), 64});
    for (int i = 0; i < n; ++i) {
      const Vector3d& d = local[std::size_t(begin + i)];
      rays[std::size_t(i)] = lm::trace::HitRay{};
      rays[std::size_t(i)].ray = lm::trace::occlusion_ray(origin, d.x() * tu + d.y() * bu + d.z() * point.ng,
                                                          std::numeric_limits<double>::infinity());
    }
    scene.intersect(rays.data(), std::size_t(n));
    rays_traced += std::uint64_t(n);
    for (int i = 0; i < n; ++i) {
      const lm::trace::HitRay& r = rays[std::size_t(i)];
      if (!lm::trace::is_hit(r)) continue;
      const auto prim = std::size_t(r.primitive);
      if (!geometry.double_sided[prim] &&
          geometry.face_normal[prim].dot(Vector3d(r.ray.dir_x, r.ray.dir_y, r.ray.dir_z)) > 0.0) {
        ++back;
      }
    }
    begin += n;
    if (back > limit) return false;
    if (back + (options.rays - begin) <= limit) return true;  // the rest cannot tip it
  }
  return back <= limit;
}

}  // namespace lm::bake
