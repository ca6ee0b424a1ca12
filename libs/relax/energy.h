// The energy layer's correction of the multi-resolution schedule
// (docs/relax.md §6). The geometry of the automaton does not depend on the
// energy, and once it has settled the energy's equilibrium is known: a
// uniform density over every run of exchanging cells. The automaton's local
// exchange takes O(N²) steps to get there; this correction moves the energy
// there along rows and columns in a few sweeps.
#pragma once

#include "relax/lattice.h"

namespace lm::relax::detail {

/// Evens out the density of every run of chart cells along its axis (a
/// directional channel only along its own axis): every cell of the run gets
/// the run's mean density, which is what the fluxes across the run's N, E,
/// S, W edges that leave it at that density give, so energy is conserved (to
/// rounding) and never negative.
/// `sweeps` sweeps, each the mean of rows-then-columns and columns-then-rows
/// (isotropic; one is exact on an undeformed rectangular chart, and each
/// cuts the density spread of a deformed one 20-50 times). `scratch` is a
/// buffer the caller keeps from call to call (a fresh one costs page faults).
void even_out_energy(Lattice& L, int sweeps, Field& scratch);

}  // namespace lm::relax::detail
