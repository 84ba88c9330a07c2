// Axis values: lists, ranges by step (with the floating-point end included)
// and by count (linear and logarithmic), and the errors naming the field.

#include "floatarm/study/values.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "floatarm/core/spec_error.hpp"

namespace floatarm::study {
namespace {

std::string field_of(const Values& values) {
  try {
    value_count(values, "axes.mass_ratios");
  } catch (const core::SpecError& e) {
    return e.field();
  }
  return "";
}

TEST(Values, AListIsItsOwnValuesInOrder) {
  const std::vector<double> v = expand_values(ValueList{3.0, 1.0, 2.0}, "x");
  EXPECT_EQ(v, (std::vector<double>{3.0, 1.0, 2.0}));
  EXPECT_EQ(value_count(ValueList{3.0, 1.0, 2.0}, "x"), 3u);
}

TEST(Values, AStepRangeIncludesAnEndThatRoundOffMisses) {
  // 0.3 / 0.1 = 2.9999999999999996 and 3 · 0.1 = 0.30000000000000004: still 4 values ending at 0.3.
  const std::vector<double> v = expand_values(StepRange{0.0, 0.3, 0.1}, "x");
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v.back(), 0.3);
  EXPECT_EQ(v[1], 0.1);
  const std::vector<double> w = expand_values(StepRange{0.1, 0.7, 0.1}, "x");
  ASSERT_EQ(w.size(), 7u);
  EXPECT_EQ(w.back(), 0.7);
}

TEST(Values, AStepRangeStopsBeforeAnEndItDoesNotReach) {
  const std::vector<double> v = expand_values(StepRange{0.0, 1.0, 0.3}, "x");
  ASSERT_EQ(v.size(), 4u);  // 0, 0.3, 0.6, 0.9
  EXPECT_NEAR(v.back(), 0.9, 1e-15);
  EXPECT_LT(v.back(), 1.0);
}

TEST(Values, AStepRangeWithFromEqualToToIsOneValue) {
  EXPECT_EQ(expand_values(StepRange{2.0, 2.0, 0.5}, "x"), std::vector<double>{2.0});
}

TEST(Values, ACountRangeHitsBothEndsExactly) {
  const std::vector<double> v = expand_values(CountRange{0.1, 0.3, 3, false}, "x");
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v.front(), 0.1);
  EXPECT_EQ(v.back(), 0.3);
  EXPECT_NEAR(v[1], 0.2, 1e-16);
}

TEST(Values, ALogCountRangeIsGeometric) {
  const std::vector<double> v = expand_values(CountRange{1.0, 1000.0, 4, true}, "x");
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v.front(), 1.0);
  EXPECT_EQ(v.back(), 1000.0);
  EXPECT_NEAR(v[1], 10.0, 1e-12);
  EXPECT_NEAR(v[2], 100.0, 1e-10);
}

TEST(Values, ACountOfOneIsTheStart) {
  EXPECT_EQ(expand_values(CountRange{5.0, 9.0, 1, false}, "x"), std::vector<double>{5.0});
}

TEST(Values, AHugeRangeIsCountedWithoutBeingExpanded) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(value_count(StepRange{0.0, 1e12, 1.0}, "x"), 1000000000001u);
  EXPECT_EQ(value_count(StepRange{0.0, 1.0, 1e-300}, "x"), kUncountable);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.1);
}

TEST(Values, ErrorsNameTheField) {
  EXPECT_EQ(field_of(StepRange{0.0, 1.0, 0.0}), "axes.mass_ratios.step");
  EXPECT_EQ(field_of(StepRange{0.0, 1.0, -1.0}), "axes.mass_ratios.step");
  EXPECT_EQ(field_of(StepRange{2.0, 1.0, 0.5}), "axes.mass_ratios.to");
  EXPECT_EQ(field_of(StepRange{NAN, 1.0, 0.5}), "axes.mass_ratios.from");
  EXPECT_EQ(field_of(ValueList{}), "axes.mass_ratios");
  EXPECT_EQ(field_of(ValueList{1.0, INFINITY}), "axes.mass_ratios[1]");
  EXPECT_EQ(field_of(CountRange{0.0, 1.0, 0, false}), "axes.mass_ratios.count");
  EXPECT_EQ(field_of(CountRange{0.0, 10.0, 3, true}), "axes.mass_ratios.from");
  EXPECT_EQ(field_of(CountRange{1.0, -1.0, 3, true}), "axes.mass_ratios.to");
  EXPECT_EQ(field_of(StepRange{0.0, 1.0, 0.5}), "");
}

}  // namespace
}  // namespace floatarm::study
