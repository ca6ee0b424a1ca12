#include "wavelet/dwt2.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "core/error.h"
#include "wavelet/line_transform.h"
#include "wavelet/storage.h"

namespace lm::wavelet {
namespace {

// Columns are gathered in blocks so that each row of the image is read a
// cache line at a time rather than one float per line.
constexpr int kColumnBlock = 16;

// Filters the first `n` entries of each selected line of `buf` (stride `stride`
// between rows) and writes lo to [0, m) and hi to [m, 2m) of the same line.
template <class T>
struct ColumnScratch {
  std::vector<T> lines, out, z;
};

template <class T>
void transform_columns(std::vector<T>& buf, std::size_t stride, int columns, int n, Filter filter, Mode mode) {
  const int m = band_length(n, filter, mode);
  // Line strides off a power of two, so that the lines of a block do not all
  // fall into the same cache set.
  const std::size_t in_stride = std::size_t(n) + 16, out_stride = std::size_t(2 * m) + 16;
  const int blocks = (columns + kColumnBlock - 1) / kColumnBlock;
  // Scratch per thread, not per task: large fresh allocations cost page faults.
  tbb::enumerable_thread_specific<ColumnScratch<T>> scratch;
  tbb::parallel_for(tbb::blocked_range<int>(0, blocks), [&](const tbb::blocked_range<int>& range) {
    ColumnScratch<T>& local = scratch.local();
    local.lines.resize(kColumnBlock * in_stride);
    local.out.resize(kColumnBlock * out_stride);
    std::vector<T>& lines = local.lines;
    std::vector<T>& out = local.out;
    std::vector<T>& z = local.z;
    for (int block = range.begin(); block != range.end(); ++block) {
      const int x0 = block * kColumnBlock, width = std::min(kColumnBlock, columns - x0);
      for (int y = 0; y < n; ++y) {
        const T* row = buf.data() + std::size_t(y) * stride + std::size_t(x0);
        for (int c = 0; c < width; ++c) lines[std::size_t(c) * in_stride + std::size_t(y)] = row[c];
      }
      for (int c = 0; c < width; ++c) {
        T* o = out.data() + std::size_t(c) * out_stride;
        detail::dwt_line(lines.data() + std::size_t(c) * in_stride, n, filter, mode, o, o + m, z);
      }
      for (int y = 0; y < 2 * m; ++y) {
        T* row = buf.data() + std::size_t(y) * stride + std::size_t(x0);
        for (int c = 0; c < width; ++c) row[c] = out[std::size_t(c) * out_stride + std::size_t(y)];
      }
    }
  });
}

template <class T>
void transform_rows(std::vector<T>& buf, std::size_t stride, int rows, int n, Filter filter, Mode mode) {
  const int m = band_length(n, filter, mode);
  tbb::enumerable_thread_specific<std::vector<T>> scratch;
  tbb::parallel_for(tbb::blocked_range<int>(0, rows, 8), [&](const tbb::blocked_range<int>& range) {
    std::vector<T>& z = scratch.local();
    for (int y = range.begin(); y != range.end(); ++y) {
      // dwt_line reads the whole row into z before it writes: in place is safe.
      T* row = buf.data() + std::size_t(y) * stride;
      detail::dwt_line(row, n, filter, mode, row, row + m, z);
    }
  });
}

template <class T>
Plane<T> quadrant(const Plane<T>& packed, int x0, int y0, int w, int h) {
  Plane<T> band(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) band.at(x, y) = packed.at(x0 + x, y0 + y);
  return band;
}

}  // namespace

template <class T>
Plane<T> dwt2_packed(Plane<T> image, Filter filter, Mode mode) {
  const int w = image.width, h = image.height;
  if (w <= 0 || h <= 0) throw Error("dwt2: empty image");
  const int mw = band_length(w, filter, mode), mh = band_length(h, filter, mode);
  Plane<T> packed;
  packed.width = 2 * mw;
  packed.height = 2 * mh;
  if (packed.width == w && packed.height == h) {
    packed.texels = std::move(image.texels);
  } else {
    packed.texels = detail::image_buffer<T>(std::size_t(packed.width) * std::size_t(packed.height));
    for (int y = 0; y < h; ++y)
      std::copy_n(image.texels.begin() + std::ptrdiff_t(y) * w, w,
                  packed.texels.begin() + std::ptrdiff_t(y) * packed.width);
    image.texels = std::vector<T>();
  }
  const std::size_t stride = std::size_t(packed.width);
  transform_columns(packed.texels, stride, w, h, filter, mode);
  transform_rows(packed.texels, stride, packed.height, w, filter, mode);
  return packed;
}

template <class T>
Bands<T> dwt2(const Plane<T>& image, Filter filter, Mode mode) {
  const Plane<T> packed = dwt2_packed(image, filter, mode);
  const int mw = packed.width / 2, mh = packed.height / 2;
  return {quadrant(packed, 0, 0, mw, mh), quadrant(packed, mw, 0, mw, mh), quadrant(packed, 0, mh, mw, mh),
          quadrant(packed, mw, mh, mw, mh)};
}

template Plane<float> dwt2_packed(Plane<float>, Filter, Mode);
template Plane<double> dwt2_packed(Plane<double>, Filter, Mode);
template Bands<float> dwt2(const Plane<float>&, Filter, Mode);
template Bands<double> dwt2(const Plane<double>&, Filter, Mode);

Image band_image(const Image& lightmap, Filter filter, Mode mode) {
  const int mw = band_length(lightmap.width, filter, mode), mh = band_length(lightmap.height, filter, mode);
  Image bands;
  bands.width = mw;
  bands.height = mh;
  static const char* kBands[] = {"LL", "LH", "HL", "HH"};
  for (const char* band : kBands)
    for (const char* c : {"R", "G", "B"}) bands.add_channel(std::string(band) + "." + c);
  for (int c = 0; c < 3; ++c) {
    const char* name = c == 0 ? "R" : c == 1 ? "G" : "B";
    Plane<float> plane(0, 0);
    plane.width = lightmap.width;
    plane.height = lightmap.height;
    plane.texels = lightmap.channel(name).texels;
    const Plane<float> packed = dwt2_packed(std::move(plane), filter, mode);
    for (int b = 0; b < 4; ++b) {
      const int x0 = (b & 1) ? mw : 0, y0 = (b & 2) ? mh : 0;
      std::vector<float>& out = bands.channel(std::string(kBands[b]) + "." + name).texels;
      for (int y = 0; y < mh; ++y)
        std::copy_n(packed.texels.begin() + std::ptrdiff_t(y0 + y) * packed.width + x0, mw,
                    out.begin() + std::ptrdiff_t(y) * mw);
    }
  }
  return bands;
}

}  // namespace lm::wavelet
