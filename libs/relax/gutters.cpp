#include "relax/gutters.h"

#include <algorithm>
#include <cmath>

#include "relax/multigrid.h"
#include "relax/shape.h"

namespace lm::relax::detail {
namespace {

// At most this many rounds fit the gutter springs. A gutter cell whose
// extent is tied to its neighbours' (the shear of stiff empty space beside
// it) approaches its target only slowly, and every round costs a solve;
// after four the cells between charts are within ~10 % of the target on the
// shipped scenes' gradients (docs/relax.md §4).
constexpr int kFitRounds = 4;
// The fit is done when every gutter cell is this close to its target.
constexpr double kFitTolerance = 0.02;
// The largest change of a compliance in one round.
constexpr double kMaxFactor = 8.0;
// A round's solve reduces the force on the nodes by this factor (the
// springs change again after it); one more solve, for the fitted springs,
// reduces what is left by kFinalReduction.
constexpr double kRoundReduction = 1e-3;
constexpr double kFinalReduction = 1e-3;
constexpr int kSolveIterations = 400;

// f(extent, target, compliance) for the extent across of every rigid cell of
// L (as L's nodes are now), its target and its compliance across.
template <class F>
void for_each_gutter_extent(Lattice& L, double width, F&& f) {
  const double target = width * std::sqrt(L.nominal_area);
  for (int j = 0; j < L.H; ++j)
    for (int i = 0; i < L.W; ++i) {
      const std::size_t c = L.cell(i, j);
      if (!L.rigid_h[c] && !L.rigid_v[c]) continue;
      const Shape s = cell_shape(L, L.x, L.y, i, j);
      if (L.rigid_h[c]) f(s.width_h(), target, L.comp_h[c]);
      if (L.rigid_v[c]) f(s.width_v(), target, L.comp_v[c]);
    }
}

// The largest |extent / target − 1| of a gutter cell.
double gutter_misfit(Lattice& L, double width) {
  double worst = 0.0;
  for_each_gutter_extent(L, width, [&](double extent, double target, double&) {
    worst = std::max(worst, std::abs(extent / target - 1.0));
  });
  return worst;
}

// Every gutter cell's compliance across scaled by target / extent: in a row
// of springs in series each extent is in proportion to its compliance.
void scale_gutter_compliances(Lattice& L, double width) {
  for_each_gutter_extent(L, width, [&](double extent, double target, double& comp) {
    comp *= std::clamp(target / extent, 1.0 / kMaxFactor, kMaxFactor);
  });
}

// Every gutter cell between charts whose extent across at L's nodes is
// below what the automaton keeps has its kept extent lowered to it (a hair
// less, so that the float it is stored in is not above it). Zero-rest
// springs pull but cannot push: where a cell's extent is tied to squeezed
// neighbours, no compliance widens it (docs/relax.md §4).
void lower_kept_extents(Lattice& L, FittedEquilibrium& fit) {
  const double side = std::sqrt(L.nominal_area);
  auto lower = [&](float& keep, double extent) {
    if (extent >= keep * side) return;
    keep = float(extent / side * (1.0 - 1e-6));
    ++fit.lowered;
    fit.least_kept = std::min(fit.least_kept, double(keep));
  };
  for (int j = 0; j < L.H; ++j)
    for (int i = 0; i < L.W; ++i) {
      const std::size_t c = L.cell(i, j);
      if (L.keep_h[c] == 0.0f && L.keep_v[c] == 0.0f) continue;
      const Shape s = cell_shape(L, L.x, L.y, i, j);
      if (L.keep_h[c] > 0.0f) lower(L.keep_h[c], s.width_h());
      if (L.keep_v[c] > 0.0f) lower(L.keep_v[c], s.width_v());
    }
}

// The coarser levels' springs from levels[0]'s (the lattices keep their
// sizes, so the solver's buffers still fit).
void rebuild_coarser_levels(std::vector<Lattice>& levels) {
  derive_edges(levels[0]);
  coarsen_levels(levels);
}

}  // namespace

FittedEquilibrium fit_gutter_springs(std::vector<Lattice>& levels, double width) {
  Lattice& L = levels[0];
  const Field x0 = L.x, y0 = L.y;
  FittedEquilibrium fit;
  std::vector<double> dx, dy;
  // One solver for every round: it reads the springs of `levels` at each
  // solve, and its buffers (hundreds of MB at 2048²) are touched once.
  SpringSolver solver(levels);
  auto solve = [&](double reduction) {
    fit.iterations += solver.solve(kSolveIterations, reduction, dx, dy);
    for (std::size_t n = 0; n < L.nodes(); ++n) L.x[n] += dx[n], L.y[n] += dy[n];
  };
  // Each round solves from the last round's equilibrium (the springs
  // changed only at the gutters), then fits the gutters to it.
  for (int round = 0;; ++round) {
    solve(kRoundReduction);
    if (round == kFitRounds || gutter_misfit(L, width) <= kFitTolerance) break;
    scale_gutter_compliances(L, width);
    rebuild_coarser_levels(levels);
  }
  solve(kFinalReduction);
  lower_kept_extents(L, fit);
  fit.dx.resize(L.nodes());
  fit.dy.resize(L.nodes());
  for (std::size_t n = 0; n < L.nodes(); ++n) fit.dx[n] = L.x[n] - x0[n], fit.dy[n] = L.y[n] - y0[n];
  L.x = x0;
  L.y = y0;
  return fit;
}

}  // namespace lm::relax::detail
