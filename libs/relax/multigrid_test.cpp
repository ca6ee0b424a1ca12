// The held correction (docs/relax.md §6): with some nodes held, the
// displacement it returns puts every other node at the spring equilibrium,
// checked by the sum of the spring forces on each node.
#include "relax/multigrid.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "relax/lattice.h"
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

TEST(HeldSolver, PutsTheFreeNodesAtTheSpringEquilibriumAndLeavesTheHeldOnes) {
  std::vector<Lattice> levels{fine_lattice(synthetic::shadow_edges(40, 40, /*charts=*/true), RelaxOptions{})};
  while (std::min(levels.back().W, levels.back().H) > 8) levels.push_back(coarsen(levels.back()));
  Lattice& L = levels.front();
  // Held: a row segment and a column segment of interior nodes, pulled off rest.
  std::vector<std::uint8_t> held(L.nodes(), 0);
  for (int k = 5; k < 30; ++k) {
    held[L.node(k, 12)] = held[L.node(25, k)] = 1;
    L.y[L.node(k, 12)] += 0.3;
    L.x[L.node(25, k)] -= 0.3;
  }
  const double before = largest_force(L);
  ASSERT_GT(before, 0.1);
  HeldSolver solver(levels, 0);
  std::vector<double> dx, dy;
  solver.solve(held, 200, dx, dy);
  for (std::size_t n = 0; n < L.nodes(); ++n) {
    if (held[n] || (L.kind[n] & kHoldX)) {
      EXPECT_EQ(dx[n], 0.0) << n;
    }
    if (held[n] || (L.kind[n] & kHoldY)) {
      EXPECT_EQ(dy[n], 0.0) << n;
    }
    L.x[n] += dx[n];
    L.y[n] += dy[n];
  }
  // The forces left are on held coordinates only (the solve stops when the
  // residual has fallen by 10³).
  Field rx, ry;
  spring_residual(L, rx, ry);
  double free_force = 0.0, held_force = 0.0;
  for (std::size_t n = 0; n < L.nodes(); ++n) {
    double& force = held[n] ? held_force : free_force;
    force = std::max({force, std::abs(rx[n]), std::abs(ry[n])});
  }
  EXPECT_LT(free_force, 1e-2 * before);
  EXPECT_GT(held_force, 0.1 * before);
}

TEST(HeldSolver, FewIterationsAlreadyRemoveMostOfTheForce) {
  // The V-cycle preconditioner makes each iteration worth many sweeps:
  // six iterations take away 99 % of the largest force on a 64² lattice.
  std::vector<Lattice> levels{fine_lattice(synthetic::shadow_edges(64, 64, /*charts=*/true), RelaxOptions{})};
  while (std::min(levels.back().W, levels.back().H) > 8) levels.push_back(coarsen(levels.back()));
  Lattice& L = levels.front();
  const double before = largest_force(L);
  HeldSolver solver(levels, 0);
  std::vector<double> dx, dy;
  solver.solve(std::vector<std::uint8_t>(L.nodes(), 0), 6, dx, dy);
  for (std::size_t n = 0; n < L.nodes(); ++n) L.x[n] += dx[n], L.y[n] += dy[n];
  EXPECT_LT(largest_force(L), 0.01 * before);
}

}  // namespace
}  // namespace lm::relax::detail
