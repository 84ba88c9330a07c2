// The fitted coefficients: names, paper values, a default box core accepts
// everywhere, and which schedules of a sweep they reach.

#include "floatarm/study/coefficients.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "floatarm/core/spec_error.hpp"

namespace floatarm::study {
namespace {

TEST(Coefficients, NamesRoundTripAndMatchTheMembers) {
  for (Coefficient c : kAllCoefficients) {
    EXPECT_EQ(coefficient_from_name(to_string(c)), c);
    core::HeuristicCoefficients h;
    set(h, c, 123.0);
    EXPECT_EQ(get(h, c), 123.0);
  }
  EXPECT_FALSE(coefficient_from_name("A0").has_value());
  core::HeuristicCoefficients h;
  set(h, Coefficient::TLast, 97.0);
  EXPECT_EQ(h.t_last, 97.0);
  EXPECT_EQ(paper_value(Coefficient::A2), 15.0);
  EXPECT_EQ(paper_value(Coefficient::K1), 0.002);
}

TEST(Coefficients, TheTableHasThePapersValuesAndTheDocumentedBounds) {
  // docs/study.md's table, and the paper's values (§9.1) as core has them.
  const std::vector<std::string_view> names = {"a0", "a1", "a2",      "k0",    "k1",
                                               "c0", "c1", "divisor", "t_last"};
  const std::vector<double> paper = {55, 35, 15, 1.2, 0.002, 25, 60, 20, 96};
  const std::vector<Bounds> bounds = {{20, 65}, {0, 35},  {1, 100}, {0.5, 2.0}, {-0.002, 0.002},
                                      {1, 60},  {20, 90}, {5, 60},  {80, 100}};
  ASSERT_EQ(kCoefficientTable.size(), names.size());
  for (std::size_t i = 0; i < kCoefficientTable.size(); ++i) {
    const CoefficientInfo& row = kCoefficientTable[i];
    EXPECT_EQ(row.name, names[i]);
    EXPECT_EQ(kAllCoefficients[i], row.coefficient);
    EXPECT_EQ(&info(row.coefficient), &row);
    EXPECT_EQ(paper_value(row.coefficient), paper[i]) << row.name;
    EXPECT_EQ(default_bounds(row.coefficient).lower, bounds[i].lower) << row.name;
    EXPECT_EQ(default_bounds(row.coefficient).upper, bounds[i].upper) << row.name;
    EXPECT_FALSE(row.symbol.empty() || row.unit.empty() || row.equation.empty() ||
                 row.meaning.empty())
        << row.name;
  }
  EXPECT_EQ(info(Coefficient::TLast).symbol, "T_last");
  EXPECT_EQ(info(Coefficient::K1).unit, "1/%");
}

// core's validate() (below study, so not reading the table) names each
// coefficient as the table does.
TEST(Coefficients, CoreNamesANonFiniteCoefficientAsTheTableDoes) {
  for (const CoefficientInfo& c : kCoefficientTable) {
    core::HeuristicCoefficients h;
    set(h, c.coefficient, std::nan(""));
    try {
      core::validate(h, "schedule.coefficients");
      ADD_FAILURE() << c.name << ": no error";
    } catch (const core::SpecError& e) {
      EXPECT_EQ(e.field(), "schedule.coefficients." + std::string(c.name));
    }
  }
}

TEST(Coefficients, EveryCornerOfTheDefaultBoxIsAValidHeuristic) {
  // The constraints of core's validate() are linear, so the corners cover the whole box.
  for (unsigned mask = 0; mask < (1u << kAllCoefficients.size()); ++mask) {
    core::HeuristicCoefficients h;
    for (std::size_t i = 0; i < kAllCoefficients.size(); ++i) {
      const Bounds b = default_bounds(kAllCoefficients[i]);
      set(h, kAllCoefficients[i], (mask >> i) & 1u ? b.upper : b.lower);
    }
    EXPECT_NO_THROW(core::validate(h)) << "corner " << mask;
  }
  for (Coefficient c : kAllCoefficients) {
    const Bounds b = default_bounds(c);
    EXPECT_LE(b.lower, paper_value(c)) << to_string(c);
    EXPECT_GE(b.upper, paper_value(c)) << to_string(c);
  }
}

TEST(Coefficients, ApplyReachesEveryHeuristicScheduleOfASweep) {
  SweepSpec sweep;
  sweep.axes.schedules =
      std::vector<core::UpdateSchedule>{core::HeuristicUpdates{}, core::FixedUpdates{}};
  sweep.base.servoing.own_schedule = true;
  sweep.base.servoing.schedule = core::HeuristicUpdates{};
  EXPECT_TRUE(uses_heuristic(sweep));
  apply_coefficients(sweep, {{Coefficient::A0, 50.0}, {Coefficient::C1, 70.0}});
  const auto& h = std::get<core::HeuristicUpdates>((*sweep.axes.schedules)[0]).coefficients;
  EXPECT_EQ(h.a0, 50.0);
  EXPECT_EQ(h.c1, 70.0);
  EXPECT_EQ(h.a1, 35.0);
  EXPECT_EQ(std::get<core::HeuristicUpdates>(sweep.base.servoing.schedule).coefficients.a0, 50.0);
  EXPECT_TRUE(std::holds_alternative<core::FixedUpdates>((*sweep.axes.schedules)[1]));

  SweepSpec fixed;
  fixed.axes.schedules = std::vector<core::UpdateSchedule>{core::FixedUpdates{}};
  EXPECT_FALSE(uses_heuristic(fixed));
  fixed.base.servoing.own_schedule = true;
  EXPECT_TRUE(uses_heuristic(fixed));  // the servos' own heuristic schedule
}

}  // namespace
}  // namespace floatarm::study
