// The mean as the reports and the reproduction take it: summed in sorted
// order, so the same values in any order give the same bits.

#include "floatarm/study/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

TEST(Statistics, TheMeanIsSummedInSortedOrderAndNaNWhenEmpty) {
  EXPECT_DOUBLE_EQ(mean({3.0, 1.0, 2.0}), 2.0);
  // (0.3 + 0.2) + 0.1 and (0.1 + 0.2) + 0.3 differ in the last bit; the mean does not.
  const double ascending = (0.1 + 0.2 + 0.3) / 3.0;
  EXPECT_TRUE(testing::same_bits(mean({0.3, 0.2, 0.1}), ascending));
  EXPECT_TRUE(testing::same_bits(mean({0.2, 0.3, 0.1}), ascending));
  EXPECT_TRUE(testing::same_bits(mean({0.3, 0.2, 0.1}), summarize({0.3, 0.2, 0.1}).mean));
  EXPECT_TRUE(std::isnan(mean({})));
}

}  // namespace
}  // namespace floatarm::study
