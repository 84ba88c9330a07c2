// The fitted coefficients: names, paper values, a default box core accepts
// everywhere, and which schedules of a sweep they reach.

#include "floatarm/study/coefficients.hpp"

#include <gtest/gtest.h>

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
