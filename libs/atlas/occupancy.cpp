#include "atlas/occupancy.h"

#include <algorithm>
#include <cassert>

#include "atlas/bits.h"

namespace lm::atlas {
namespace {

constexpr int kLeft = 64;  // free columns stored left of column 0: a padded run may start up to 64 texels left
// Window levels kept per atlas, at most: a level costs n × (n + 128) bits.
constexpr long long kLevelBudgetBytes = 32ll << 20;

int floor_log2(int v) { return 31 - __builtin_clz(unsigned(v)); }

}  // namespace

Shape make_shape(Footprint raw, int pad) {
  assert(pad >= 0 && pad <= kLeft);
  Shape s;
  s.padded = dilate(raw, pad);
  s.pad = pad;
  for (int row = 0; row < raw.height; ++row) {
    int n = 0, longest = 0;
    for (const auto& r : raw.row(row)) n += r[1] - r[0] + 1, longest = std::max(longest, r[1] - r[0] + 1);
    s.row_texels.push_back(n);
    s.row_longest_run.push_back(longest);
  }
  s.raw = std::move(raw);
  return s;
}

Occupancy::Occupancy(int resolution) : n_(resolution), row_words_((kLeft + resolution + 63) / 64 + 1) {
  // Windows up to the widest padded run: n + 2·64 columns.
  const int levels = floor_log2(n_ + 2 * kLeft) + 1;
  const long long level_bytes = (long long)n_ * row_words_ * 8;
  cached_levels_ = int(std::clamp<long long>(kLevelBudgetBytes / level_bytes, 1, levels));
  levels_.resize(cached_levels_);
  scratch_.resize(row_words_);
  blocked_.reserve((n_ + 63) / 64);
  clear();
}

void Occupancy::clear() {
  for (auto& level : levels_) level.assign(size_t(n_) * row_words_, 0);
  free_total_ = (long long)n_ * n_;
  free_.assign(n_, n_);
  longest_free_.assign(n_, n_);
}

std::uint64_t Occupancy::bits_at(const std::uint64_t* row, long long bit) const {
  const long long q = bit >> 6;
  const int t = int(bit & 63);
  if (q >= row_words_) return 0;
  const std::uint64_t hi = q + 1 < row_words_ ? row[q + 1] : 0;
  return t == 0 ? row[q] : (row[q] >> t) | (hi << (64 - t));
}

const std::uint64_t* Occupancy::window_level(int row, int level) const {
  if (level < cached_levels_) return &levels_[level][size_t(row) * row_words_];
  // Past the memory budget (atlases over ~4096²): double the highest cached level on the spot.
  const std::uint64_t* top = &levels_[cached_levels_ - 1][size_t(row) * row_words_];
  std::copy(top, top + row_words_, scratch_.begin());
  for (int k = cached_levels_; k <= level; ++k) {
    const long long step = 1ll << (k - 1);
    for (int w = 0; w < row_words_; ++w) scratch_[w] |= bits_at(scratch_.data(), 64ll * w + step);
  }
  return scratch_.data();
}

bool Occupancy::rows_have_room(const Shape& s, int y) const {
  for (int r = 0; r < s.raw.height; ++r)
    if (free_[y + r] < s.row_texels[r] || longest_free_[y + r] < s.row_longest_run[r]) return false;
  return true;
}

// ORs into blocked_[words[0], words[1]) the x at which padded row r (atlas
// row y - pad + r) meets an occupied texel, then narrows `words` to the
// span of words that still have an unblocked x.
void Occupancy::or_row_into(const Shape& s, int r, int y, std::array<int, 2>& words) const {
  const int row = y - s.pad + r;
  if (row < 0 || row >= n_) return;
  constexpr std::uint64_t kFull = ~std::uint64_t(0);
  for (const auto& run : s.padded.row(r)) {
    const int length = run[1] - run[0] + 1, level = floor_log2(length);
    // Two windows of 2^level columns cover the run: one at its start, one ending at its end.
    const std::uint64_t* window = window_level(row, level);
    const long long start = kLeft + run[0] - s.pad, end = start + length - (1 << level);
    for (int w = words[0]; w < words[1]; ++w)
      if (blocked_[w] != kFull) blocked_[w] |= bits_at(window, 64ll * w + start) | bits_at(window, 64ll * w + end);
  }
  while (words[0] < words[1] && blocked_[words[0]] == kFull) ++words[0];
  while (words[1] > words[0] && blocked_[words[1] - 1] == kFull) --words[1];
}

int Occupancy::first_fit_in_row(const Shape& s, int y, int& hint) const {
  if (s.raw.width > n_ || y + s.raw.height > n_ || !rows_have_room(s, y)) return -1;
  const int positions = n_ - s.raw.width + 1;
  blocked_.assign(size_t(positions + 63) / 64, 0);
  if (positions % 64) blocked_.back() = ~std::uint64_t(0) << (positions % 64);
  std::array<int, 2> words{0, int(blocked_.size())};
  // The row that blocked the last query most likely blocks this one too.
  hint = std::clamp(hint, 0, s.padded.height - 1);
  or_row_into(s, hint, y, words);
  for (int r = 0; r < s.padded.height && words[0] < words[1]; ++r) {
    if (r == hint) continue;
    or_row_into(s, r, y, words);
    if (words[0] == words[1]) hint = r;
  }
  if (words[0] == words[1]) return -1;
  return 64 * words[0] + __builtin_ctzll(~blocked_[words[0]]);
}

void Occupancy::update_row(int row) {
  for (int k = 1; k < cached_levels_; ++k) {
    const std::uint64_t* below = &levels_[k - 1][size_t(row) * row_words_];
    std::uint64_t* level = &levels_[k][size_t(row) * row_words_];
    for (int w = 0; w < row_words_; ++w) level[w] = below[w] | bits_at(below, 64ll * w + (1ll << (k - 1)));
  }
  const std::uint64_t* bits = &levels_[0][size_t(row) * row_words_];
  int occupied = 0, longest = 0;
  for (int w = 0; w < row_words_; ++w) occupied += __builtin_popcountll(bits[w]);
  for (int c = next_bit(bits, kLeft, kLeft + n_, false); c < kLeft + n_;) {
    const int end = next_bit(bits, c, kLeft + n_, true);
    longest = std::max(longest, end - c);
    c = next_bit(bits, end, kLeft + n_, false);
  }
  free_total_ -= free_[row] - (n_ - occupied);
  free_[row] = n_ - occupied;
  longest_free_[row] = longest;
}

void Occupancy::mark(const Footprint& raw, int x, int y) {
  for (int r = 0; r < raw.height; ++r) {
    std::uint64_t* bits = &levels_[0][size_t(y + r) * row_words_];
    for (const auto& run : raw.row(r)) set_bits(bits, kLeft + x + run[0], kLeft + x + run[1]);
    update_row(y + r);
  }
}

void Occupancy::unmark(const Footprint& raw, int x, int y) {
  for (int r = 0; r < raw.height; ++r) {
    std::uint64_t* bits = &levels_[0][size_t(y + r) * row_words_];
    for (const auto& run : raw.row(r)) clear_bits(bits, kLeft + x + run[0], kLeft + x + run[1]);
    update_row(y + r);
  }
}

}  // namespace lm::atlas
