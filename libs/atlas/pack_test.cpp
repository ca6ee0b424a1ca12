#include "atlas/pack.h"

#include <cmath>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "atlas/occupancy.h"
#include "atlas/stored_layout.h"
#include "core/error.h"
#include "core/random.h"

namespace lm::atlas {
namespace {

PackOptions options(int resolution, double texels_per_unit = 0) {
  PackOptions o;
  o.resolution = resolution;
  o.padding = 2;
  o.texels_per_unit = texels_per_unit;
  return o;
}

// Random convex quads and triangles of a wide range of sizes (metres).
std::vector<ChartUV> random_charts(int count, double scale) {
  std::vector<ChartUV> charts;
  for (int i = 0; i < count; ++i) {
    Rng rng(3, i);
    ChartUV c;
    const double size = scale * (0.05 + rng.uniform());
    const double aspect = 0.2 + rng.uniform();
    c.uv = {{0, 0}, {size, 0}, {size, size * aspect}, {0.3 * size, size * aspect * 1.3}};
    for (const auto& p : c.uv) c.xyz.emplace_back(p.x(), p.y(), 0);
    c.tri = {{0, 1, 2}, {0, 2, 3}};
    if (i % 3 == 0) c.tri.pop_back();
    charts.push_back(c);
  }
  return charts;
}

// A page tried for a mesh whose last chart does not fit is given back as it
// was: unmark undoes mark, whatever else the atlas holds.
TEST(Occupancy, UnmarkGivesBackExactlyWhatMarkTook) {
  Footprint square;  // 3 x 3 texels
  square.width = square.height = 3;
  square.runs = {{0, 2}, {0, 2}, {0, 2}};
  square.row_start = {0, 1, 2, 3};
  const Shape shape = make_shape(square, 1);
  Occupancy atlas(70);
  atlas.mark(square, 62, 10);  // across a word boundary of its rows
  const long long free_before = atlas.free_texels();
  int hint = 0;
  const int fits_before = atlas.first_fit_in_row(shape, 0, hint);
  atlas.mark(square, 1, 0);
  atlas.mark(square, 60, 20);
  EXPECT_EQ(atlas.free_texels(), free_before - 18);
  atlas.unmark(square, 60, 20);
  atlas.unmark(square, 1, 0);
  EXPECT_EQ(atlas.free_texels(), free_before);
  hint = 0;
  EXPECT_EQ(atlas.first_fit_in_row(shape, 0, hint), fits_before);
  Occupancy reference(70);
  reference.mark(square, 62, 10);
  for (int y = 0; y < 60; ++y) {
    int a = 0, b = 0;
    EXPECT_EQ(atlas.first_fit_in_row(shape, y, a), reference.first_fit_in_row(shape, y, b)) << "row " << y;
  }
}

TEST(Pack, ChartsKeepThePaddingApartAndStayInTheAtlas) {
  std::vector<ChartUV> charts = random_charts(60, 1.0);
  const PackResult r = pack_charts(charts, options(256));
  EXPECT_GT(r.texels_per_unit, 0);
  const check::CheckReport report = check_charts(charts, 256, 2);
  EXPECT_TRUE(report.is_valid()) << report.describe();
}

// As written to the file (float32), the charts keep the padding exactly:
// checked without the slack the check allows. A large square takes the
// atlas's top-left, so that the small charts land near u or v = 1, where
// float steps are coarsest; resolutions a power of two and not.
TEST(Pack, StoredUvsKeepThePaddingExactly) {
  for (int resolution : {1000, 4096, 8192}) {
    std::vector<ChartUV> charts = random_charts(150, 6.0);
    ChartUV square;
    const double side = 0.92 * resolution;
    square.uv = {{0, 0}, {side, 0}, {side, side}, {0, side}};
    for (const auto& p : square.uv) square.xyz.emplace_back(p.x(), p.y(), 0);
    square.tri = {{0, 1, 2}, {0, 2, 3}};
    charts.push_back(square);
    pack_charts(charts, options(resolution, /*texels_per_unit=*/1.0));
    round_as_stored(charts);
    const check::CheckReport report = check_charts(charts, resolution, 2 + check::kPaddingSlack);
    EXPECT_TRUE(report.is_valid()) << resolution << ": " << report.describe();
  }
}

TEST(Pack, EveryChartGetsTheSameTexelDensity) {
  std::vector<ChartUV> charts = random_charts(30, 1.0);
  const PackResult r = pack_charts(charts, options(256));
  for (const ChartUV& c : charts)
    EXPECT_NEAR(std::sqrt(c.uv_area() / c.surface_area()) * 256, r.texels_per_unit, 1e-9 * r.texels_per_unit);
}

TEST(Pack, UnitsScaleOnlyTheDensity) {
  std::vector<ChartUV> metres = random_charts(40, 1.0), centimetres = random_charts(40, 100.0);
  const PackResult a = pack_charts(metres, options(256));
  const PackResult b = pack_charts(centimetres, options(256));
  EXPECT_NEAR(b.texels_per_unit * 100, a.texels_per_unit, 1e-9 * a.texels_per_unit);
  for (size_t c = 0; c < metres.size(); ++c)
    for (size_t v = 0; v < metres[c].uv.size(); ++v)
      EXPECT_NEAR((metres[c].uv[v] - centimetres[c].uv[v]).norm(), 0, 1e-9);
}

TEST(Pack, LargestDensityThatFitsIsTight) {
  // The density found fits again; 10% more (21% more area) does not.
  std::vector<ChartUV> charts = random_charts(40, 1.0);
  const PackResult r = pack_charts(charts, options(256));
  std::vector<ChartUV> again = random_charts(40, 1.0);
  PackOptions one_page = options(256, r.texels_per_unit);
  one_page.max_pages = 1;
  EXPECT_NO_THROW(pack_charts(again, one_page));
  again = random_charts(40, 1.0);
  one_page.texels_per_unit *= 1.1;
  EXPECT_THROW(pack_charts(again, one_page), Error);
}

// Charts given to meshes round robin (chart i on mesh i % meshes).
std::vector<ChartUV> charts_of_meshes(int count, double scale, int meshes) {
  std::vector<ChartUV> charts = random_charts(count, scale);
  for (int i = 0; i < count; ++i) charts[std::size_t(i)].mesh = i % meshes;
  return charts;
}

void expect_every_page_valid(const std::vector<ChartUV>& charts, const PackResult& r, int resolution) {
  for (int page = 0; page < r.pages; ++page) {
    const check::CheckReport report = check_charts(charts, resolution, 2 + check::kPaddingSlack, page);
    EXPECT_TRUE(report.is_valid()) << "page " << page << ": " << report.describe();
  }
}

// Twice the density of one full atlas needs four times its area: at least
// four pages, every one a valid layout, every mesh on one page.
TEST(Pack, ChartsTooManyForOneAtlasGoOnPagesMeshByMesh) {
  std::vector<ChartUV> charts = charts_of_meshes(120, 1.0, 30);
  const double one_atlas = pack_charts(charts, options(256)).texels_per_unit;
  charts = charts_of_meshes(120, 1.0, 30);
  const PackResult r = pack_charts(charts, options(256, 2 * one_atlas));
  EXPECT_GE(r.pages, 4);
  EXPECT_LE(r.pages, 6);
  expect_every_page_valid(charts, r, 256);
  std::vector<int> page_of_mesh(30, -1), charts_on_page(std::size_t(r.pages), 0);
  for (const ChartUV& c : charts) {
    ASSERT_GE(c.page, 0);
    ASSERT_LT(c.page, r.pages);
    ++charts_on_page[std::size_t(c.page)];
    if (page_of_mesh[std::size_t(c.mesh)] < 0) page_of_mesh[std::size_t(c.mesh)] = c.page;
    EXPECT_EQ(c.page, page_of_mesh[std::size_t(c.mesh)]) << "mesh " << c.mesh;
    EXPECT_NEAR(std::sqrt(c.uv_area() / c.surface_area()) * 256, 2 * one_atlas, 1e-9 * one_atlas);
  }
  for (int page = 0; page < r.pages; ++page) EXPECT_GT(charts_on_page[std::size_t(page)], 0) << page;
}

// One mesh whose charts cover three atlases is split between pages chart by chart.
TEST(Pack, AMeshLargerThanAPageIsSplitChartByChart) {
  std::vector<ChartUV> charts = charts_of_meshes(90, 1.0, 1);
  const double one_atlas = pack_charts(charts, options(256)).texels_per_unit;
  charts = charts_of_meshes(90, 1.0, 1);
  const PackResult r = pack_charts(charts, options(256, std::sqrt(3.0) * one_atlas));
  EXPECT_GE(r.pages, 3);
  expect_every_page_valid(charts, r, 256);
}

// A floor twice as wide as a page at the density asked is packed at the
// density at which one page holds it; the other charts keep theirs.
TEST(Pack, AChartLargerThanAPageIsScaledDownToFitOne) {
  std::vector<ChartUV> charts = charts_of_meshes(40, 1.0, 4);
  const double density = 2 * pack_charts(charts, options(256)).texels_per_unit;
  charts = charts_of_meshes(40, 1.0, 4);
  ChartUV floor;
  const double side = 2 * 256 / density;
  floor.uv = {{0, 0}, {side, 0}, {side, side}, {0, side}};
  for (const auto& p : floor.uv) floor.xyz.emplace_back(p.x(), p.y(), 0);
  floor.tri = {{0, 1, 2}, {0, 2, 3}};
  floor.mesh = 4;
  charts.push_back(floor);
  const PackResult r = pack_charts(charts, options(256, density));
  EXPECT_EQ(r.shrunk_charts, 1);
  EXPECT_LT(r.least_density, 0.5 * density);
  EXPECT_GT(r.least_density, 0.4 * density);
  expect_every_page_valid(charts, r, 256);
  for (std::size_t c = 0; c + 1 < charts.size(); ++c)
    EXPECT_NEAR(std::sqrt(charts[c].uv_area() / charts[c].surface_area()) * 256, density, 1e-9 * density);
  EXPECT_NEAR(std::sqrt(charts.back().uv_area() / charts.back().surface_area()) * 256, r.least_density,
              1e-9 * density);
}

TEST(Pack, MorePagesThanAllowedIsAnError) {
  // Each of 40 charts fills a page at this density: 40 pages at least, known before packing.
  std::vector<ChartUV> charts = random_charts(40, 1.0);
  PackOptions o = options(64, 1e4);
  o.max_pages = 16;
  EXPECT_THROW(pack_charts(charts, o), Error);
  charts = random_charts(40, 1.0);
  o.texels_per_unit = 2 * pack_charts(charts, options(64)).texels_per_unit;  // about four pages
  o.max_pages = 2;
  charts = random_charts(40, 1.0);
  EXPECT_THROW(pack_charts(charts, o), Error);
}

TEST(Pack, PagesAreTheSameAtAnyThreadCount) {
  auto pack_with = [](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    std::vector<ChartUV> charts = charts_of_meshes(120, 1.0, 30);
    pack_charts(charts, options(256, 40));
    return charts;
  };
  const std::vector<ChartUV> one = pack_with(1), two = pack_with(2);
  for (std::size_t c = 0; c < one.size(); ++c) {
    EXPECT_EQ(one[c].page, two[c].page);
    EXPECT_EQ(one[c].uv, two[c].uv);
  }
}

TEST(Pack, TooSmallAnAtlasIsAnError) {
  std::vector<ChartUV> charts = random_charts(100, 1.0);
  // 100 charts need at least 100 texels plus two of padding between them: 16² cannot hold them.
  EXPECT_THROW(pack_charts(charts, options(16)), Error);
}

}  // namespace
}  // namespace lm::atlas
