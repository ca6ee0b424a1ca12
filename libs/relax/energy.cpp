#include "relax/energy.h"

#include <vector>

namespace lm::relax::detail {
namespace {

// Σ f(k) over a run, summed from both ends inward, so that reversing the
// run (a flip of the square) gives the same bits.
template <class F>
double symmetric_sum(std::size_t n, F&& f) {
  double sum = 0.0;
  for (std::size_t k = 0; k < n / 2; ++k) sum += f(k) + f(n - 1 - k);
  return n % 2 ? sum + f(n / 2) : sum;
}

// Moves the energy `e` of the run of cells `run` (consecutive along a row or
// a column) to the run's mean density ρ̄: the edge after the m-th cell
// carries f_m = Σ_{k ≤ m} (e_k − ρ̄ a_k), which leaves e'_m = ρ̄ a_m, so
// every cell is set to that directly (conserved to rounding).
void even_out_run(const std::vector<std::size_t>& run, const Field& area, double* e) {
  const double energy = symmetric_sum(run.size(), [&](std::size_t k) { return e[run[k]]; });
  const double total_area = symmetric_sum(run.size(), [&](std::size_t k) { return area[run[k]]; });
  const double density = energy / total_area;
  for (const std::size_t c : run) e[c] = density * area[c];
}

// Every maximal run of chart cells along line `line` (cells cell_of(line, t),
// t = 0 .. length−1) of channel `e`.
template <class CellOf>
void even_out_line(const Lattice& L, int line, int length, CellOf&& cell_of, double* e) {
  std::vector<std::size_t> run;
  for (int t = 0; t <= length; ++t) {
    const bool chart = t < length && L.chart[cell_of(line, t)];
    if (chart) {
      run.push_back(cell_of(line, t));
      continue;
    }
    if (run.size() > 1) even_out_run(run, L.area, e);
    run.clear();
  }
}

void even_out_rows(Lattice& L, double* e) {
  for_range(L, L.H, [&](int j) {
    even_out_line(L, j, L.W, [&](int row, int i) { return L.cell(i, row); }, e);
  });
}

void even_out_columns(Lattice& L, double* e) {
  for_range(L, L.W, [&](int i) {
    even_out_line(L, i, L.H, [&](int column, int j) { return L.cell(column, j); }, e);
  });
}

}  // namespace

void even_out_energy(Lattice& L, int sweeps, Field& scratch) {
  const std::size_t cells = L.cells();
  if (L.channels == 1) {
    // The mean of rows-then-columns (in `scratch`) and columns-then-rows (in
    // place), so that the correction commutes with the symmetries of the square.
    for (int s = 0; s < sweeps; ++s) {
      scratch = L.energy;
      even_out_rows(L, scratch.data());
      even_out_columns(L, scratch.data());
      even_out_columns(L, L.energy.data());
      even_out_rows(L, L.energy.data());
      for (std::size_t c = 0; c < cells; ++c) L.energy[c] = 0.5 * (scratch[c] + L.energy[c]);
    }
    return;
  }
  // Directional channels N, E, S, W: N and S move down the columns, E and W
  // across the rows (docs/relax.md §2), so one sweep along the axis is exact.
  for (int k = 0; k < L.channels; ++k) {
    double* e = L.energy.data() + std::size_t(k) * cells;
    if (k % 2 == 0) even_out_columns(L, e); else even_out_rows(L, e);
  }
}

}  // namespace lm::relax::detail
