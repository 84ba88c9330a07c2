// The sampled trajectory of a run is bounded while it is taken (RecordSpec::max_samples):
// at most the cap of samples, evenly spaced from t = 0, the last state kept, each sample
// the one an uncapped run takes at that instant.

#include <gtest/gtest.h>

#include <cmath>

#include "floatarm/core/scenario_runner.hpp"

namespace floatarm::core {
namespace {

ScenarioSpec recorded_run(double movement_time_s, double sample_period_s, std::size_t cap) {
  ScenarioSpec spec;
  spec.model = paper_model_spec(3.0);
  spec.target_m = Vec3(1.0, 1.0, 0.0);
  spec.movement_time_s = movement_time_s;
  spec.servoing.max_servos = 2;
  spec.servoing.movement_time_s = 5.0;
  spec.servoing.tolerance_m = 0.0;  // every servo runs: three movements
  spec.record.trajectory = true;
  spec.record.sample_period_s = sample_period_s;
  spec.record.max_samples = cap;
  return spec;
}

TEST(TrajectoryRecorder, ALongRunWithATinySamplePeriodKeepsAtMostTheCapEvenlySpaced) {
  const std::size_t cap = 100;
  const ScenarioSpec spec = recorded_run(200.0, 0.005, cap);  // a sample every control period
  const ScenarioResult result = run_scenario(spec);
  const std::vector<ScenarioSample>& samples = result.trajectory;
  ASSERT_EQ(result.termination, Termination::MaxServos) << result.message;

  EXPECT_LE(samples.size(), cap);
  EXPECT_GE(samples.size(), cap / 2);  // halving leaves at least half
  // Memory: what is held, not only what is returned, stays under the cap's order.
  EXPECT_LE(samples.capacity(), 2 * cap);
  // Every control period was a requested sample, plus the final state.
  const double periods = result.simulated_time_s / spec.control_period_s;
  EXPECT_EQ(result.trajectory_samples_taken, static_cast<std::size_t>(std::lround(periods)) + 1);

  EXPECT_EQ(samples.front().time_s, 0.0);
  EXPECT_EQ(samples.back().time_s, result.simulated_time_s);
  // Evenly spaced: one spacing, a power of two times the requested one, up to the last state.
  const double spacing = samples[1].time_s - samples[0].time_s;
  const double ratio = spacing / spec.record.sample_period_s;
  EXPECT_NEAR(std::exp2(std::round(std::log2(ratio))), ratio, 1e-6);
  for (std::size_t i = 1; i + 1 < samples.size(); ++i) {
    EXPECT_NEAR(samples[i].time_s - samples[i - 1].time_s, spacing, 1e-6) << i;
  }
  const double tail = samples.back().time_s - samples[samples.size() - 2].time_s;
  EXPECT_GT(tail, 0.0);
  EXPECT_LE(tail, spacing + 1e-6);
  // The samples span every movement, in order.
  EXPECT_EQ(samples.front().movement, 0);
  EXPECT_EQ(samples.back().movement, 2);
}

TEST(TrajectoryRecorder, TheSamplesKeptAreTheUncappedRunsAtTheSameInstants) {
  const ScenarioSpec capped = recorded_run(20.0, 0.01, 64);
  ScenarioSpec uncapped = capped;
  uncapped.record.max_samples = 0;
  const ScenarioResult a = run_scenario(capped);
  const ScenarioResult b = run_scenario(uncapped);
  ASSERT_LT(a.trajectory.size(), b.trajectory.size());
  EXPECT_EQ(a.trajectory_samples_taken, b.trajectory_samples_taken);
  EXPECT_EQ(b.trajectory_samples_taken, b.trajectory.size());
  // The physics does not depend on the recording.
  EXPECT_EQ(a.final_error_m, b.final_error_m);
  std::size_t j = 0;
  for (const ScenarioSample& s : a.trajectory) {
    while (j < b.trajectory.size() && b.trajectory[j].time_s < s.time_s - 1e-9) ++j;
    ASSERT_LT(j, b.trajectory.size());
    EXPECT_NEAR(b.trajectory[j].time_s, s.time_s, 1e-9);
    EXPECT_EQ(b.trajectory[j].q, s.q);
    EXPECT_EQ(b.trajectory[j].torque, s.torque);
    EXPECT_EQ(b.trajectory[j].movement, s.movement);
  }
}

TEST(TrajectoryRecorder, UnderTheCapEverySampleIsKept) {
  const ScenarioSpec spec = recorded_run(4.0, 0.1, 2000);
  const ScenarioResult result = run_scenario(spec);
  EXPECT_EQ(result.trajectory.size(), result.trajectory_samples_taken);
  // (4 + 2 × 5) s at 0.1 s: 140 instants from t = 0, and the final state at 14 s.
  EXPECT_EQ(result.trajectory.size(), 141u);
  for (std::size_t i = 1; i < result.trajectory.size(); ++i) {
    EXPECT_NEAR(result.trajectory[i].time_s - result.trajectory[i - 1].time_s, 0.1, 1e-9) << i;
  }
}

}  // namespace
}  // namespace floatarm::core
