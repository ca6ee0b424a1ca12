// Coarse-grid correction of the spring layer (docs/relax.md §6). The node
// rule of the automaton is a damped Jacobi sweep of a linear system
// A x = b (one per coordinate, the same A), whose smooth errors die out in
// O(N²) steps. On real gradients the settled lattice is a constrained
// equilibrium: some nodes are held by the cell check (gutters at their least
// width, cells at their corner margin), and the springs' own equilibrium
// lies many texels away, through invalid cells. The held correction solves
// for the equilibrium with those nodes held, by conjugate gradients
// preconditioned with a V-cycle over the coarser lattices; the correction is
// then applied as a displacement that keeps every cell valid. It changes how
// fast the equilibrium is reached, not which equilibrium.
#pragma once

#include <cstdint>
#include <vector>

#include "relax/lattice.h"

namespace lm::relax::detail {

/// r = b − A x per node and coordinate (0 on held coordinates), i.e. the
/// sum of the spring forces on the node.
void spring_residual(const Lattice& L, Field& rx, Field& ry);

/// Where the fine nodes 0..fine_n of one axis sit in the coarse cells:
/// node i in cell cell[i] at parameter t[i] (bilinear prolongation).
struct AxisMap {
  AxisMap(int fine_n, int coarse_cells);
  std::vector<int> cell;
  std::vector<double> t;
};

/// The prolongation from one lattice to the next finer one, per axis.
struct Transfer {
  AxisMap across, down;
};

/// The held correction of `levels[level]` (levels[level+1] must exist); it
/// keeps its buffers from call to call. The lattices must outlive it.
class HeldSolver {
 public:
  HeldSolver(const std::vector<Lattice>& levels, std::size_t level);
  /// The displacement (dx, dy) of the nodes toward the spring equilibrium
  /// with the nodes marked in `held` (1 = both coordinates) and the held
  /// coordinates of every node kept where they are: at most `iterations`
  /// conjugate-gradient iterations from d = 0.
  void solve(const std::vector<std::uint8_t>& held, int iterations, std::vector<double>& dx, std::vector<double>& dy);

 private:
  struct Buffers {
    Field rx, ry, ex, ey, tx, ty, ox, oy;
  };
  void vcycle(std::size_t k);
  double sum_of_rows() const;  ///< Σ rows_, in row order
  double dot(const Field& ax, const Field& ay, const Field& bx, const Field& by);

  const std::vector<Lattice>& levels_;
  std::size_t level_;
  std::vector<std::uint8_t> hold_;  ///< per node of levels_[level_]: kHoldX / kHoldY bits
  std::vector<Buffers> buffers_;    ///< per level from level_ down
  std::vector<Transfer> transfers_; ///< from each level of buffers_ to the next coarser
  Field px_, py_, qx_, qy_;
  std::vector<double> rows_;
};

}  // namespace lm::relax::detail
