// evaluate over a real multi-page atlas (room.glb in four 256² pages, each
// baked by `bake --page K`): every point is read on its own mesh's page, the
// page counts of the command line are checked, the figures stay one per
// layout.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "room_pages.h"
#include "scene/scene_io.h"
#include "warp/warp_grid.h"

namespace lm::test {
namespace {

namespace fs = std::filesystem;

const RoomPages& room() { return room_pages("evaluate-room-pages"); }

std::string scene_and_layout() {
  return std::string(LM_SOURCE_DIR) + "/scenes/real/room.glb " + room().atlas.string();
}

struct CsvPoint {
  Eigen::Vector3d position;
  std::string value;  ///< value0 as written
};

// The points of evaluate's CSV for one layout.
std::vector<CsvPoint> csv_points(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // x,y,z,transition,reference,value0,error0,density0
  std::vector<CsvPoint> points;
  while (std::getline(in, line)) {
    std::vector<std::string> field;
    std::istringstream row(line);
    for (std::string f; std::getline(row, f, ',');) field.push_back(f);
    points.push_back({{std::stod(field[0]), std::stod(field[1]), std::stod(field[2])}, field[5]});
  }
  return points;
}

std::vector<CsvPoint> evaluate_csv(const std::vector<fs::path>& lightmaps, const std::string& more = "") {
  const ToolRun r = run("evaluate", scene_and_layout() + listed(lightmaps) + " --points 3000 --csv - " + more);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return csv_points(r.out);
}

// Constant lightmaps, page k holding k + 1 lux: the value read at a point names its page.
std::vector<fs::path> page_numbers(const fs::path& dir) {
  std::vector<fs::path> maps;
  for (int k = 0; k < room().pages; ++k) {
    maps.push_back(dir / ("number" + std::to_string(k) + ".exr"));
    exr::write_exr(maps.back().string(), Image(256, 256, {"R", "G", "B", "A"}, float(k + 1)));
  }
  return maps;
}

// Whether `p` lies (within `tolerance` metres) on a triangle of a receiver of `layout` on `page`.
bool is_on_page(const scene::Scene& layout, int page, const Eigen::Vector3d& p, double tolerance) {
  for (const scene::Mesh& mesh : layout.meshes) {
    if (mesh.lightmap_page != page || !layout.is_receiver(mesh)) continue;
    const scene::MatrixX3d P = scene::world_positions(mesh);
    if (((P.colwise().minCoeff().transpose().array() - tolerance) > p.array()).any() ||
        ((P.colwise().maxCoeff().transpose().array() + tolerance) < p.array()).any())
      continue;
    for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
      const Eigen::Vector3d a = P.row(mesh.F(t, 0)), b = P.row(mesh.F(t, 1)), c = P.row(mesh.F(t, 2));
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() == 0 || std::abs(n.dot(p - a)) / n.norm() > tolerance) continue;
      // Barycentrics of p's projection, each edge's side measured along n.
      const double wa = (c - b).cross(p - b).dot(n), wb = (a - c).cross(p - c).dot(n), wc = (b - a).cross(p - a).dot(n);
      const double slack = -tolerance * n.norm() * ((b - a).norm() + (c - b).norm() + (a - c).norm());
      if (wa >= slack && wb >= slack && wc >= slack) return true;
    }
  }
  return false;
}

TEST(EvaluatePages, AllPagesGiveOneFigureForTheScene) {
  const ToolRun r = run("evaluate", scene_and_layout() + listed(room().lightmaps) + " --points 4000 --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json layout = nlohmann::json::parse(r.out)["layouts"][0];
  EXPECT_EQ(layout["pages"], 4);
  ASSERT_EQ(layout["lightmaps"].size(), 4u);
  EXPECT_EQ(layout["lightmaps"][3], room().lightmaps[3].string());
  EXPECT_EQ(layout["lightmap"], room().lightmaps[0].string());
  EXPECT_EQ(layout["page_sizes"][2], nlohmann::json({256, 256}));
  EXPECT_EQ(layout["memory"]["texels"], 4 * 256 * 256);
  EXPECT_EQ(layout["all"]["points"], 4000);
  // unwrap laid every page out at 16 texels per metre: 256 texels per m², up to charts rounded to whole texels.
  EXPECT_NEAR(layout["texel_density"]["all"].get<double>(), 256.0, 2.56);
  EXPECT_EQ(layout["far_points"], 0);
}

TEST(EvaluatePages, EachPointIsReadOnThePageOfTheMeshItLiesOn) {
  const fs::path dir = scratch_dir();
  const std::vector<CsvPoint> numbered = evaluate_csv(page_numbers(dir));
  const scene::Scene layout = scene::read_scene(room().atlas.string());
  ASSERT_EQ(layout.atlas.pages, 4);
  std::vector<int> per_page(4, 0);
  for (const CsvPoint& point : numbered) {
    const int page = std::stoi(point.value) - 1;
    ASSERT_TRUE(page >= 0 && page < 4 && point.value == std::to_string(page + 1)) << point.value;
    ++per_page[std::size_t(page)];
    // %.9g positions on a room 10 m across: 1e-5 m holds their rounding.
    EXPECT_TRUE(is_on_page(layout, page, point.position, 1e-5)) << point.position.transpose() << " page " << page;
  }
  for (int k = 0; k < 4; ++k) EXPECT_GT(per_page[std::size_t(k)], 0) << "no point on page " << k;
}

TEST(EvaluatePages, BlackeningOnePageChangesExactlyThePointsOnIt) {
  const fs::path dir = scratch_dir();
  const std::vector<CsvPoint> numbered = evaluate_csv(page_numbers(dir)), baked = evaluate_csv(room().lightmaps);
  ASSERT_EQ(numbered.size(), baked.size());
  for (int k = 0; k < room().pages; ++k) {
    std::vector<fs::path> maps = room().lightmaps;
    maps[std::size_t(k)] = blackened(maps[std::size_t(k)], dir / "black.exr");
    const std::vector<CsvPoint> dark = evaluate_csv(maps);
    ASSERT_EQ(dark.size(), baked.size());
    for (std::size_t i = 0; i < dark.size(); ++i) {
      if (numbered[i].value == std::to_string(k + 1))
        EXPECT_EQ(dark[i].value, "0") << "page " << k << " point " << i;
      else
        EXPECT_EQ(dark[i].value, baked[i].value) << "page " << k << " point " << i;
    }
  }
}

TEST(EvaluatePages, EachPagesWarpMapReadsItsPageAlone) {
  const fs::path dir = scratch_dir();
  // Identity warps on pages 0, 1, 3; on page 2 a smooth bulge (64² cells, 4 texels a side).
  std::vector<fs::path> warps;
  for (int k = 0; k < room().pages; ++k) {
    const warp::WarpGrid grid = k == 2 ? warp::warp_from_function(64, 64, [](const Eigen::Vector2d& p) {
      return Eigen::Vector2d(p.x() + 0.02 * std::sin(M_PI * p.x()) * std::sin(M_PI * p.y()), p.y());
    })
                                       : warp::identity_warp(64, 64);
    warps.push_back(dir / ("warp" + std::to_string(k) + ".exr"));
    exr::write_exr(warps.back().string(), warp::warp_image(grid));
  }
  const std::vector<CsvPoint> numbered = evaluate_csv(page_numbers(dir)), direct = evaluate_csv(room().lightmaps),
                              warped = evaluate_csv(room().lightmaps, listed(warps, "--warp"));
  int on_page2 = 0, changed = 0;
  for (std::size_t i = 0; i < warped.size(); ++i) {
    if (numbered[i].value != "3") {
      EXPECT_EQ(warped[i].value, direct[i].value) << "point " << i;
      continue;
    }
    ++on_page2;
    changed += warped[i].value != direct[i].value;
  }
  // Page 2 holds the room's furniture, lit unevenly: moving its lookup changes most values.
  EXPECT_GT(changed, on_page2 / 2) << changed << " of " << on_page2;
  const ToolRun r = run("evaluate", scene_and_layout() + listed(room().lightmaps) + listed(warps, "--warp") +
                                        " --points 100 --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["layouts"][0]["memory"]["warp_nodes"], 4 * 65 * 65);
}

TEST(EvaluatePages, DensityOnlyComparisonTakesEveryPageAtTheAtlasSize) {
  const ToolRun r = run("evaluate", scene_and_layout() + listed(room().lightmaps) + " --compare " +
                                        room().atlas.string() + " --points 500 --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["layouts"][1]["pages"], 4);
  EXPECT_EQ(doc["layouts"][1]["lightmaps"], nullptr);
  EXPECT_EQ(doc["layouts"][1]["memory"]["texels"], 4 * 256 * 256);
  EXPECT_DOUBLE_EQ(doc["comparison"]["density_ratio_all"].get<double>(), 1.0);
}

TEST(EvaluatePages, FileCountsOtherThanThePagesAreErrorsNamingOptionAndCounts) {
  std::vector<fs::path> three = room().lightmaps;
  three.pop_back();
  const std::string atlas = room().atlas.string();
  ToolRun r = run("evaluate", scene_and_layout() + listed(three));
  expect_one_line_error(r, atlas);
  EXPECT_NE(r.err.find("4 lightmap pages but lightmap names 3 files"), std::string::npos) << r.err;
  r = run("evaluate", scene_and_layout() + listed(room().lightmaps) + " --compare " + atlas + listed(three));
  expect_one_line_error(r, atlas);
  EXPECT_NE(r.err.find("--compare names 3 files"), std::string::npos) << r.err;
  // Known from the command line alone: a command-line mistake.
  r = run("evaluate", scene_and_layout() + listed(room().lightmaps) + " --warp " + room().lightmaps[0].string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--warp: 1 file for 4 lightmaps"), std::string::npos) << r.err;
  r = run("evaluate", scene_and_layout() + listed(room().lightmaps) + " --compare " + atlas + listed(three) +
                          listed({three[0], three[1]}, "--compare-warp"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--compare-warp: 2 files for 3 --compare lightmaps"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lm::test
