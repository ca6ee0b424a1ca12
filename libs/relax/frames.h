// Pictures of the lattice while it settles, like the method's figures:
// every cell filled with a grey that grows with its energy density, the
// cell edges drawn when cells are large enough to see.
#pragma once

#include "core/image.h"
#include "relax/lattice.h"

namespace lm::relax::detail {

/// An RGB picture of `L` at most `size` pixels on its long side; densities
/// are shown relative to `reference` (white).
Image render_lattice(const Lattice& L, double reference, int size = 512);

}  // namespace lm::relax::detail
