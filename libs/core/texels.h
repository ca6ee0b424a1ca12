// Image-sized buffers that fault in fast and in parallel: the storage of
// every lm::Image channel and lm::wavelet::Plane.
//
// On this suite's machines (VMs) the first touch of 4 KiB pages costs ~3 ms
// of CPU per MiB, as much as many a pass over the texels, and freeing 64 MiB
// of them takes 10-30 ms; on transparent huge pages (2 MiB) the first touch
// costs a fraction of that and the free 0.3 ms. So a buffer is advised onto
// huge pages before anything writes it, and it is first written by many
// threads, each its own pages, instead of value-initialised on one.
#pragma once

#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace lm {
namespace detail {

/// Advises the whole 2 MiB pages inside [data, data + bytes) onto transparent
/// huge pages. A hint: where the kernel declines, nothing changes.
void advise_huge_pages(const void* data, std::size_t bytes);

}  // namespace detail

/// The allocator of texel buffers. Like std::allocator, except that (1) its
/// buffers are advised onto huge pages and (2) a vector sized without a value
/// (`resize(n)`) leaves its texels unwritten, so that the pass that first
/// writes them also faults their pages in, each thread its own.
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

/// `count` texels, every one `value`, written in parallel (TBB) by blocks of
/// whole huge pages. Same values at any thread count. T is float or double.
template <class T>
Texels<T> filled_texels(std::size_t count, T value);

/// `count` texels left unwritten, for a caller that writes every one of them
/// before anything reads one (reading an unwritten texel is undefined).
template <class T>
Texels<T> unwritten_texels(std::size_t count) {
  Texels<T> texels;
  texels.resize(count);
  return texels;
}

}  // namespace lm
