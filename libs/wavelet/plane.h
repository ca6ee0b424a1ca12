// A single-channel image of float or double, row-major: the working form of
// one lightmap channel inside lm::wavelet.
#pragma once

#include <cstddef>

#include "core/texels.h"

namespace lm::wavelet {

template <class T>
struct Plane {
  int width = 0;
  int height = 0;
  /// width × height values, row-major (texel (x, y) at y*width + x); on huge
  /// pages, and unwritten after a value-less resize (core/texels.h).
  Texels<T> texels;

  Plane() = default;
  Plane(int w, int h, T fill = T(0)) : width(w), height(h), texels(filled_texels(std::size_t(w) * std::size_t(h), fill)) {}
  T& at(int x, int y) { return texels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  T at(int x, int y) const { return texels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

}  // namespace lm::wavelet
