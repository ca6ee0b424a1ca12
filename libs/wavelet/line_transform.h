// One-dimensional building blocks shared by the decimated transform (dwt2.h)
// and the undecimated edge energies (gradient.h): boundary extension into a
// padded line buffer, the lifting schemes (in place on that buffer) and the
// convolutions, all with PyWavelets' index conventions:
//   symmetric:     out[o] = sum_j f[j] x_ext[1 + 2o - j],   o < (N + F - 1)/2
//   periodization: out[o] = sum_j f[j] x'[(F/2 + 2o - j) mod N'], o < N'/2,
// where x_ext reflects about the half-sample (x[-1] = x[0]) and x' is x with
// its last sample repeated when N is odd. Internal header of lm::wavelet.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "wavelet/filters.h"

namespace lm::wavelet::detail {

inline long floor_mod(long n, long period) {
  const long m = n % period;
  return m < 0 ? m + period : m;
}

/// Index into x[0, n) of sample `i` of the whole-line extension of `mode`.
/// `pywt_period` selects PyWavelets' periodization (odd n padded to n + 1 by
/// repeating the last sample) rather than a plain period of n.
inline long extended_index(long i, long n, Mode mode, bool pywt_period) {
  if (mode == Mode::Periodization) {
    const long period = pywt_period ? n + n % 2 : n;
    const long m = floor_mod(i, period);
    return m < n ? m : n - 1;
  }
  const long m = floor_mod(i, 2 * n);
  return m < n ? m : 2 * n - 1 - m;
}

/// Lifting offsets: the low-pass of PyWavelets index i (buffer coordinates)
/// ends at z[i - kLow] (even), the high-pass at z[i - kLow + 1] (odd).
inline int lifting_offset(Filter filter) {
  switch (filter) {
    case Filter::D4: return 3;
    case Filter::Cdf53: return 3;
    case Filter::Cdf97: return 5;
    default: return 0;
  }
}

/// High-pass offset (differs from the low-pass one for D4 only).
inline int lifting_offset_high(Filter filter) { return filter == Filter::D4 ? 1 : lifting_offset(filter); }

// CDF 9/7 lifting constants, fitted in double to PyWavelets' bior4.4 taps
// (they agree to 4e-13; the closed forms of Daubechies & Sweldens give the same).
inline constexpr double kCdf97Alpha = -1.5861343420588125;
inline constexpr double kCdf97Beta = -0.052980118572917546;
inline constexpr double kCdf97Gamma = 0.882911075530788;
inline constexpr double kCdf97Delta = 0.4435068520442934;
inline constexpr double kCdf97Zeta = 1.1496043988600564;

/// Symmetric lifting pair of steps on interleaved s = z[2l], d = z[2l+1]:
/// predict d[l] += c (s[l] + s[l+1]), update s[l] += c (d[l-1] + d[l]).
/// The pairs at the ends lack a neighbour and are left stale (the callers pad).
template <class T>
void predict_symmetric(T* z, int pairs, T c) {
  for (int l = 0; l + 1 < pairs; ++l) z[2 * l + 1] += c * (z[2 * l] + z[2 * l + 2]);
}
template <class T>
void update_symmetric(T* z, int pairs, T c) {
  for (int l = pairs - 1; l >= 1; --l) z[2 * l] += c * (z[2 * l - 1] + z[2 * l + 1]);
}

/// The forward lifting scheme of `filter` (D4, Cdf53 or Cdf97), in place on
/// z[0, 2 * pairs): split (even/odd), update/predict steps, normalize. The
/// high-pass comes out negated to PyWavelets' sign convention.
template <class T>
void lift_forward(Filter filter, T* z, int pairs) {
  if (filter == Filter::D4) {
    const T r3 = T(std::sqrt(3.0));
    for (int l = 0; l < pairs; ++l) z[2 * l] += r3 * z[2 * l + 1];  // update 1
    for (int l = pairs - 1; l >= 1; --l)                             // predict
      z[2 * l + 1] -= (r3 / T(4)) * z[2 * l] + ((r3 - T(2)) / T(4)) * z[2 * l - 2];
    for (int l = 0; l + 1 < pairs; ++l) z[2 * l] -= z[2 * l + 3];  // update 2
    const T ks = T((std::sqrt(3.0) - 1.0) / std::sqrt(2.0));
    const T kd = T(-(std::sqrt(3.0) + 1.0) / std::sqrt(2.0));
    for (int l = 0; l < pairs; ++l) {  // normalize
      z[2 * l] *= ks;
      z[2 * l + 1] *= kd;
    }
    return;
  }
  T ks, kd;
  if (filter == Filter::Cdf53) {
    predict_symmetric(z, pairs, T(-0.5));
    update_symmetric(z, pairs, T(0.25));
    ks = T(std::sqrt(2.0));
    kd = T(-1.0 / std::sqrt(2.0));
  } else {
    predict_symmetric(z, pairs, T(kCdf97Alpha));
    update_symmetric(z, pairs, T(kCdf97Beta));
    predict_symmetric(z, pairs, T(kCdf97Gamma));
    update_symmetric(z, pairs, T(kCdf97Delta));
    ks = T(kCdf97Zeta);
    kd = T(-1.0 / kCdf97Zeta);
  }
  for (int l = 0; l < pairs; ++l) {
    z[2 * l] *= ks;
    z[2 * l + 1] *= kd;
  }
}

/// Padding beyond the filter support that keeps the stale end pairs of the
/// lifting steps out of every output read.
inline constexpr int kLiftingMargin = 8;

/// The longest filter (d20).
inline constexpr int kMaxTaps = 20;

/// z[k] = x_ext[k + base] for k in [0, length): the interior is copied, only
/// the padding goes through extended_index (PyWavelets' periodization).
template <class T>
void fill_extended(const T* x, long n, Mode mode, long base, long length, T* z) {
  const long begin = std::clamp(-base, 0L, length), end = std::clamp(n - base, begin, length);
  for (long k = 0; k < begin; ++k) z[k] = x[extended_index(k + base, n, mode, true)];
  std::copy(x + (begin + base), x + (end + base), z + begin);
  for (long k = end; k < length; ++k) z[k] = x[extended_index(k + base, n, mode, true)];
}

/// One level of the decimated transform of x[0, n) into lo[0, m), hi[0, m),
/// m = band_length(n, filter, mode), exactly as pywt.dwt. `z` is scratch.
template <class T>
void dwt_line(const T* x, int n, Filter filter, Mode mode, T* lo, T* hi, std::vector<T>& z) {
  const FilterBank& bank = filter_bank(filter);
  const int f = int(bank.lo.size());
  const int m = band_length(n, filter, mode);
  const long c0 = mode == Mode::Symmetric ? 1 : f / 2;  // PyWavelets' first output index
  long q = 0;
  if (bank.is_lifting) {
    q = kLiftingMargin;
    if (floor_mod(lifting_offset(filter) - f + 1 - q, 2) != 0) ++q;
  }
  const long base = c0 - f + 1 - q;
  long length = c0 + 2L * m - 2 - base + 1 + q;
  length += length % 2;
  z.resize(std::size_t(length));
  fill_extended(x, n, mode, base, length, z.data());
  if (bank.is_lifting) {
    lift_forward(filter, z.data(), int(length / 2));
    const long kl = lifting_offset(filter), kh = lifting_offset_high(filter);
    for (int o = 0; o < m; ++o) {
      const long i = c0 + 2L * o - base;
      lo[o] = z[std::size_t(i - kl)];
      hi[o] = z[std::size_t(i - kh + 1)];
    }
    return;
  }
  T tl[kMaxTaps], th[kMaxTaps];
  for (int j = 0; j < f; ++j) {
    tl[j] = T(bank.lo[std::size_t(j)]);
    th[j] = T(bank.hi[std::size_t(j)]);
  }
  for (int o = 0; o < m; ++o) {
    const T* end = z.data() + (c0 + 2L * o - base);
    T sl = 0, sh = 0;
    for (int j = 0; j < f; ++j) {
      sl += tl[j] * end[-j];
      sh += th[j] * end[-j];
    }
    lo[o] = sl;
    hi[o] = sh;
  }
}

/// The undecimated high-pass d(i) = sum_j hi[j] z[i - j] for i in [first, first + count),
/// all in buffer coordinates (first >= F - 1 + kLiftingMargin + 1, and the buffer
/// extends kLiftingMargin + 2 samples past the last i). Lifting filters run the
/// lifting scheme on both polyphase shifts of z (scratch copies a and b).
template <class T>
void undecimated_detail(Filter filter, const std::vector<T>& z, long first, long count, T* d,
                        std::vector<T>& a, std::vector<T>& b) {
  const FilterBank& bank = filter_bank(filter);
  if (!bank.is_lifting) {
    const int f = int(bank.hi.size());
    for (long k = 0; k < count; ++k) {
      const T* end = z.data() + first + k;
      T s = 0;
      for (int j = 0; j < f; ++j) s += T(bank.hi[std::size_t(j)]) * end[-j];
      d[k] = s;
    }
    return;
  }
  a.assign(z.begin(), z.end());
  b.assign(z.begin() + 1, z.end());
  lift_forward(filter, a.data(), int(a.size() / 2));
  lift_forward(filter, b.data(), int(b.size() / 2));
  const long kh = lifting_offset_high(filter);
  for (long k = 0; k < count; ++k) {
    const long i = first + k;
    d[k] = floor_mod(i - kh, 2) == 0 ? a[std::size_t(i - kh + 1)] : b[std::size_t(i - kh)];
  }
}

}  // namespace lm::wavelet::detail
