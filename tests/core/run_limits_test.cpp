// Bounds on a run (RunLimits, simulated_time.hpp): a stop request reaches a running
// scenario between control periods, and the simulated time a spec can take is known
// before it runs and kept to while it runs.

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "floatarm/core/cancellation.hpp"
#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/core/simulated_time.hpp"
#include "floatarm/core/spec_error.hpp"

namespace floatarm::core {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

ScenarioSpec paper_scenario(double movement_time_s, int max_servos, double servo_time_s) {
  ScenarioSpec spec;
  spec.model = paper_model_spec(3.0);
  spec.target_m = Vec3(1.0, 1.0, 0.0);
  spec.movement_time_s = movement_time_s;
  spec.servoing.max_servos = max_servos;
  spec.servoing.movement_time_s = servo_time_s;
  return spec;
}

TEST(RunLimits, AStopRequestedBeforeTheRunEndsItBeforeItsFirstControlPeriod) {
  const ScenarioSpec spec = paper_scenario(30.0, 5, 6.0);
  CancellationToken stop;
  stop.cancel();
  const ScenarioResult result = run_scenario(spec, RunLimits{&stop});
  EXPECT_EQ(result.termination, Termination::Stopped);
  EXPECT_EQ(to_string(result.termination), "stopped");
  ASSERT_EQ(result.movements.size(), 1u);
  EXPECT_FALSE(result.movements[0].completed);
  EXPECT_EQ(result.simulated_time_s, 0.0);
  EXPECT_NE(result.message.find("stopped on request"), std::string::npos) << result.message;
}

TEST(RunLimits, AStopRequestedDuringALongMovementEndsTheRunWithinMilliseconds) {
  // 50 000 s of simulated time in one movement: seconds of computation if it ran out.
  const ScenarioSpec spec = paper_scenario(50000.0, 0, 6.0);
  CancellationToken stop;
  ScenarioResult result;
  Clock::time_point returned;
  std::thread run([&] {
    result = run_scenario(spec, RunLimits{&stop});
    returned = Clock::now();
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const Clock::time_point requested = Clock::now();
  stop.cancel();
  run.join();
  // The flag is read before every control period, each of which takes microseconds.
  EXPECT_LT(seconds_between(requested, returned), 0.1);
  EXPECT_EQ(result.termination, Termination::Stopped);
  ASSERT_EQ(result.movements.size(), 1u);
  EXPECT_FALSE(result.movements[0].completed);
  EXPECT_TRUE(std::isnan(result.movements[0].error_m));
}

TEST(RunLimits, WithoutAStopTheResultIsBitForBitTheUnboundedRun) {
  ScenarioSpec spec = paper_scenario(3.0, 2, 1.0);
  const ScenarioResult free_run = run_scenario(spec);
  CancellationToken never;
  const ScenarioResult bounded =
      run_scenario(spec, RunLimits{&never, simulated_time_bound(spec).total_s});
  EXPECT_EQ(bounded.termination, free_run.termination);
  EXPECT_EQ(bounded.final_error_m, free_run.final_error_m);
  EXPECT_EQ(bounded.energy_J, free_run.energy_J);
  EXPECT_EQ(bounded.simulated_time_s, free_run.simulated_time_s);
}

TEST(SimulatedTime, TheBoundIsTheSumOfEveryMovementInWholeControlPeriods) {
  ScenarioSpec spec = paper_scenario(12.3456, 7, 2.0031);
  spec.control_period_s = 0.005;
  // 12.3456 s = 2469.12 periods -> 2469 (12.345 s); 2.0031 s = 400.62 -> 401 (2.005 s).
  const SimulatedTimeBound bound = simulated_time_bound(spec);
  EXPECT_NEAR(bound.first_movement_s, 12.345, 1e-12);
  EXPECT_NEAR(bound.servo_movement_s, 2.005, 1e-12);
  EXPECT_EQ(bound.servos, 7);
  EXPECT_NEAR(bound.total_s, 12.345 + 7 * 2.005, 1e-9);
  EXPECT_FALSE(bound.stretchable);

  // The paper's case (§10): a 30 s movement and up to 5 servos of 6 s.
  EXPECT_NEAR(simulated_time_bound(paper_scenario(30.0, 5, 6.0)).total_s, 60.0, 1e-9);

  // A required completion time shortens every movement (§5: T = min(T_nominal, T_max)).
  spec.trajectory.max_movement_time_s = 1.5;
  EXPECT_NEAR(simulated_time_bound(spec).total_s, 8 * 1.5, 1e-9);

  // A speed limit may stretch them (§5): the bound says so.
  spec.trajectory.max_joint_velocity = 0.1;
  EXPECT_TRUE(simulated_time_bound(spec).stretchable);
}

TEST(SimulatedTime, ARunThatUsesEveryServoTakesExactlyTheBound) {
  ScenarioSpec spec = paper_scenario(3.0, 3, 1.0);
  spec.servoing.tolerance_m = 0.0;  // never within it: every servo runs
  const ScenarioResult result = run_scenario(spec);
  ASSERT_EQ(result.termination, Termination::MaxServos) << result.message;
  EXPECT_EQ(result.simulated_time_s, simulated_time_bound(spec).total_s);
}

TEST(SimulatedTime, ASpecPastTheBudgetNamesTheFieldThatMakesItTooLong) {
  auto field_of = [](const ScenarioSpec& spec, double budget_s) -> std::string {
    try {
      check_simulated_time(spec, budget_s);
    } catch (const SpecError& e) {
      EXPECT_EQ(e.kind(), SpecError::Kind::OverLimit);
      EXPECT_NE(e.message().find("budget of 3600 s"), std::string::npos) << e.message();
      return e.field();
    }
    return "";
  };
  EXPECT_EQ(field_of(paper_scenario(30.0, 5, 6.0), 3600.0), "");
  EXPECT_EQ(field_of(paper_scenario(3600.0, 0, 6.0), 3600.0), "");  // exactly at the budget
  // The job: a 50 000 s movement and 1 000 servos of 50 000 s.
  EXPECT_EQ(field_of(paper_scenario(50000.0, 1000, 50000.0), 3600.0), "movement_time_s");
  EXPECT_EQ(field_of(paper_scenario(30.0, 1000, 6.0), 3600.0), "servoing.max_servos");
  EXPECT_EQ(field_of(paper_scenario(30.0, 1, 5000.0), 3600.0), "servoing.movement_time_s");
  try {
    check_simulated_time(paper_scenario(30.0, 1000, 6.0), 3600.0);
  } catch (const SpecError& e) {
    // (3600 − 30) / 6 = 595 servos fit; the worst case is 30 + 1000 × 6 = 6030 s.
    EXPECT_NE(e.message().find("at most 595 servos"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("6030 s"), std::string::npos) << e.message();
  }
}

TEST(SimulatedTime, AMovementStretchedPastTheBudgetIsNotRun) {
  ScenarioSpec spec = paper_scenario(3.0, 0, 1.0);
  spec.trajectory.max_joint_velocity = 0.05;  // rad/s: stretches a move of ~1 rad to ~40 s (§5)
  const double budget = 10.0;
  ASSERT_NO_THROW(check_simulated_time(spec, budget));  // 3 s before stretching
  const ScenarioResult result = run_scenario(spec, RunLimits{nullptr, budget});
  EXPECT_EQ(result.termination, Termination::Stopped);
  EXPECT_NE(result.message.find("past the budget"), std::string::npos) << result.message;
  EXPECT_LE(result.simulated_time_s, budget);
  // Without the budget the same movement is stretched past it.
  const ScenarioResult free_run = run_scenario(spec);
  ASSERT_FALSE(free_run.movements.empty());
  EXPECT_GT(free_run.movements[0].duration_s, budget);
}

}  // namespace
}  // namespace floatarm::core
