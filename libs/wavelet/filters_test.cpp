#include "wavelet/filters.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "wavelet/gradient.h"
#include "wavelet/test_images.h"

namespace lm::wavelet {
namespace {

bool is_orthogonal(Filter f) { return f != Filter::Cdf53 && f != Filter::Cdf97; }

TEST(Filters, NamesRoundTripAndUnknownNamesThrow) {
  for (Filter f : all_filters()) EXPECT_EQ(parse_filter(filter_name(f)), f);
  EXPECT_THROW(parse_filter("db2"), lm::Error);
  EXPECT_EQ(parse_mode("symmetric"), Mode::Symmetric);
  EXPECT_THROW(parse_mode("zero"), lm::Error);
  EXPECT_EQ(pywt_name(Filter::D20), "db10");
}

TEST(Filters, DaubechiesTapsAreOrthonormalWithVanishingMoments) {
  // Closed-form properties, independent of where the taps came from:
  // sum h = sqrt 2, sum h_k h_{k+2m} = delta_m, and F/2 vanishing moments of hi.
  for (Filter f : all_filters()) {
    if (!is_orthogonal(f)) continue;
    const FilterBank& b = filter_bank(f);
    const int n = int(b.lo.size());
    double sum = 0.0;
    for (double h : b.lo) sum += h;
    EXPECT_NEAR(sum, std::sqrt(2.0), 1e-14) << filter_name(f);
    for (int m = 0; 2 * m < n; ++m) {
      double dot = 0.0;
      for (int k = 0; k + 2 * m < n; ++k) dot += b.lo[std::size_t(k)] * b.lo[std::size_t(k + 2 * m)];
      EXPECT_NEAR(dot, m == 0 ? 1.0 : 0.0, 1e-14) << filter_name(f) << " shift " << m;
    }
    for (int p = 0; p < n / 2; ++p) {
      double moment = 0.0;
      for (int k = 0; k < n; ++k) moment += std::pow(double(k) / n, p) * b.hi[std::size_t(k)];
      EXPECT_NEAR(moment, 0.0, 1e-12) << filter_name(f) << " moment " << p;
    }
  }
}

TEST(Filters, BiorthogonalPairsPassConstantsAndKillThem) {
  for (Filter f : {Filter::Cdf53, Filter::Cdf97}) {
    const FilterBank& b = filter_bank(f);
    double lo = 0.0, hi = 0.0, hi1 = 0.0;
    for (std::size_t k = 0; k < b.lo.size(); ++k) {
      lo += b.lo[k];
      hi += b.hi[k];
      hi1 += double(k) * b.hi[k];
    }
    // PyWavelets' bior4.4 taps carry ~1e-12 of rounding (its high-pass sums to -1.4e-12).
    EXPECT_NEAR(lo, std::sqrt(2.0), 1e-11);
    EXPECT_NEAR(hi, 0.0, 1e-11);
    EXPECT_NEAR(hi1, 0.0, 1e-10);  // symmetric high-pass: linear ramps give no detail either
  }
}

TEST(Filters, HaarEdgeSitsOnTheDifferenceOfTheTwoTexels) {
  // d(t + 1) = (x[t] - x[t+1]) / sqrt 2 is the Haar detail of the edge t | t+1.
  EXPECT_EQ(filter_bank(Filter::Haar).edge_offsets, std::vector<int>{1});
  EXPECT_EQ(filter_bank(Filter::Cdf53).edge_offsets.size(), 2u);
  EXPECT_EQ(filter_bank(Filter::Cdf97).edge_offsets.size(), 2u);
}

TEST(Filters, LiftingUndecimatedDetailEqualsTheConvolution) {
  // The lifting schemes on both polyphase shifts must reproduce the plain
  // convolution with PyWavelets' dec_hi over the extended line.
  const std::vector<double> x = test::random_values(37, 1, 7);
  for (Filter f : all_filters())
    for (Mode mode : {Mode::Symmetric, Mode::Periodization}) {
      const FilterBank& b = filter_bank(f);
      const std::vector<double> d = undecimated_detail(x, f, mode);
      const long n = long(x.size());
      for (long i = 0; i < n; ++i) {
        double s = 0.0;
        for (long j = 0; j < long(b.hi.size()); ++j) {
          long k = i - j;
          if (mode == Mode::Periodization) {
            k = ((k % n) + n) % n;
          } else {
            k = ((k % (2 * n)) + 2 * n) % (2 * n);
            if (k >= n) k = 2 * n - 1 - k;
          }
          s += b.hi[std::size_t(j)] * x[std::size_t(k)];
        }
        // 1e-12 for cdf97: its lifting constants reproduce pywt's taps to 4e-13.
        EXPECT_NEAR(d[std::size_t(i)], s, f == Filter::Cdf97 ? 1e-12 : 1e-14) << filter_name(f) << " " << mode_name(mode) << " i=" << i;
      }
    }
}

}  // namespace
}  // namespace lm::wavelet
