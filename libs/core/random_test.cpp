#include "core/random.h"

#include <gtest/gtest.h>

namespace lm {
namespace {

TEST(Rng, StreamsArePureFunctionsOfSeedAndKey) {
  Rng a(7, 42), b(7, 42), c(7, 43);
  const double first = a.uniform();
  EXPECT_EQ(first, b.uniform());
  EXPECT_NE(first, c.uniform());
}

TEST(Rng, UniformIsInUnitIntervalWithTheRightMean) {
  Rng rng(1, 2);
  double sum = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  // Standard error of the mean of U(0,1) is 1/sqrt(12 n) ~ 0.0009; allow 5 sigma.
  EXPECT_NEAR(sum / n, 0.5, 0.0046);
}

}  // namespace
}  // namespace lm
