// Texel validity: a sample point that sees back faces in most directions
// lies inside geometry (a wall pushed into the floor, the floor under a box
// standing on it), where no light arrives. Such a point is not integrated:
// it counts as irradiance 0 in its texel's mean over the footprint. A
// texel none of whose K×K points is valid tries a finer grid over its
// footprint (libs/bake/bake.cpp), so a texel across the foot of a wall
// keeps its visible part's light weighted by that part's area, and a texel
// wholly inside geometry stays black: no light under a box, and no
// neighbour's light spread across a wall into it (cf. the invalid texels
// of Unity's and Bakery's bakers, which fill them from neighbours instead).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "bake/geometry.h"
#include "bake/rasterize.h"
#include "trace/trace_scene.h"

namespace lm::bake {

struct ValidityOptions {
  int rays = 16;                     ///< closest-hit rays per sample point (0 = every point is valid)
  double backface_fraction = 0.5;    ///< invalid when more than this fraction hits back faces
  bool skip_unreachable = true;      ///< no rays where BackFaceReach decides the answer
};

/// Where a ray can hit the back of a single-sided triangle at all, found
/// once per scene, so that the validity test traces nothing where none can
/// (the open floor of most scenes). Two kinds of single-sided surface:
/// - a closed mesh component (every edge, by position, used once in each
///   direction) of positive volume: a ray from outside its bounding box
///   enters the solid before it can leave it, so its first hit there is a
///   front face; only origins in that box can hit its back;
/// - any other single-sided triangle: only an origin behind its plane can
///   hit its back.
/// And the converse, where every ray must hit a back face: an origin behind
/// every face plane of a closed single-sided component lies inside it (in
/// its kernel), so each ray leaves it through a back face, unless it hits
/// something inside first; that cannot happen when the box of every other
/// triangle touching the component's box lies below the origin's tangent
/// plane (the floor under a box), as the rays go above it.
/// Within half a ray offset of a plane or box counts as behind or inside
/// (float rounding of vertices and origins is ~100× smaller). Assumes closed
/// components do not pass through themselves. Too many distinct planes or
/// boxes (kMostPlanes, kMostBoxes) turn it off: then every origin may, and
/// none is known enclosed; so do more than kMostTriangles triangles, whose
/// edges it would sort (~3 µs a triangle here, as much as flattening them).
class BackFaceReach {
 public:
  struct Plane { Vector3d normal; double offset; };  ///< n·x = offset
  static constexpr std::size_t kMostPlanes = 64, kMostBoxes = 256, kMostTriangles = 1 << 15;

  BackFaceReach() = default;
  BackFaceReach(const Geometry& geometry, double ray_offset);

  /// Whether some ray from `origin` (metres) may hit a single-sided triangle's back.
  bool is_possible_from(const Vector3d& origin) const;
  /// Whether every ray from `origin` into the hemisphere of `ng` hits a single-sided triangle's back.
  bool is_certain_from(const Vector3d& origin, const Vector3d& ng) const;

 private:
  struct Solid {
    int root;                  ///< its first triangle
    Vector3d lower, upper;     ///< its box
    std::vector<Plane> faces;  ///< its face planes; empty when unknown (too many, or double-sided faces)
    /// The box of the other triangles touching its box (empty when none).
    Vector3d others_lower{Vector3d::Constant(INFINITY)}, others_upper{Vector3d::Constant(-INFINITY)};
  };
  std::vector<Plane> planes_;
  std::vector<Solid> solids_;
  double margin_ = 0.0;
  bool everywhere_ = true;
};

/// True unless more than `backface_fraction` of `rays` cosine-distributed
/// rays about the geometric normal hit the back of a single-sided triangle;
/// decided without a ray where `reach` says none can hit a back face, or
/// every one must (when `skip_unreachable`). `key` seeds the directions; adds the rays traced
/// to `rays_traced`.
bool is_valid_point(const lm::trace::TraceScene& scene, const Geometry& geometry, const BackFaceReach& reach,
                    const SurfacePoint& point, const ValidityOptions& options, std::uint64_t seed,
                    std::uint64_t key, std::uint64_t& rays_traced);

}  // namespace lm::bake
