#include "floatarm/core/update_schedule.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace floatarm::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Coefficients with T_u = a0 exactly (no R_M or Δe dependence), for hand-made cases.
HeuristicCoefficients constant_start(double t_u) {
  HeuristicCoefficients c;
  c.a0 = t_u;
  c.a1 = 0.0;
  c.k0 = 1.0;
  c.k1 = 0.0;
  return c;
}

void expect_strictly_increasing(const std::vector<double>& v) {
  for (std::size_t i = 1; i < v.size(); ++i) EXPECT_GT(v[i], v[i - 1]) << "at " << i;
}

void expect_throws_naming(const std::function<void()>& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one naming " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------
// Eqs 43 and 44 (Fig. 14 and 15)

TEST(UpdateSchedule, StartTimeEq43) {
  // 2^0 = 1, 2^-1 = 1/2, 2^-2 = 1/4, 2^-inf = 0.
  EXPECT_DOUBLE_EQ(update_start_percent(0.0), 55.0);
  EXPECT_DOUBLE_EQ(update_start_percent(15.0), 72.5);
  EXPECT_DOUBLE_EQ(update_start_percent(30.0), 81.25);
  EXPECT_DOUBLE_EQ(update_start_percent(kInf), 90.0);
  // Fig. 14's shape: increasing, steepest at small R_M.
  double previous = 0.0;
  double previous_slope = kInf;
  for (double r = 1.0; r <= 100.0; r += 1.0) {
    const double t = update_start_percent(r);
    EXPECT_GT(t, previous);
    if (r > 1.0) {
      EXPECT_LT(t - previous, previous_slope);
      previous_slope = t - previous;
    }
    previous = t;
  }
}

TEST(UpdateSchedule, DistanceFactorEq44RunsFrom1p2To0p8) {
  EXPECT_DOUBLE_EQ(distance_factor(0.0), 1.2);
  EXPECT_DOUBLE_EQ(distance_factor(100.0), 1.0);
  EXPECT_DOUBLE_EQ(distance_factor(200.0), 0.8);
  EXPECT_NEAR(distance_factor(50.0) - distance_factor(25.0), -0.05, 1e-15);  // linear
  expect_throws_naming([] { distance_factor(200.5); }, "delta_e_percent");
  expect_throws_naming([] { distance_factor(-1.0); }, "delta_e_percent");
}

// ---------------------------------------------------------------------------------------
// The worked values of docs/paper-reading.md §8 (paper coefficients, T_last = 96)

TEST(UpdateSchedule, WorkedValueMassRatio3) {
  const auto h = heuristic_sequence(3.0, 100.0);
  EXPECT_NEAR(h.k_t, 1.0, 1e-15);
  EXPECT_NEAR(h.t_u_percent, 59.53, 0.005);
  ASSERT_EQ(h.times_percent.size(), 14u);
  EXPECT_NEAR(h.times_percent.front(), 56.42, 0.005);
  EXPECT_DOUBLE_EQ(h.times_percent.back(), 96.0);
  EXPECT_FALSE(h.t_u_clamped || h.linear_fallback || h.stretched || h.steps_capped);
}

TEST(UpdateSchedule, WorkedValueMassRatio25) {
  const auto h = heuristic_sequence(25.0, 100.0);
  EXPECT_NEAR(h.t_u_percent, 78.98, 0.005);
  ASSERT_EQ(h.times_percent.size(), 6u);
  EXPECT_NEAR(h.times_percent.front(), 74.88, 0.005);
  EXPECT_DOUBLE_EQ(h.times_percent.back(), 96.0);
}

TEST(UpdateSchedule, UpdateTimesPercentUsesTheHeuristic) {
  const auto times = update_times_percent(HeuristicUpdates{}, 3.0, 100.0);
  ASSERT_EQ(times.size(), 14u);
  EXPECT_NEAR(times.front(), 56.42, 0.005);
  EXPECT_DOUBLE_EQ(times.back(), 96.0);
}

// ---------------------------------------------------------------------------------------
// Structure of eqs 45–50 (Fig. 16)

TEST(UpdateSchedule, SequenceStructure) {
  for (double r : {1.0, 3.0, 10.0, 25.0, 60.0}) {
    for (double de : {20.0, 100.0, 180.0}) {
      const auto h = heuristic_sequence(r, de);
      SCOPED_TRACE("R_M " + std::to_string(r) + " delta_e " + std::to_string(de));
      const auto n = static_cast<std::size_t>(h.n_k) + 1;
      ASSERT_EQ(h.reference_k_percent.size(), n);
      ASSERT_EQ(h.unshifted_percent.size(), n);
      // Eq 48: reference spacing T_u / 20; eq 49: the reference reaches T_last, one step less
      // does not.
      EXPECT_NEAR(h.delta_k_percent, h.t_u_percent / 20.0, 1e-12);
      EXPECT_GE(h.reference_k_percent.back(), 96.0 - 1e-9);
      EXPECT_LT(h.reference_k_percent.back() - h.delta_k_percent, 96.0);
      // Eq 46 at k = T_u is T_u, and S_u stays below its asymptote 2 T_u.
      EXPECT_DOUBLE_EQ(h.unshifted_percent.front(), h.t_u_percent);
      for (double s : h.unshifted_percent) EXPECT_LT(s, 2.0 * h.t_u_percent);
      // Eq 47.
      EXPECT_NEAR(h.c_f_percent, 25.0 + h.t_u_percent - 60.0, 1e-12);
      // Updates get more frequent as the movement progresses.
      expect_strictly_increasing(h.times_percent);
      for (std::size_t i = 2; i < h.times_percent.size(); ++i) {
        EXPECT_LT(h.times_percent[i] - h.times_percent[i - 1],
                  h.times_percent[i - 1] - h.times_percent[i - 2]);
      }
      EXPECT_DOUBLE_EQ(h.times_percent.back(), 96.0);
      if (!h.stretched) {
        // Eq 50: every element moved by the same shift.
        for (std::size_t i = 0; i < n; ++i) {
          EXPECT_NEAR(h.times_percent[i], h.unshifted_percent[i] - h.shift_percent, 1e-12);
        }
      }
    }
  }
}

TEST(UpdateSchedule, HandComputedSequence) {
  // T_u = 80, c_f = 25 + 20 = 45, Δk = 4, N_k = ceil(16 / 4) = 4: k − T_u = 0, 4, ..., 16.
  const auto h = heuristic_sequence(3.0, 100.0, constant_start(80.0));
  ASSERT_EQ(h.n_k, 4);
  const double s_last = 80.0 * (2.0 - std::pow(2.0, -16.0 / 45.0));
  EXPECT_NEAR(h.shift_percent, s_last - 96.0, 1e-12);
  EXPECT_NEAR(h.times_percent[0], 80.0 - (s_last - 96.0), 1e-12);
  EXPECT_NEAR(h.times_percent[2], 80.0 * (2.0 - std::pow(2.0, -8.0 / 45.0)) - (s_last - 96.0),
              1e-12);
}

TEST(UpdateSchedule, CeilingIgnoresRoundOff) {
  // (96 − 76.8) / (76.8 / 20) is 5 exactly but 5.000000000000001 in floating point.
  const auto h = heuristic_sequence(3.0, 100.0, constant_start(76.8));
  EXPECT_EQ(h.n_k, 5);
  EXPECT_EQ(h.times_percent.size(), 6u);
}

// ---------------------------------------------------------------------------------------
// Edge cases (docs/update-schedule.md)

TEST(UpdateSchedule, StartBeyondLastUpdateIsClampedToOneUpdateAtTLast) {
  // R_M = 100, Δe = 0: T_u = 1.2 · (55 + 35 (1 − 2^(−100/15))) ≈ 107.6 > 96.
  const auto h = heuristic_sequence(100.0, 0.0);
  EXPECT_GT(h.k_t * h.t_u_base_percent, 96.0);
  EXPECT_TRUE(h.t_u_clamped);
  EXPECT_DOUBLE_EQ(h.t_u_percent, 96.0);
  EXPECT_EQ(h.n_k, 0);
  ASSERT_EQ(h.times_percent.size(), 1u);
  EXPECT_DOUBLE_EQ(h.times_percent[0], 96.0);
}

TEST(UpdateSchedule, NoStepsWhenStartEqualsLast) {
  const auto h = heuristic_sequence(3.0, 100.0, constant_start(96.0));
  EXPECT_FALSE(h.t_u_clamped);
  EXPECT_EQ(h.n_k, 0);
  EXPECT_EQ(h.times_percent, std::vector<double>{96.0});
}

TEST(UpdateSchedule, NegativeShiftStretchKeepsStartAndEnd) {
  // R_M = 3, Δe = 200: T_u = 0.8 · 59.53 = 47.62 and S_u(last) < 96, so eq 50's shift < 0.
  const auto h = heuristic_sequence(3.0, 200.0);
  ASSERT_LT(h.shift_percent, 0.0);
  EXPECT_TRUE(h.stretched);
  EXPECT_DOUBLE_EQ(h.times_percent.front(), h.t_u_percent);
  EXPECT_DOUBLE_EQ(h.times_percent.back(), 96.0);
  EXPECT_EQ(h.times_percent.size(), static_cast<std::size_t>(h.n_k) + 1);
  expect_strictly_increasing(h.times_percent);
  // The stretch is affine: ratios of gaps are those of the unshifted sequence.
  const auto& s = h.unshifted_percent;
  const auto& t = h.times_percent;
  EXPECT_NEAR((t[2] - t[1]) / (t[1] - t[0]), (s[2] - s[1]) / (s[1] - s[0]), 1e-12);
}

TEST(UpdateSchedule, NegativeShiftLaterIsEq50AsPrinted) {
  const auto h = heuristic_sequence(3.0, 200.0, {}, NegativeShift::ShiftLater);
  ASSERT_LT(h.shift_percent, 0.0);
  EXPECT_FALSE(h.stretched);
  EXPECT_NEAR(h.times_percent.front(), h.t_u_percent - h.shift_percent, 1e-12);
  EXPECT_GT(h.times_percent.front(), h.t_u_percent);
  EXPECT_DOUBLE_EQ(h.times_percent.back(), 96.0);
  HeuristicUpdates schedule;
  schedule.negative_shift = NegativeShift::ShiftLater;
  EXPECT_EQ(update_times_percent(schedule, 3.0, 200.0), h.times_percent);
}

TEST(UpdateSchedule, NonPositiveTimeConstantFallsBackToTheLinearReference) {
  for (double c0 : {-20.0, -100.0}) {  // c_f = c0 + (80 − 60): 0 and −80
    auto c = constant_start(80.0);
    c.c0 = c0;
    const auto h = heuristic_sequence(3.0, 100.0, c);
    EXPECT_TRUE(h.linear_fallback);
    // S_u(k) = k: T_u + iΔk shifted so the last is T_last, evenly spaced by Δk = 4.
    ASSERT_EQ(h.times_percent.size(), 5u);
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_NEAR(h.times_percent[i], 80.0 + 4.0 * static_cast<double>(i), 1e-12);
    }
  }
}

TEST(UpdateSchedule, InstantsBelowZeroAreClippedToZero) {
  // c_f < 0 (linear) with divisor 0.5: Δk = 2 T_u, N_k = 1, the first update lands at
  // 96 − 2 T_u < 0.
  auto c = constant_start(60.0);
  c.c0 = -100.0;
  c.divisor = 0.5;
  const auto h = heuristic_sequence(3.0, 100.0, c);
  EXPECT_TRUE(h.clipped_below_zero);
  EXPECT_EQ(h.times_percent, (std::vector<double>{0.0, 96.0}));
}

TEST(UpdateSchedule, TinyStartIsCappedInSteps) {
  const auto h = heuristic_sequence(3.0, 100.0, constant_start(1e-6));
  EXPECT_TRUE(h.steps_capped);
  EXPECT_EQ(h.n_k, kMaxHeuristicSteps);
  EXPECT_DOUBLE_EQ(h.times_percent.back(), 96.0);
  EXPECT_LE(h.times_percent.size(), static_cast<std::size_t>(kMaxHeuristicSteps) + 1);
  for (double t : h.times_percent) {
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, 96.0);
  }
}

TEST(UpdateSchedule, EveryResultLiesInZeroToHundred) {
  for (double r : {0.0, 0.5, 3.0, 25.0, 1e3, kInf}) {
    for (double de = 0.0; de <= 200.0; de += 12.5) {
      const auto t = update_times_percent(HeuristicUpdates{}, r, de);
      ASSERT_FALSE(t.empty());
      expect_strictly_increasing(t);
      EXPECT_GE(t.front(), 0.0);
      EXPECT_DOUBLE_EQ(t.back(), 96.0);
    }
  }
}

// ---------------------------------------------------------------------------------------
// Validation

TEST(UpdateSchedule, CoefficientValidationNamesTheField) {
  auto with = [](auto mutate) {
    HeuristicUpdates h;
    mutate(h.coefficients);
    return UpdateSchedule{h};
  };
  const auto check = [](const UpdateSchedule& s, const std::string& field) {
    expect_throws_naming([&] { update_times_percent(s, 3.0, 100.0); }, field);
  };
  check(with([](auto& c) { c.divisor = 0.0; }), "schedule.coefficients.divisor: must be > 0");
  check(with([](auto& c) { c.divisor = -2.0; }), "schedule.coefficients.divisor");
  check(with([](auto& c) { c.a2 = 0.0; }), "schedule.coefficients.a2");
  check(with([](auto& c) { c.a0 = std::nan(""); }), "schedule.coefficients.a0");
  check(with([](auto& c) { c.a0 = 101.0; }), "schedule.coefficients.a0");
  check(with([](auto& c) { c.a1 = 50.0; }), "schedule.coefficients.a1");  // a0 + a1 = 105
  check(with([](auto& c) { c.k0 = 0.0; }), "schedule.coefficients.k0");
  check(with([](auto& c) { c.k1 = 0.01; }), "schedule.coefficients.k1");  // k_T(200) < 0
  check(with([](auto& c) { c.c0 = kInf; }), "schedule.coefficients.c0");
  check(with([](auto& c) { c.c1 = std::nan(""); }), "schedule.coefficients.c1");
  check(with([](auto& c) { c.t_last = 100.5; }), "schedule.coefficients.t_last");
  check(with([](auto& c) { c.t_last = 0.0; }), "schedule.coefficients.t_last");
  EXPECT_NO_THROW(validate(HeuristicCoefficients{}));
}

TEST(UpdateSchedule, InputValidation) {
  expect_throws_naming([] { heuristic_sequence(-1.0, 100.0); }, "mass_ratio");
  expect_throws_naming([] { heuristic_sequence(std::nan(""), 100.0); }, "mass_ratio");
  expect_throws_naming([] { heuristic_sequence(3.0, 201.0); }, "delta_e_percent");
  // Other schedules ignore R_M and Δe.
  EXPECT_NO_THROW(update_times_percent(SingleUpdate{50.0}, std::nan(""), -5.0));
}

// ---------------------------------------------------------------------------------------
// None, single and fixed schedules

TEST(UpdateSchedule, NoneAndSingle) {
  EXPECT_TRUE(update_times_percent(NoUpdates{}, 3.0, 100.0).empty());
  EXPECT_EQ(update_times_percent(SingleUpdate{80.0}, 3.0, 100.0), std::vector<double>{80.0});
  expect_throws_naming([] { update_times_percent(SingleUpdate{100.1}, 3.0, 100.0); },
                       "schedule.at_percent");
  expect_throws_naming([] { update_times_percent(SingleUpdate{-0.1}, 3.0, 100.0); },
                       "schedule.at_percent");
}

TEST(UpdateSchedule, FixedUntilIsExplicitAndInclusive) {
  // Every 2.5 % from 80 %: until 96 % gives 80, 82.5, ..., 95 (7); until 97.5 % adds 97.5.
  auto t96 = update_times_percent(FixedUpdates{80.0, 2.5, 96.0}, 0, 0);
  ASSERT_EQ(t96.size(), 7u);
  EXPECT_DOUBLE_EQ(t96.back(), 95.0);
  auto t975 = update_times_percent(FixedUpdates{80.0, 2.5, 97.5}, 0, 0);
  ASSERT_EQ(t975.size(), 8u);
  EXPECT_DOUBLE_EQ(t975.back(), 97.5);
  auto t100 = update_times_percent(FixedUpdates{80.0, 2.5, 100.0}, 0, 0);
  ASSERT_EQ(t100.size(), 9u);
  EXPECT_DOUBLE_EQ(t100.back(), 100.0);
  for (std::size_t i = 0; i < t100.size(); ++i) {
    EXPECT_DOUBLE_EQ(t100[i], 80.0 + 2.5 * static_cast<double>(i));
  }
  EXPECT_EQ(update_times_percent(FixedUpdates{50.0, 10.0, 50.0}, 0, 0), std::vector<double>{50.0});
}

TEST(UpdateSchedule, FixedToleratesRoundOff) {
  // 0.1 + 2 · 0.1 = 0.30000000000000004 > 0.3: still included, and reported as 0.3.
  auto t = update_times_percent(FixedUpdates{0.1, 0.1, 0.3}, 0, 0);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t.back(), 0.3);
}

TEST(UpdateSchedule, FixedValidation) {
  expect_throws_naming(
      [] {
        update_times_percent(FixedUpdates{80, 0.0, 96}, 0, 0);
      },
      "schedule.every_percent");
  expect_throws_naming(
      [] {
        update_times_percent(FixedUpdates{80, 1e-9, 96}, 0, 0);
      },
      "schedule.every_percent");
  expect_throws_naming(
      [] {
        update_times_percent(FixedUpdates{80, 2.5, 70}, 0, 0);
      },
      "schedule.until_percent");
  expect_throws_naming(
      [] {
        update_times_percent(FixedUpdates{80, 2.5, 101}, 0, 0);
      },
      "schedule.until_percent");
  expect_throws_naming(
      [] {
        update_times_percent(FixedUpdates{-1, 2.5, 96}, 0, 0);
      },
      "schedule.start_percent");
}

// Explicit instants: sorted, merged within the tolerance, the bounds kept.
TEST(UpdateSchedule, ExplicitInstantsAreSortedAndMerged) {
  EXPECT_TRUE(update_times_percent(ExplicitUpdates{}, 0, 0).empty());
  const std::vector<double> times =
      update_times_percent(ExplicitUpdates{{96.0, 0.0, 70.0, 70.0 + 1e-12, 100.0, 85.5}}, 3, 0);
  EXPECT_EQ(times, (std::vector<double>{0.0, 70.0, 85.5, 96.0, 100.0}));
  // The heuristic's own instants, given explicitly, are the same schedule.
  const std::vector<double> heuristic = update_times_percent(HeuristicUpdates{}, 25, 40);
  EXPECT_EQ(update_times_percent(ExplicitUpdates{heuristic}, 0, 0), heuristic);
}

TEST(UpdateSchedule, ExplicitValidationNamesTheInstant) {
  expect_throws_naming([] { update_times_percent(ExplicitUpdates{{50, 100.5}}, 0, 0); },
                       "schedule.at_percent[1]");
  expect_throws_naming([] { update_times_percent(ExplicitUpdates{{-0.1}}, 0, 0); },
                       "schedule.at_percent[0]");
  expect_throws_naming(
      [] { update_times_percent(ExplicitUpdates{{50, std::nan("")}}, 0, 0); },
      "schedule.at_percent[1]");
  expect_throws_naming(
      [] { update_times_percent(ExplicitUpdates{std::vector<double>(kMaxExplicitUpdates + 1, 50.0)}, 0, 0); },
      "schedule.at_percent");
}

}  // namespace
}  // namespace floatarm::core
