#include "evaluate/evaluate.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "evaluate/report.h"
#include "core/error.h"
#include "evaluate/test_scenes.h"

namespace lm::evaluate {
namespace {

// Blockers are emitters facing up, away from the plane below: they occlude but
// are no receivers (so only the plane is sampled) and light nothing beneath them.
const Vector3d kBlockerGlow(1, 1, 1);

// A point light 1.5 m above the middle of a 2 m × 2 m plane x, y ∈ [−1, 1]: a
// smooth field with a closed form, E = I·h/d³.
constexpr double kCandela = 100.0, kHeight = 1.5;
double field(double x, double y) { return test::point_irradiance(kCandela, 0.0, 0.0, kHeight, x, y); }

lm::scene::Scene lit_plane(int grid = 1) {
  lm::scene::Scene scene;
  test::add_rectangle(scene, -1, 1, -1, 1, grid);
  test::add_point_light(scene, Vector3d(0, 0, kHeight), kCandela);
  return scene;
}

// A size × size map of the plane whose texel at UV centre (u, v) holds f at world
// (2u − 1, 2v − 1): what a perfect baker writes.
Image baked(int size, const std::function<double(double, double)>& f) {
  Image image(size, size, lightmap_channels(), 1.0f);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float e = float(f(2 * texel_center_u(x, size) - 1, 2 * texel_center_v(y, size) - 1));
      for (int c = 0; c < 3; ++c) image.at(c, x, y) = e;
    }
  }
  return image;
}

LayoutInput layout(const lm::scene::Scene& mesh, const Image* map, int size) {
  LayoutInput in;
  in.mesh = &mesh;
  in.mesh_path = "mesh.gltf";
  in.pages = {PageInput{map, "lm.exr", {size, size, nullptr}}};
  return in;
}

TEST(Evaluate, SmoothFieldBakedAtHighResolutionHasNearZeroError) {
  const lm::scene::Scene scene = lit_plane();
  // The layout mesh is the same plane refined 5 × 5: the points must be found on it all the same.
  const lm::scene::Scene mesh = lit_plane(5);
  const Image map = baked(512, field);
  EvaluateOptions options;
  options.points = 4000;
  const Evaluation ev = evaluate(scene, "scene.gltf", {layout(mesh, &map, 512)}, options);
  const LayoutResult& r = ev.layouts[0];
  EXPECT_EQ(r.all.count, 4000);
  EXPECT_EQ(ev.transition_count, 0);
  EXPECT_LT(r.max_distance, 1e-12);
  // Bilinear error ≤ Δ²/8·(|Exx| + |Eyy|) ≈ 2e-4 lx inside (Δ = 2/512 m, E'' ≤ 3I/h⁴), and
  // ≤ |∇E|·Δ/2 ≈ 0.05 lx in the half-texel border strip where the lookup clamps.
  EXPECT_LT(r.all.rmse, 0.01);
  EXPECT_LT(r.all.relative_rmse, 2e-4);
  EXPECT_LT(r.all.p99, 0.01);
  EXPECT_GT(r.all.mean_reference, 20.0);
}

TEST(Evaluate, ConstantOffsetMapHasThatError) {
  const lm::scene::Scene scene = lit_plane();
  const Image map = baked(512, [](double x, double y) { return field(x, y) + 3.0; });
  EvaluateOptions options;
  options.points = 2000;
  const LayoutResult r = evaluate(scene, "scene.gltf", {layout(scene, &map, 512)}, options).layouts[0];
  // 3 lx everywhere, up to the interpolation error bounded above (0.05 lx at most).
  EXPECT_NEAR(r.all.rmse, 3.0, 0.01);
  EXPECT_NEAR(r.all.mean_abs, 3.0, 0.01);
  EXPECT_NEAR(r.all.p99, 3.0, 0.05);
}

TEST(Evaluate, ShiftedMapErrorMatchesTheAnalyticPrediction) {
  // Each texel holds E 5 cm further along +x: the lookup at p returns ≈ E(p + δ),
  // so RMSE² = (1/A)∫(E(p + δ) − E(p))² dA, integrated here by the midpoint rule.
  constexpr double kShift = 0.05;
  const lm::scene::Scene scene = lit_plane();
  const Image map = baked(512, [](double x, double y) { return field(x + kShift, y); });
  EvaluateOptions options;
  options.points = 20000;
  const LayoutResult r = evaluate(scene, "scene.gltf", {layout(scene, &map, 512)}, options).layouts[0];
  constexpr int kCells = 800;
  double squared = 0, absolute = 0;
  for (int j = 0; j < kCells; ++j) {
    for (int i = 0; i < kCells; ++i) {
      const double x = -1 + (i + 0.5) * 2.0 / kCells, y = -1 + (j + 0.5) * 2.0 / kCells;
      const double e = field(x + kShift, y) - field(x, y);
      squared += e * e;
      absolute += std::abs(e);
    }
  }
  const double rmse = std::sqrt(squared / (kCells * kCells)), mae = absolute / (kCells * kCells);
  // 20000 stratified points integrate the squared error to well under 1 %.
  EXPECT_NEAR(r.all.rmse, rmse, 0.01 * rmse);
  EXPECT_NEAR(r.all.mean_abs, mae, 0.01 * mae);
  EXPECT_GT(rmse, 0.5);  // the shift is large enough to matter (E ≈ 20–44 lx)
}

// A hard shadow edge on x = 0 (light from straight above, blocker over x < 0),
// transition radius 0.1 m, so the transition points are exactly |x| < 0.1.
lm::scene::Scene shadow_edge_scene() {
  lm::scene::Scene scene;
  test::add_rectangle(scene, -1, 1, -1, 1);
  test::add_emissive_quad(scene, -5, 0, -5, 5, 1.0, /*down=*/false, kBlockerGlow);
  test::add_directional_light(scene, Vector3d(0, 0, -1), 1000.0);
  return scene;
}

// The same plane with the strip |x| < 0.2 (0.4 m × 2 m) given u ∈ [0.25, 0.75].
lm::scene::Scene edge_weighted_layout() {
  lm::scene::Scene scene;
  const double xs[] = {-1, -0.2, 0.2, 1}, us[] = {0, 0.25, 0.75, 1};
  std::vector<Vector3d> V;
  std::vector<Vector2d> UV;
  std::vector<Eigen::Vector3i> F;
  for (int i = 0; i < 4; ++i) {
    for (double y : {-1.0, 1.0}) {
      V.emplace_back(xs[i], y, 0.0);
      UV.emplace_back(us[i], (y + 1) / 2);
    }
  }
  for (int i = 0; i < 3; ++i) {
    F.emplace_back(2 * i, 2 * i + 2, 2 * i + 3);
    F.emplace_back(2 * i, 2 * i + 3, 2 * i + 1);
  }
  test::add_mesh(scene, V, F, UV);
  return scene;
}

TEST(Evaluate, DensityRatioOfTwoLayoutsAtTheShadowEdgeIsExact) {
  const lm::scene::Scene scene = shadow_edge_scene();
  const lm::scene::Scene weighted = edge_weighted_layout();
  EvaluateOptions options;
  options.points = 4000;
  options.reference.transition_radius = 0.1;
  const Evaluation ev =
      evaluate(scene, "scene.gltf", {layout(weighted, nullptr, 64), layout(scene, nullptr, 64)}, options);
  // 4096 texels over 4 m² uniformly; the strip holds half the map on 0.8 m².
  EXPECT_NEAR(ev.layouts[1].density_all, 1024.0, 1e-9);
  EXPECT_NEAR(ev.layouts[1].density_transition, 1024.0, 1e-9);
  EXPECT_NEAR(ev.layouts[0].density_transition, 2560.0, 1e-9);
  const Comparison c = compare(ev.layouts[0], ev.layouts[1]);
  EXPECT_NEAR(c.density_transition, 2.5, 1e-12);
  // Overall the weighted layout spends the same texels on the same area.
  EXPECT_NEAR(c.density_all, 1.0, 0.01);
  EXPECT_FALSE(ev.layouts[0].has_errors);
  EXPECT_TRUE(std::isnan(c.rmse_all));
  EXPECT_NEAR(ev.transition_count, 400, 5);  // |x| < 0.1 is 10 % of the plane
}

TEST(Evaluate, HardShadowErrorSitsAtTheTransition) {
  // A baked map of the exact hard shadow: the error is the bilinear blur of the
  // step, which lives within a texel of the edge, inside the transition strip.
  const lm::scene::Scene scene = shadow_edge_scene();
  const Image map = baked(64, [](double x, double) { return x < 0 ? 0.0 : 1000.0; });
  EvaluateOptions options;
  options.points = 4000;
  options.reference.transition_radius = 0.1;
  const LayoutResult r = evaluate(scene, "scene.gltf", {layout(scene, &map, 64)}, options).layouts[0];
  EXPECT_EQ(r.elsewhere.rmse, 0.0);
  EXPECT_GT(r.transition.rmse, 100.0);
  // Between the texel centres ±Δ/2 either side of the edge the lookup ramps
  // linearly from 0 to 1000 lx, so the error grows linearly from 0 to 500 lx
  // over each half: mean square 500²/3 over a width Δ of the 0.2 m strip.
  const double strip = 0.2, texel = 2.0 / 64;
  const double predicted = 500.0 / std::sqrt(3.0) * std::sqrt(texel / strip);
  EXPECT_NEAR(r.transition.rmse, predicted, 0.08 * predicted);
}

TEST(Evaluate, WorstPointsAreTheLargestErrorsAndReadTheBadTexel) {
  const lm::scene::Scene scene = lit_plane();
  Image map = baked(64, field);
  constexpr int kBadX = 20, kBadY = 41;
  constexpr float kBad = 100.0f;
  for (int c = 0; c < 3; ++c) map.at(c, kBadX, kBadY) += kBad;
  EvaluateOptions options;
  options.points = 4000;
  options.worst = 3;
  const Evaluation ev = evaluate(scene, "scene.gltf", {layout(scene, &map, 64)}, options);
  const LayoutResult& r = ev.layouts[0];
  ASSERT_EQ(r.worst.size(), 3u);
  std::vector<double> errors;
  for (std::size_t i = 0; i < r.value.size(); ++i) errors.push_back(point_error(r.value[i], ev.reference[i]));
  EXPECT_EQ(r.worst[0].error, *std::max_element(errors.begin(), errors.end()));
  for (std::size_t k = 0; k < r.worst.size(); ++k) {
    const WorstPoint& w = r.worst[k];
    EXPECT_EQ(w.error, errors[std::size_t(w.point)]);
    if (k > 0) {
      EXPECT_LE(w.error, r.worst[k - 1].error);
    }
    // Each of the worst points blends the bad texel: its error is kBad times that texel's weight,
    // up to the bilinear error of the field at 64² (under 0.05 lx, see above).
    const auto bad = std::find_if(w.texels.begin(), w.texels.end(),
                                  [](const TexelRead& t) { return t.x == kBadX && t.y == kBadY; });
    ASSERT_NE(bad, w.texels.end()) << k;
    EXPECT_NEAR(w.error, kBad * bad->weight, 0.05) << k;
  }
  options.worst = 0;
  EXPECT_TRUE(evaluate(scene, "scene.gltf", {layout(scene, &map, 64)}, options).layouts[0].worst.empty());
}

TEST(Evaluate, SameResultsAtOneAndTwoThreads) {
  lm::scene::Scene scene = shadow_edge_scene();
  test::add_emissive_quad(scene, -0.3, 0.3, -0.3, 0.3, 2.0, true, Vector3d(500, 400, 300));
  const Image map = baked(32, [](double x, double y) { return 100 + x * y; });
  EvaluateOptions options;
  options.points = 500;
  options.reference.area_samples = 16;
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    return evaluate(scene, "scene.gltf", {layout(scene, &map, 32)}, options);
  };
  const Evaluation one = run(1), two = run(2);
  EXPECT_EQ(one.reference, two.reference);
  EXPECT_EQ(one.is_transition, two.is_transition);
  EXPECT_EQ(format_json(one), format_json(two));
}

// The plane as a layout of two pages: x < 0 on page 0, x > 0 on page 1, each over the whole of its page.
lm::scene::Scene two_page_plane() {
  lm::scene::Scene scene;
  test::add_rectangle(scene, -1, 0, -1, 1, 2);
  test::add_rectangle(scene, 0, 1, -1, 1, 2);
  scene.meshes[1].lightmap_page = 1;
  scene.atlas.pages = 2;
  return scene;
}

// A size × size map of the half x0 ≤ x ≤ x0 + 1 of the plane: a perfect baker's page.
Image baked_half(int size, double x0) {
  return baked(size, [x0](double x, double y) { return field(x0 + (x + 1) / 2, y); });
}

TEST(Evaluate, EachPointIsReadOnItsMeshsPageAtThatPagesSize) {
  const lm::scene::Scene scene = lit_plane(), layout_mesh = two_page_plane();
  const Image left = baked_half(256, -1), right = baked_half(128, 0);
  LayoutInput pages{&layout_mesh, "pages.gltf", {{&left, "left.exr", {256, 256}}, {&right, "right.exr", {128, 128}}}};
  EvaluateOptions options;
  options.points = 2000;
  const Evaluation ev = evaluate(scene, "scene.gltf", {pages}, options);
  const LayoutResult& r = ev.layouts[0];
  // Bilinear error of the smooth field (as in SmoothFieldBakedAtHighResolutionHasNearZeroError),
  // plus the half-texel clamp along the pages' common edge.
  EXPECT_LT(r.all.rmse, 0.05);
  for (std::size_t i = 0; i < ev.points.size(); ++i) {
    // 256² texels over the left 2 m², 128² over the right.
    const double expected = ev.points[i].position.x() < 0 ? 256.0 * 256.0 / 2 : 128.0 * 128.0 / 2;
    ASSERT_NEAR(r.density[i], expected, 1e-6) << ev.points[i].position.transpose();
  }
  EXPECT_EQ(r.memory.texels, 256u * 256u + 128u * 128u);
  // The pages swapped: every point reads the other half's light.
  std::swap(pages.pages[0], pages.pages[1]);
  EXPECT_GT(evaluate(scene, "scene.gltf", {pages}, options).layouts[0].all.rmse, 1.0);
}

TEST(Evaluate, PagesOtherThanTheAtlasesAreAnErrorNamingTheLayout) {
  const lm::scene::Scene scene = lit_plane(), layout_mesh = two_page_plane();
  const Image left = baked_half(16, -1);
  const LayoutInput one{&layout_mesh, "pages.gltf", {{&left, "left.exr", {16, 16}}}};
  try {
    evaluate(scene, "scene.gltf", {one}, EvaluateOptions{});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "pages.gltf: the atlas has 2 lightmap pages, 1 given to look up");
  }
  const LayoutInput half{&layout_mesh, "pages.gltf", {{&left, "left.exr", {16, 16}}, {nullptr, "", {16, 16}}}};
  EXPECT_THROW(evaluate(scene, "scene.gltf", {half}, EvaluateOptions{}), Error);
}

TEST(Evaluate, LightmapWithoutRgbIsAnErrorNamingIt) {
  const lm::scene::Scene scene = lit_plane();
  const Image map(8, 8, {"Y"}, 1.0f);
  LayoutInput in = layout(scene, &map, 8);
  in.pages[0].lightmap_path = "grey.exr";
  try {
    evaluate(scene, "scene.gltf", {in}, EvaluateOptions{});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "grey.exr: missing channel R");
  }
}

}  // namespace
}  // namespace lm::evaluate
