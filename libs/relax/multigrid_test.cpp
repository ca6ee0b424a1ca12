// The spring solver (docs/relax.md §6) and the gutter fit (§4): the
// displacement the solver returns puts every free node at the spring
// equilibrium, checked by the sum of the spring forces on each node; the
// equilibrium is a valid embedding whatever the (positive) springs; the fit
// gives every gutter cell its extent across.
#include "relax/multigrid.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "relax/gutters.h"
#include "relax/lattice.h"
#include "relax/shape.h"
#include "relax/synthetic.h"

namespace lm::relax::detail {
namespace {

double largest_force(const Lattice& L) {
  Field rx, ry;
  spring_residual(L, rx, ry);
  double largest = 0.0;
  for (std::size_t n = 0; n < rx.size(); ++n) largest = std::max({largest, std::abs(rx[n]), std::abs(ry[n])});
  return largest;
}

std::vector<Lattice> levels_of(const Gradient& g, const RelaxOptions& o = {}) {
  std::vector<Lattice> levels{fine_lattice(g, o)};
  coarsen_levels(levels);
  return levels;
}

void move_by(Lattice& L, const std::vector<double>& dx, const std::vector<double>& dy) {
  for (std::size_t n = 0; n < L.nodes(); ++n) L.x[n] += dx[n], L.y[n] += dy[n];
  update_geometry(L);
}

TEST(SpringSolver, PutsTheFreeNodesAtTheSpringEquilibriumAndLeavesTheHeldCoordinates) {
  std::vector<Lattice> levels = levels_of(synthetic::shadow_edges(40, 40, /*charts=*/true));
  Lattice& L = levels.front();
  const double before = largest_force(L);
  ASSERT_GT(before, 0.1);
  SpringSolver solver(levels);
  std::vector<double> dx, dy;
  const int iterations = solver.solve(200, 1e-10, dx, dy);
  EXPECT_GT(iterations, 0);
  EXPECT_LT(iterations, 200);
  for (std::size_t n = 0; n < L.nodes(); ++n) {
    if (L.kind[n] & kHoldX) {
      EXPECT_EQ(dx[n], 0.0) << n;
    }
    if (L.kind[n] & kHoldY) {
      EXPECT_EQ(dy[n], 0.0) << n;
    }
  }
  move_by(L, dx, dy);
  EXPECT_LT(largest_force(L), 1e-8 * before);
}

TEST(SpringSolver, FewIterationsAlreadyRemoveMostOfTheForce) {
  // The V-cycle preconditioner makes each iteration worth many sweeps:
  // six iterations take away 99 % of the largest force on a 64² lattice.
  std::vector<Lattice> levels = levels_of(synthetic::shadow_edges(64, 64, /*charts=*/true));
  Lattice& L = levels.front();
  const double before = largest_force(L);
  SpringSolver solver(levels);
  std::vector<double> dx, dy;
  solver.solve(6, 0.0, dx, dy);
  move_by(L, dx, dy);
  EXPECT_LT(largest_force(L), 0.01 * before);
}

TEST(SpringSolver, WithTheBorderHeldTheEquilibriumOfAnyPositiveSpringsInvertsNoCell) {
  // Tutte's theorem (Floater's for positive weights): with the border held
  // convex, every node at the weighted mean of its neighbours is a valid
  // embedding. Compliances spread over four orders of magnitude.
  std::vector<Lattice> levels = levels_of(synthetic::shadow_edges(48, 48, /*charts=*/false));
  Lattice& L = levels.front();
  for (int j = 0; j <= L.H; ++j)
    for (int i = 0; i <= L.W; ++i)
      if (i == 0 || j == 0 || i == L.W || j == L.H) L.kind[L.node(i, j)] = kHeld;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> exponent(-2.0, 2.0);
  for (std::size_t c = 0; c < L.cells(); ++c) {
    L.comp_h[c] = std::pow(10.0, exponent(random));
    L.comp_v[c] = std::pow(10.0, exponent(random));
  }
  derive_edges(L);
  coarsen_levels(levels);
  SpringSolver solver(levels);
  std::vector<double> dx, dy;
  solver.solve(1000, 1e-10, dx, dy);
  move_by(L, dx, dy);
  double largest_move = 0.0;
  for (std::size_t n = 0; n < L.nodes(); ++n) largest_move = std::max(largest_move, std::hypot(dx[n], dy[n]));
  EXPECT_GT(largest_move, 3.0);  // far from the lattice at rest
  for (int j = 0; j < L.H; ++j)
    for (int i = 0; i < L.W; ++i) ASSERT_GT(cell_shape(L, L.x, L.y, i, j).corner, 0.0) << i << ", " << j;
}

TEST(GutterFit, EveryGutterCellKeepsItsExtentAcross) {
  RelaxOptions o;
  std::vector<Lattice> levels = levels_of(synthetic::shadow_edges(96, 96, /*charts=*/true), o);
  Lattice& L = levels.front();
  const Field x0 = L.x;
  const FittedEquilibrium fit = fit_gutter_springs(levels, o.gutter_width);
  EXPECT_EQ(L.x, x0);  // the nodes are left where they were
  move_by(L, fit.dx, fit.dy);
  EXPECT_LT(largest_force(L), 1e-4);
  int gutter = 0, close = 0;
  double least = INFINITY;
  for (int j = 0; j < L.H; ++j)
    for (int i = 0; i < L.W; ++i) {
      const std::size_t c = L.cell(i, j);
      const Shape s = cell_shape(L, L.x, L.y, i, j);
      for (const double extent : {L.rigid_h[c] ? s.width_h() : -1.0, L.rigid_v[c] ? s.width_v() : -1.0}) {
        if (extent < 0) continue;
        ++gutter;
        close += std::abs(extent / o.gutter_width - 1.0) < 0.05;
        least = std::min(least, extent);
      }
    }
  ASSERT_GT(gutter, 100);
  EXPECT_GT(close, 0.95 * gutter);
  EXPECT_GE(least, kMinGutterWidth);
  EXPECT_EQ(fit.lowered, 0);  // every kept extent is reached
}

}  // namespace
}  // namespace lm::relax::detail
