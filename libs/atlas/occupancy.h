// Occupied texels of an atlas during packing, one bit each, and the
// first-fit query of the packer: where in a row of the atlas a chart's
// footprint, grown by the padding, meets no occupied texel.
//
// The query tests every x of the row at once, 64 columns a word: for each
// run [a, b] of the padded footprint, "some texel of [x+a, x+b] is occupied"
// is the OR of the occupancy over a window of b-a+1 columns, read shifted by
// a. Window ORs of 2^k columns are kept per row (each level is the one below
// OR-ed with itself shifted by 2^(k-1)), so any window is the OR of two
// overlapping power-of-two windows, whatever the run's length.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "atlas/raster.h"

namespace lm::atlas {

/// A chart footprint as the packer places it.
struct Shape {
  Footprint raw;     ///< the chart's texels
  Footprint padded;  ///< raw grown by `pad`; raw's (0, 0) is padded's (pad, pad)
  int pad = 0;
  std::vector<int> row_texels;       ///< texels in each raw row
  std::vector<int> row_longest_run;  ///< longest run of each raw row
};

/// Builds a Shape from a raw footprint and the padding (0–64 texels).
Shape make_shape(Footprint raw, int pad);

class Occupancy {
 public:
  /// An empty resolution × resolution atlas.
  explicit Occupancy(int resolution);

  /// The least x at which `shape` fits with its raw top row at row y, or -1.
  /// `hint` is a padded row likely to block (updated to the one that did).
  /// Queries use scratch space of the object: one thread at a time.
  int first_fit_in_row(const Shape& shape, int y, int& hint) const;

  /// Empties the atlas again.
  void clear();

  long long free_texels() const { return free_total_; }

  /// Marks the raw footprint with its (0, 0) at texel (x, y) as occupied.
  void mark(const Footprint& raw, int x, int y);
  /// Frees again what mark(raw, x, y) occupied (raw footprints never overlap,
  /// so the atlas is as it was before that mark).
  void unmark(const Footprint& raw, int x, int y);

 private:
  bool rows_have_room(const Shape& s, int y) const;
  void or_row_into(const Shape& s, int r, int y, std::array<int, 2>& words) const;
  const std::uint64_t* window_level(int row, int level) const;
  std::uint64_t bits_at(const std::uint64_t* row, long long bit) const;
  void update_row(int row);

  int n_;             // texels per side
  int row_words_;     // words per stored row: 64 free columns on the left, n_, free columns on the right
  int cached_levels_;  // window levels 0..cached_levels_-1 are kept; higher ones are made when asked
  std::vector<std::vector<std::uint64_t>> levels_;  // [level][row * row_words_ + word]
  mutable std::vector<std::uint64_t> scratch_;      // a level above the cached ones, for one row
  mutable std::vector<std::uint64_t> blocked_;      // per x of the row being queried: the shape collides there
  long long free_total_ = 0;
  std::vector<int> free_;          // free texels per row
  std::vector<int> longest_free_;  // longest run of free texels per row
};

}  // namespace lm::atlas
