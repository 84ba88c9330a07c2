#pragma once
// Tiny grids for the study tests: short movements and at most one servo, so a
// point takes a few milliseconds (the suite also runs under ASan/UBSan).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>

#include "floatarm/core/scenario_result.hpp"
#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/study.hpp"
#include "floatarm/study/sweep_spec.hpp"

namespace floatarm::study::testing {

// The paper's system with 5 s first movements and one 5 s servo at most.
inline core::ScenarioSpec short_scenario() {
  core::ScenarioSpec s;
  s.movement_time_s = 5.0;
  s.servoing.movement_time_s = 5.0;
  s.servoing.max_servos = 1;
  return s;
}

// R_M = 3, two targets of the paper's grid.
inline SweepSpec tiny_sweep() {
  SweepSpec sweep;
  sweep.base = short_scenario();
  sweep.axes.mass_ratios = ValueList{3.0};
  sweep.axes.targets = TargetList{core::Vec3(0.0, 1.0, 0.0), core::Vec3(-1.0, -1.0, 0.0)};
  return sweep;
}

// The field a SpecError names, or "" when `f` throws none.
inline std::string field_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::SpecError& e) {
    return e.field();
  }
  return "";
}

// Cancels its token at the `after`-th evaluation: a study stopped part way.
struct StopAfter final : StudyObserver {
  explicit StopAfter(int after) : after(after) {}
  void on_evaluation(const EvaluationRecord&, const EvaluationRecord*) override {
    if (++calls == after) token.cancel();
  }
  CancellationToken token;
  int after;
  int calls = 0;
};

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every number of two results, bit for bit (NaN equals NaN when the bits do).
inline void expect_same_result(const core::ScenarioResult& a, const core::ScenarioResult& b) {
  EXPECT_EQ(a.termination, b.termination);
  EXPECT_EQ(a.termination_movement, b.termination_movement);
  EXPECT_EQ(a.message, b.message);
  EXPECT_TRUE(same_bits(a.final_error_m, b.final_error_m));
  EXPECT_TRUE(same_bits(a.energy_J, b.energy_J));
  EXPECT_EQ(a.num_updates, b.num_updates);
  EXPECT_TRUE(same_bits(a.simulated_time_s, b.simulated_time_s));
  EXPECT_TRUE(same_bits(a.base.final_displacement_m, b.base.final_displacement_m));
  EXPECT_TRUE(same_bits(a.base.max_displacement_m, b.base.max_displacement_m));
  EXPECT_TRUE(same_bits(a.base.final_rotation_rad, b.base.final_rotation_rad));
  EXPECT_TRUE(same_bits(a.base.max_rotation_rad, b.base.max_rotation_rad));
  EXPECT_TRUE(
      same_bits(a.base.peak_linear_acceleration_m_s2, b.base.peak_linear_acceleration_m_s2));
  EXPECT_TRUE(
      same_bits(a.base.peak_angular_acceleration_rad_s2, b.base.peak_angular_acceleration_rad_s2));
  ASSERT_EQ(a.movements.size(), b.movements.size());
  for (std::size_t i = 0; i < a.movements.size(); ++i) {
    const core::MovementResult& m = a.movements[i];
    const core::MovementResult& n = b.movements[i];
    EXPECT_EQ(m.index, n.index);
    EXPECT_TRUE(same_bits(m.start_time_s, n.start_time_s));
    EXPECT_TRUE(same_bits(m.duration_s, n.duration_s));
    EXPECT_TRUE(same_bits(m.error_m, n.error_m));
    EXPECT_EQ(m.completed, n.completed);
    EXPECT_EQ(m.eoc, n.eoc);
    EXPECT_TRUE(same_bits(m.delta_e_percent, n.delta_e_percent));
    EXPECT_TRUE(same_bits(m.energy_J, n.energy_J));
    ASSERT_EQ(m.update_times_s.size(), n.update_times_s.size());
    for (std::size_t k = 0; k < m.update_times_s.size(); ++k) {
      EXPECT_TRUE(same_bits(m.update_times_s[k], n.update_times_s[k]));
    }
  }
}

}  // namespace floatarm::study::testing
