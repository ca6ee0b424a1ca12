#include "texels.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace lm {
namespace {

constexpr std::uintptr_t kHugePage = std::uintptr_t(2) << 20;

}  // namespace

namespace detail {

void advise_huge_pages([[maybe_unused]] const void* data, [[maybe_unused]] std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHugePage - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

}  // namespace detail

template <class T>
Texels<T> filled_texels(std::size_t count, T value) {
  Texels<T> texels = unwritten_texels<T>(count);
  // Block k ends at the k-th huge-page boundary inside the buffer: two threads
  // first-touching one huge page would both clear it, one in vain.
  const std::size_t per_page = kHugePage / sizeof(T);
  const auto address = reinterpret_cast<std::uintptr_t>(texels.data());
  const std::size_t head = std::min(count, std::size_t((kHugePage - address % kHugePage) % kHugePage) / sizeof(T));
  const std::size_t blocks = 1 + (count - head + per_page - 1) / per_page;
  T* data = texels.data();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const tbb::blocked_range<std::size_t>& range) {
    const std::size_t begin = range.begin() == 0 ? 0 : head + (range.begin() - 1) * per_page;
    const std::size_t end = std::min(count, head + (range.end() - 1) * per_page);
    std::fill(data + begin, data + end, value);
  });
  return texels;
}

template Texels<float> filled_texels(std::size_t, float);
template Texels<double> filled_texels(std::size_t, double);

}  // namespace lm
