// Rows of bits, 64 to a word: bit i of a row is bit i % 64 of word i / 64.
// The packer's footprints (raster.cpp) and its atlas occupancy
// (occupancy.cpp) are drawn and read through these.
#pragma once

#include <algorithm>
#include <cstdint>

namespace lm::atlas {

/// Sets bits first..last (inclusive, first <= last) of `row`.
inline void set_bits(std::uint64_t* row, int first, int last) {
  const int a = first >> 6, b = last >> 6;
  const std::uint64_t head = ~std::uint64_t(0) << (first & 63), tail = ~std::uint64_t(0) >> (63 - (last & 63));
  if (a == b) {
    row[a] |= head & tail;
    return;
  }
  row[a] |= head;
  std::fill(row + a + 1, row + b, ~std::uint64_t(0));
  row[b] |= tail;
}

/// Clears bits first..last (inclusive, first <= last) of `row`.
inline void clear_bits(std::uint64_t* row, int first, int last) {
  const int a = first >> 6, b = last >> 6;
  const std::uint64_t head = ~std::uint64_t(0) << (first & 63), tail = ~std::uint64_t(0) >> (63 - (last & 63));
  if (a == b) {
    row[a] &= ~(head & tail);
    return;
  }
  row[a] &= ~head;
  std::fill(row + a + 1, row + b, std::uint64_t(0));
  row[b] &= ~tail;
}

/// The first bit of `row` at or after `from` and before `end` that equals
/// `value`; `end` when there is none.
inline int next_bit(const std::uint64_t* row, int from, int end, bool value) {
  if (from >= end) return end;
  const int last_word = (end - 1) >> 6;
  std::uint64_t word = (value ? row[from >> 6] : ~row[from >> 6]) & (~std::uint64_t(0) << (from & 63));
  for (int q = from >> 6;;) {
    if (word) return std::min(end, 64 * q + __builtin_ctzll(word));
    if (++q > last_word) return end;
    word = value ? row[q] : ~row[q];
  }
}

}  // namespace lm::atlas
