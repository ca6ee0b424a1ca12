#include "bake/validity.h"

#include <cmath>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "bake/bake.h"
#include "bake/test_scenes.h"
#include "core/bilinear.h"

namespace lm::bake {
namespace {

using test::texel_world;

// A floor of side 4·s with a closed box [-s/2, s/2]² × [0, s/2] standing
// on it, lit by a sun at 45° travelling towards +x. With texel size s/16:
// the box hides |x|, |y| < s/2; its shadow covers x ∈ [s/2, s], |y| < s/2.
struct BoxOnFloor {
  lm::scene::Scene scene;
  double s;
  static constexpr int kRes = 64;
  explicit BoxOnFloor(double scale) : s(scale) {
    const int m = test::add_material(scene, Vector3d(0.7, 0.7, 0.7));
    test::add_plane(scene, 4 * s, 0.0, m);
    test::add_box(scene, Vector3d(-s / 2, -s / 2, 0), Vector3d(s / 2, s / 2, s / 2), m, false, false);
    lm::scene::PunctualLight sun;
    sun.type = lm::scene::LightType::Directional;
    sun.intensity = 1000;
    sun.direction = Vector3d(1, 0, -1).normalized();
    scene.lights.push_back(sun);
  }
  // Distance (in texels) by which the texel footprint lies clear of the
  // rectangle [x0, x1] × [y0, y1], negative when it lies inside by that much.
  double clearance(int x, int y, double x0, double x1, double y0, double y1) const {
    const double texel = 4 * s / kRes;
    const double cx = texel_world(x, kRes, 4 * s), cy = texel_world(y, kRes, 4 * s);
    const double dx = std::max(x0 - cx, cx - x1), dy = std::max(y0 - cy, cy - y1);
    const double outside = std::max(dx, dy);
    return (outside - 0.5 * texel) / texel;  // from the footprint's edge, not its centre
  }
};

void expect_no_acne_and_no_leaks(double scale) {
  const BoxOnFloor setup(scale);
  BakeOptions options;
  options.resolution = BoxOnFloor::kRes;
  const BakeResult r = bake(prepare(setup.scene, "t"), options, "t");
  const double lit = 1000 * std::cos(M_PI / 4), s = setup.s;
  int checked_lit = 0, checked_dark = 0;
  for (int y = 0; y < BoxOnFloor::kRes; ++y) {
    for (int x = 0; x < BoxOnFloor::kRes; ++x) {
      const double E = r.lightmap.at(0, x, y);
      const double under_box = setup.clearance(x, y, -s / 2, s / 2, -s / 2, s / 2);
      const double shadow = setup.clearance(x, y, -s / 2, s, -s / 2, s / 2);
      if (shadow > 0.0) {  // clear of box and shadow: fully lit, no acne
        EXPECT_NEAR(E / lit, 1.0, 1e-5) << "scale " << scale << " texel " << x << "," << y;
        ++checked_lit;
      } else if (under_box < -0.5 || (shadow < 0.0 && under_box > 0.0)) {
        // Centre under the box (the footprint then lies wholly under it, the box's
        // sides being on texel edges), or in its shadow: no light leaks in.
        EXPECT_EQ(E, 0.0f) << "scale " << scale << " texel " << x << "," << y;
        ++checked_dark;
      }
    }
  }
  EXPECT_GT(checked_lit, 3000);
  EXPECT_GT(checked_dark, 150);
  EXPECT_GT(r.stats.texels_invalid, 100u);  // the floor under the box sees the box's inside
}

TEST(Validity, BoxOnAFloorLeaksNoLightUnderItAndCastsNoAcne) { expect_no_acne_and_no_leaks(1.0); }
TEST(Validity, MillimetreSceneBakesWithoutAcneOrLeaks) { expect_no_acne_and_no_leaks(1e-3); }
TEST(Validity, TenKilometreSceneBakesWithoutAcneOrLeaks) { expect_no_acne_and_no_leaks(1e4); }

// The box of BoxOnFloor turned by `degrees` about the vertical, so that its
// foot crosses texels at every offset; a point q of the floor lies under it
// when |R⁻¹q| < s/2 on both axes.
struct TurnedBoxOnFloor {
  lm::scene::Scene scene;
  Eigen::Rotation2Dd turn;
  static constexpr double kSide = 1.0;
  static constexpr int kRes = BoxOnFloor::kRes;
  static constexpr double kTexel = 4 * kSide / kRes;
  explicit TurnedBoxOnFloor(double degrees) : scene(BoxOnFloor(kSide).scene), turn(degrees * M_PI / 180) {
    lm::scene::MatrixX3d& V = scene.meshes.back().V;
    for (Eigen::Index i = 0; i < V.rows(); ++i) V.row(i).head<2>() = (turn * Eigen::Vector2d(V.row(i).head<2>())).transpose();
  }
  bool is_under_box(const Eigen::Vector2d& q) const {
    return (turn.inverse() * q).cwiseAbs().maxCoeff() < kSide / 2;
  }
  // The true irradiance near the two sides facing the sun (outward normal
  // against +x): lit outside, 0 under the box; no shadow reaches there.
  double truth(const Eigen::Vector2d& q) const { return is_under_box(q) ? 0.0 : 1000 * std::cos(M_PI / 4); }
  double lookup(const Image& map, const Eigen::Vector2d& q) const {
    return bilinear(map, 0, q.x() / (4 * kSide) + 0.5, q.y() / (4 * kSide) + 0.5);
  }
};

// Squared error of the bilinear lookup of `map`, integrated over a band of
// ±3 texels across the sunlit sides of the box (both the lit floor and the
// floor under the box), 3 texels clear of the corners; m²·lx².
double foot_error(const TurnedBoxOnFloor& setup, const Image& map) {
  const double texel = TurnedBoxOnFloor::kTexel, half = TurnedBoxOnFloor::kSide / 2;
  const int steps = 200;
  double sum = 0.0;
  for (const Eigen::Vector2d& outward : {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, 1),
                                        Eigen::Vector2d(0, -1)}) {
    const Eigen::Vector2d n = setup.turn * outward, t(-n.y(), n.x());
    if (n.x() >= 0) continue;  // a side in the sun's direction casts the shadow
    for (int i = 0; i < steps; ++i) {
      for (int j = 0; j < steps; ++j) {
        const double along = (half - 3 * texel) * (2 * (i + 0.5) / steps - 1);
        const double across = 3 * texel * (2 * (j + 0.5) / steps - 1);
        const Eigen::Vector2d q = half * n + along * t + across * n;
        const double e = setup.lookup(map, q) - setup.truth(q);
        sum += e * e;
      }
    }
  }
  return sum * (2 * (half - 3 * texel) / steps) * (6 * texel / steps);
}

// What a baker sampling each texel at its centre gets at best: the exact
// irradiance there (0 under the box), wherever foot_error reads it.
Image centre_samples(const TurnedBoxOnFloor& setup, const Image& like) {
  Image centres = like;
  for (int y = 0; y < centres.height; ++y) {
    for (int x = 0; x < centres.width; ++x) {
      const Eigen::Vector2d q(texel_world(x, centres.width, 4.0), texel_world(y, centres.height, 4.0));
      for (int c = 0; c < 3; ++c) centres.at(c, x, y) = float(setup.truth(q));
    }
  }
  return centres;
}

TEST(Validity, FootOfABoxReadsAsCloseToTheTruthAsCentreSamplesOfIt) {
  // Between texel centres the lookup blurs the step at the foot whatever the
  // texels hold; light spread from the lit floor under the box adds to it.
  // Turned by 5° to 45°, the foot crosses texels at every offset.
  for (double degrees = 5; degrees <= 45; degrees += 5) {
    const TurnedBoxOnFloor setup(degrees);
    BakeOptions options;
    options.resolution = TurnedBoxOnFloor::kRes;
    const Image baked = bake(prepare(setup.scene, "t"), options, "t").lightmap;
    const double ours = foot_error(setup, baked), reference = foot_error(setup, centre_samples(setup, baked));
    EXPECT_GT(reference, 0.0);
    EXPECT_LE(ours, reference) << degrees << "°: ours / centre samples = " << ours / reference;
  }
}

TEST(Validity, PointUnderABoxIsInvalidAndPointBesideItValid) {
  const BoxOnFloor setup(1.0);
  const BakeScene prepared = prepare(setup.scene, "t");
  std::uint64_t rays = 0;
  SurfacePoint under, beside;
  under.p = {0.1, 0.2, 0};
  beside.p = {0.6, 0.2, 0};
  ValidityOptions traced;
  traced.skip_unreachable = false;
  EXPECT_FALSE(is_valid_point(*prepared.trace, prepared.geometry, prepared.back_faces, under, traced, 0, 1, rays));
  EXPECT_TRUE(is_valid_point(*prepared.trace, prepared.geometry, prepared.back_faces, beside, traced, 0, 2, rays));
  EXPECT_GT(rays, 0u);
  // The same answers without a ray: under the box every ray must hit its
  // inside; beside it none can hit a back face (the box is closed).
  rays = 0;
  EXPECT_FALSE(is_valid_point(*prepared.trace, prepared.geometry, prepared.back_faces, under, {}, 0, 1, rays));
  EXPECT_TRUE(is_valid_point(*prepared.trace, prepared.geometry, prepared.back_faces, beside, {}, 0, 2, rays));
  EXPECT_EQ(rays, 0u);
}

BakeResult bake_scene(const lm::scene::Scene& scene, bool skip_unreachable) {
  BakeOptions options;
  options.resolution = BoxOnFloor::kRes;
  options.supersample = 2;
  options.validity_skips_unreachable = skip_unreachable;
  return bake(prepare(scene, "t"), options, "t");
}

bool same_texels(const Image& a, const Image& b) {
  for (std::size_t c = 0; c < a.channels.size(); ++c) {
    if (a.channels[c].texels != b.channels[c].texels) return false;
  }
  return true;
}

// Drops the two triangles of a box's face whose outward normal is -z (its bottom).
void open_bottom(lm::scene::Mesh& box) {
  std::vector<Eigen::Vector3i> kept;
  for (Eigen::Index f = 0; f < box.F.rows(); ++f) {
    const Vector3d a = box.V.row(box.F(f, 0)), b = box.V.row(box.F(f, 1)), c = box.V.row(box.F(f, 2));
    if ((b - a).cross(c - a).z() >= 0) kept.push_back(box.F.row(f));
  }
  box.F.resize(Eigen::Index(kept.size()), 3);
  for (std::size_t f = 0; f < kept.size(); ++f) box.F.row(Eigen::Index(f)) = kept[f].transpose();
}

TEST(Validity, ShortcutsGiveTheSameTexelsAsTracingEveryRay) {
  // A closed box on a floor (most points skip: nothing can show them a back
  // face, or every ray must hit the box's inside), the same turned by 20°,
  // the box open at the bottom and raised by 5 cm (not a closed solid: the
  // floor under it sees the box's inside through the hole, from outside
  // the box's bounds), the box facing inward (negative volume: not a solid)
  // and the closed box with a double-sided shelf inside it, 2 cm above the
  // floor, that the floor under it sees in most directions (not a back face,
  // so that floor is valid although inside the box).
  BoxOnFloor closed(1.0), open(1.0), inward(1.0), shelf(1.0);
  test::add_quad(shelf.scene, -0.45, 0.45, -0.45, 0.45, 0.02,
                 test::add_material(shelf.scene, Vector3d(0.5, 0.5, 0.5), Vector3d::Zero(), true), false);
  open_bottom(open.scene.meshes.back());
  open.scene.meshes.back().V.col(2).array() += 0.05;
  inward.scene.meshes.pop_back();
  test::add_box(inward.scene, Vector3d(-0.5, -0.5, 0), Vector3d(0.5, 0.5, 0.5), 0, true, false);
  const TurnedBoxOnFloor turned(20);
  std::uint64_t rays_closed = 0, rays_closed_all = 0;
  for (const lm::scene::Scene* scene :
       std::initializer_list<const lm::scene::Scene*>{&closed.scene, &turned.scene, &open.scene, &inward.scene,
                                                      &shelf.scene}) {
    const BakeResult all = bake_scene(*scene, false), skipped = bake_scene(*scene, true);
    EXPECT_TRUE(same_texels(skipped.lightmap, all.lightmap));
    EXPECT_EQ(skipped.stats.texels_invalid, all.stats.texels_invalid);
    EXPECT_LE(skipped.stats.rays_validity, all.stats.rays_validity);
    if (scene == &open.scene) {
      EXPECT_GT(all.stats.texels_invalid, 100u);  // the floor under it does see the inside
    }
    if (scene == &shelf.scene) {
      EXPECT_LT(all.stats.texels_invalid, 100u);  // it does not
    }
    if (scene == &closed.scene) {
      rays_closed = skipped.stats.rays_validity;
      rays_closed_all = all.stats.rays_validity;
    }
  }
  // Left to trace on the closed box: its bottom face (under the floor) and
  // points within half a ray offset of a wall.
  EXPECT_LT(rays_closed * 20, rays_closed_all);
}

TEST(Validity, BoxWhoseBottomEdgesAreAFloorGridsEdgesIsStillASolid) {
  // A floor of 3 × 3 one-metre cells (lines at ±0.5 m), the box's bottom
  // edges lying on grid edges: the two meshes share edges, yet each is
  // closed or open on its own, so the open floor still skips its rays.
  lm::scene::Scene scene;
  const int m = test::add_material(scene, Vector3d(0.7, 0.7, 0.7));
  std::vector<Vector3d> V;
  std::vector<Eigen::Vector2d> UV;
  std::vector<Eigen::Vector3i> F;
  for (int j = 0; j <= 3; ++j) {
    for (int i = 0; i <= 3; ++i) {
      V.emplace_back(i - 1.5, j - 1.5, 0.0);
      UV.emplace_back(i / 3.0, j / 3.0);
    }
  }
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      const int a = j * 4 + i;
      F.emplace_back(a, a + 1, a + 5);
      F.emplace_back(a, a + 5, a + 4);
    }
  }
  test::add_mesh(scene, V, F, UV, m);
  test::add_box(scene, Vector3d(-0.5, -0.5, 0), Vector3d(0.5, 0.5, 0.5), m, false, false);
  lm::scene::PunctualLight light;
  light.position = {1, 1, 2};
  light.intensity = 10;
  scene.lights.push_back(light);
  const BakeResult all = bake_scene(scene, false), skipped = bake_scene(scene, true);
  EXPECT_TRUE(same_texels(skipped.lightmap, all.lightmap));
  EXPECT_GT(all.stats.texels_invalid, 100u);
  EXPECT_EQ(skipped.stats.texels_invalid, all.stats.texels_invalid);
  EXPECT_LT(skipped.stats.rays_validity * 20, all.stats.rays_validity);
}

TEST(Validity, OpenFloorUnderALightTakesNoValidityRays) {
  lm::scene::Scene scene;
  test::add_plane(scene, 2.0, 0.0, test::add_material(scene, Vector3d(0.5, 0.5, 0.5)));
  lm::scene::PunctualLight light;
  light.position = {0, 0, 1};
  light.intensity = 10;
  scene.lights.push_back(light);
  const BakeResult all = bake_scene(scene, false), skipped = bake_scene(scene, true);
  EXPECT_GT(all.stats.rays_validity, 0u);
  EXPECT_EQ(skipped.stats.rays_validity, 0u);
  EXPECT_TRUE(same_texels(skipped.lightmap, all.lightmap));
}

}  // namespace
}  // namespace lm::bake
