// Image-sized buffers that fault in fast. On this suite's machines (VMs) a
// first touch of 4 KiB pages costs ~3 ms per MiB of CPU, as much as the
// transform itself; transparent huge pages (2 MiB) cut it about 4×. The
// buffer is reserved, advised, and only then filled. Internal to lm::wavelet.
#pragma once

#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace lm::wavelet::detail {

template <class T>
std::vector<T> image_buffer(std::size_t size, T fill = T(0)) {
  std::vector<T> buffer;
  buffer.reserve(size);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(buffer.data()) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = reinterpret_cast<std::uintptr_t>(buffer.data() + size) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // a hint: failure is fine
#endif
  buffer.resize(size, fill);
  return buffer;
}

}  // namespace lm::wavelet::detail
