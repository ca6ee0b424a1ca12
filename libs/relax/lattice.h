// The lattice one level of the automaton runs on (docs/relax.md §1): W×H
// cells, (W+1)×(H+1) nodes, positions in texels of the finest level, the
// cells' energies and the springs set at start from their initial energy.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <tbb/parallel_for.h>

#include "core/texels.h"
#include "relax/relax.h"

namespace lm::relax::detail {

/// A double per node or per cell. Lattice-sized buffers live on huge pages:
/// at 2048² a run holds ~1.5 GB of them, and first touching that many 4 KiB
/// pages costs seconds of kernel time on this suite's machines (core/texels.h).
using Field = Texels<double>;

/// The extent the automaton keeps across a gutter cell between charts, in
/// rest cell sides: validate's kMinGutterWidth and room for the float
/// rounding of the warp EXR (a node moves by up to ~10⁻⁴ texel at 4096²).
inline constexpr double kGutterWidthRoom = 0.01;
inline constexpr double kKeptGutterWidth = kMinGutterWidth + kGutterWidthRoom;

/// Which coordinates of a node are held.
enum NodeKind : std::uint8_t { kFree = 0, kHoldX = 1, kHoldY = 2, kHeld = 3 };

struct Lattice {
  int W = 0, H = 0;        ///< cells across and down
  int channels = 1;        ///< 1 (total energy) or 4 (N, E, S, W)
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< the domain nodes stay in, texels
  double nominal_area = 1; ///< area of a cell at rest, texels
  bool clamp_border = false;  ///< Boundary::Same: border nodes move freely, clamped to the domain

  Field x, y;            ///< node positions, (W+1)(H+1)
  std::vector<std::uint8_t> kind;      ///< NodeKind per node
  Field energy;          ///< channels × cells, channel-major
  std::vector<std::uint8_t> chart;     ///< cell exchanges energy
  Field area;            ///< cell area, texels (kept in step with x, y)
  Field safe;            ///< smallest corner-triangle altitude of the cell, texels

  /// Springs set at start (docs/relax.md §1): zero rest length, so a cell's
  /// extent across (h) and down (v) is in proportion to its compliance.
  /// Rigid cells are gutter whose extent across is kept (fit_gutter_springs).
  Field comp_h, comp_v;
  std::vector<std::uint8_t> rigid_h, rigid_v;
  /// Where a gutter cell keeps chart texels apart (docs/relax.md §4), the
  /// least extent across (h) and down (v) the automaton lets it take, in
  /// rest cell sides: kKeptGutterWidth, or what the fitted springs reach
  /// where that is less. 0: none is guaranteed.
  std::vector<float> keep_h, keep_v;
  /// Per-edge stiffness derived from the cells: horizontal edges W×(H+1)
  /// (edge (i, j) joins nodes (i, j), (i+1, j)), vertical edges (W+1)×H.
  Field eh_w, ev_w;

  std::size_t cells() const { return std::size_t(W) * std::size_t(H); }
  std::size_t nodes() const { return std::size_t(W + 1) * std::size_t(H + 1); }
  std::size_t node(int i, int j) const { return std::size_t(j) * std::size_t(W + 1) + std::size_t(i); }
  std::size_t cell(int i, int j) const { return std::size_t(j) * std::size_t(W) + std::size_t(i); }
};

/// The finest lattice of `g` at rest (ring: one more cell on every side).
Lattice fine_lattice(const Gradient& g, const RelaxOptions& o);

/// Derives the per-edge springs from the per-cell springs.
void derive_edges(Lattice& L);

/// Recomputes area and safe altitude of every cell from the nodes.
void update_geometry(Lattice& L);

/// A coarser level of the spring solver (multigrid.h): ceil(W/2)×ceil(H/2)
/// cells whose springs aggregate 2×2 blocks of `fine`, and the held
/// coordinates of its nodes. Only springs: the solver reads no positions,
/// energies or shapes of its coarser levels.
Lattice coarsen(const Lattice& fine);

/// The spring solver's coarser lattices coarsen until one is this small.
inline constexpr int kCoarsest = 8;

/// Rebuilds levels[1...] from levels[0]: coarsen() until a lattice has at
/// most kCoarsest cells a side.
void coarsen_levels(std::vector<Lattice>& levels);

/// f(k) for every k in [0, count), for callers whose iterations are
/// independent (the result does not depend on the order): in parallel when
/// `L` has at least `parallel_cells` cells, else on the calling thread — a
/// hand-off to another thread costs more than a pass over a small lattice,
/// and the coarse levels make hundreds of passes.
template <class Index, class F>
void for_range(const Lattice& L, Index count, F&& f, std::size_t parallel_cells = 4096) {
  if (L.cells() < parallel_cells) {
    for (Index k = 0; k < count; ++k) f(k);
    return;
  }
  tbb::parallel_for(Index(0), count, f);
}

/// Total energy (all channels), summed in a fixed order.
double total_energy(const Lattice& L);

}  // namespace lm::relax::detail
