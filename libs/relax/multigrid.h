// Coarse-grid correction of the spring layer (docs/relax.md §6). The node
// rule of the automaton is a damped Jacobi sweep of a linear system
// A x = b (one per coordinate, the same A), whose smooth errors die out in
// O(N²) steps. A V-cycle restricts the residual to the coarser lattices,
// solves for the error there, and prolongs it back; the correction is then
// applied as a displacement that keeps every cell valid. It changes how
// fast the equilibrium is reached, not which equilibrium.
#pragma once

#include <vector>

#include "relax/lattice.h"

namespace lm::relax::detail {

/// r = b − A x per node and coordinate (0 on held coordinates), i.e. the
/// sum of the spring forces on the node.
void spring_residual(const Lattice& L, std::vector<double>& rx, std::vector<double>& ry);

/// The error correction of `levels[level]` for residuals (rx, ry) by one
/// V-cycle over levels[level+1 ...]: returns displacements (dx, dy) per
/// node of levels[level]. levels[level+1] must exist.
void coarse_correction(const std::vector<Lattice>& levels, std::size_t level, const std::vector<double>& rx,
                       const std::vector<double>& ry, std::vector<double>& dx, std::vector<double>& dy);

/// The step α along (dx, dy) that minimises the spring energy from the
/// current nodes, given the residual (rx, ry) there.
double optimal_step(const Lattice& L, const std::vector<double>& rx, const std::vector<double>& ry,
                    const std::vector<double>& dx, const std::vector<double>& dy);

}  // namespace lm::relax::detail
