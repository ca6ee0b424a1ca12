// Image-sized buffers that fault in fast. On this suite's machines (VMs) a
// first touch of 4 KiB pages costs ~3 ms per MiB of CPU, as much as the
// transform itself, and freeing 64 MiB of them takes 10-30 ms; on
// transparent huge pages (2 MiB) the first touch costs a fraction of that and
// the free 0.3 ms. So a buffer is advised onto huge pages before anything
// writes it.
#pragma once

#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace lm::wavelet {
namespace detail {

/// Advises the whole 2 MiB pages inside [data, data + bytes) onto transparent
/// huge pages. A hint: where the kernel declines, nothing changes.
inline void advise_huge_pages([[maybe_unused]] const void* data, [[maybe_unused]] std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

/// `size` zeros, on huge pages (for buffers of lm::Image, whose vectors
/// zero-fill).
template <class T>
std::vector<T> image_buffer(std::size_t size) {
  std::vector<T> buffer;
  buffer.reserve(size);
  advise_huge_pages(buffer.data(), size * sizeof(T));
  buffer.resize(size);
  return buffer;
}

}  // namespace detail

/// The allocator of Plane texels. Like std::allocator, except that (1) its
/// buffers are advised onto huge pages and (2) a vector sized without a value
/// (`resize(n)`) leaves its texels unwritten. So the pass that first writes
/// an image-sized buffer is also the one that faults its pages in, each
/// thread its own rows, instead of one thread zeroing it all up front.
template <class T>
struct TexelAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = TexelAllocator<U>;
  };

  TexelAllocator() = default;
  template <class U>
  TexelAllocator(const TexelAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    T* data = std::allocator<T>::allocate(n);
    detail::advise_huge_pages(data, n * sizeof(T));
    return data;
  }
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;  // default-initialised: a float is left unwritten
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T>
using Texels = std::vector<T, TexelAllocator<T>>;

}  // namespace lm::wavelet
