// Rules 1-6 of METHOD.md §3 on the lattice level (docs/relax.md §5).
#include "relax/automaton.h"

#include <algorithm>
#include <cmath>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <gtest/gtest.h>

#include "relax/lattice.h"
#include "relax/synthetic.h"

namespace lm::relax::detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// Every cell strictly convex and positively oriented, by exact predicates.
bool all_cells_valid(const Lattice& L) {
  for (int j = 0; j < L.H; ++j)
    for (int i = 0; i < L.W; ++i) {
      const std::size_t n[4] = {L.node(i, j), L.node(i + 1, j), L.node(i + 1, j + 1), L.node(i, j + 1)};
      for (int k = 0; k < 4; ++k) {
        const Kernel::Point_2 a(L.x[n[k]], L.y[n[k]]), b(L.x[n[(k + 1) & 3]], L.y[n[(k + 1) & 3]]),
            c(L.x[n[(k + 2) & 3]], L.y[n[(k + 2) & 3]]);
        if (CGAL::orientation(a, b, c) != CGAL::LEFT_TURN) return false;
      }
    }
  return true;
}

double min_energy(const Lattice& L) { return *std::min_element(L.energy.begin(), L.energy.end()); }

StepParams params(double transfer = 0.1, bool dynamic = false) {
  StepParams p;
  p.transfer = transfer;
  p.dynamic = dynamic;
  p.min_area = 1.0 / 64;
  p.max_area = 64;
  return p;
}

TEST(Automaton, OnlyTheFourEdgeNeighboursReceiveEnergyInOneStep) {
  const Gradient g = synthetic::uniform_channels(5, 5, [](int x, int y) { return x == 2 && y == 2 ? 1.0 : 0.0; });
  Lattice L = fine_lattice(g, RelaxOptions{});
  Automaton a(L, params());
  a.step(true);
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) {
      const bool centre = i == 2 && j == 2, edge = std::abs(i - 2) + std::abs(j - 2) == 1;
      if (centre || edge)
        EXPECT_GT(L.energy[L.cell(i, j)], 0.0) << i << "," << j;
      else
        EXPECT_EQ(L.energy[L.cell(i, j)], 0.0) << "diagonal or farther cell " << i << "," << j;
    }
}

TEST(Automaton, OnlyTheSpringsOfACellsFourEdgesMoveItsNodes) {
  // A lattice in equilibrium (all springs at rest) where one cell's springs
  // are changed: one step moves exactly that cell's four nodes.
  RelaxOptions o;
  o.gain = 0;
  Lattice L = fine_lattice(synthetic::uniform_channels(6, 5, [](int, int) { return 0.5; }), o);
  L.rest_h[L.cell(2, 3)] = 1.5;
  L.comp_h[L.cell(2, 3)] = 1.5;
  derive_edges(L);
  Automaton a(L, params());
  a.step(true);
  for (int j = 0; j <= 5; ++j)
    for (int i = 0; i <= 6; ++i) {
      const bool own = (i == 2 || i == 3) && (j == 3 || j == 4);
      const bool moved = L.x[L.node(i, j)] != i || L.y[L.node(i, j)] != j;
      EXPECT_EQ(moved, own) << "node " << i << "," << j;
    }
}

TEST(Automaton, EnergyFlowsFromTheDenserCellNotTheRicherOne) {
  // Two cells: the left one holds more energy but on three times the area,
  // so it is the less dense one and must receive.
  const Gradient g = synthetic::uniform_channels(2, 1, [](int, int) { return 0.0; });
  RelaxOptions o;
  o.gain = 0;
  Lattice L = fine_lattice(g, o);
  L.x[L.node(1, 0)] = 1.5;  // left area 1.5, right 0.5
  L.x[L.node(1, 1)] = 1.5;
  update_geometry(L);
  L.energy[0] = 0.6;  // density 0.4
  L.energy[1] = 0.3;  // density 0.6
  const double total = L.energy[0] + L.energy[1];
  Automaton a(L, params());
  a.step(true);
  EXPECT_GT(L.energy[0], 0.6);
  EXPECT_LT(L.energy[1], 0.3);
  EXPECT_DOUBLE_EQ(L.energy[0] + L.energy[1], total);
}

TEST(Automaton, DensitySpreadNeverGrowsAndResidualFallsBelowEpsilon) {
  // gain 0: every spring rests at one texel, the geometry stays put and the
  // energy layer alone is seen: a maximum principle on densities.
  RelaxOptions o;
  o.gain = 0;
  Lattice L = fine_lattice(synthetic::white_noise(12, 9, 7), o);
  for (bool dynamic : {false, true}) {
    Lattice M = L;
    Automaton a(M, params(0.125, dynamic));
    double hi = 1.0, lo = 0.0, previous = INFINITY;
    int steps = 0;
    for (; steps < 20000; ++steps) {
      const StepStats s = a.step(true);
      const double new_hi = *std::max_element(M.energy.begin(), M.energy.end());
      const double new_lo = min_energy(M);
      ASSERT_LE(new_hi, hi + 1e-15);
      ASSERT_GE(new_lo, lo - 1e-15);
      hi = new_hi, lo = new_lo;
      if (steps % 50 == 0) {
        ASSERT_LE(s.residual, previous + 1e-15);
        previous = s.residual;
      }
      if (s.residual < 1e-6) break;
    }
    EXPECT_LT(steps, 20000) << "dynamic " << dynamic;
  }
}

}  // namespace
}  // namespace lm::relax::detail
