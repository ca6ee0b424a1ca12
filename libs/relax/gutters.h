// Gutter springs (docs/relax.md §4). The springs have zero rest length, so
// a cell's extent follows its compliance relative to its neighbours', not a
// length of its own; a gutter cell keeps its extent across the gutter
// because its compliance across is fitted to what gives it that extent at
// the springs' equilibrium.
#pragma once

#include <vector>

#include "relax/lattice.h"

namespace lm::relax::detail {

/// The springs' equilibrium after the fit, as a displacement of levels[0]'s
/// nodes from where they are.
struct FittedEquilibrium {
  std::vector<double> dx, dy;
  int iterations = 0;  ///< their conjugate-gradient iterations
  int lowered = 0;     ///< kept gutter extents lowered to what the springs reach
  double least_kept = kKeptGutterWidth;  ///< the least kept extent, rest cell sides
};

/// Sets the compliance across of every rigid cell of levels[0] so that at
/// the springs' equilibrium its shorter edge across is `width` cell sides
/// long (each round scales it by target / extent, at most 8× a round, until
/// every gutter cell is within 2 % or after a fixed number of rounds), and
/// rebuilds levels[1...] from levels[0] with the fitted springs. Where a
/// cell between charts ends narrower than kKeptGutterWidth, its kept extent
/// (Lattice::keep_h/v) is lowered to what it reaches. Leaves the nodes where
/// they were.
FittedEquilibrium fit_gutter_springs(std::vector<Lattice>& levels, double width);

}  // namespace lm::relax::detail
