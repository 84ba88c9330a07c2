// The updating algorithm end to end: claims of the paper and of docs/paper-reading.md
// that must hold whatever the tuning, checked on the simulated physics.

#include "floatarm/core/scenario_runner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "floatarm/core/kinematics.hpp"

namespace floatarm::core {
namespace {

ScenarioSpec paper_scenario(double mass_ratio, double x_m, double y_m) {
  ScenarioSpec spec;
  spec.model = paper_model_spec(mass_ratio);
  spec.target_m = Vec3(x_m, y_m, 0.0);
  return spec;
}

// The paper's 5 x 5 target grid, x, y ∈ {−2, −1, 0, 1, 2} m.
std::vector<Vec3> paper_grid() {
  std::vector<Vec3> targets;
  for (int i = -2; i <= 2; ++i) {
    for (int j = -2; j <= 2; ++j) targets.emplace_back(i, j, 0.0);
  }
  return targets;
}

TEST(ScenarioRunner, HeavyBaseWithoutUpdatesReachesTheTargetWithinAMillimetre) {
  // R_M = 1e6: essentially a fixed base, so the single IK solve is right and the
  // PD servo alone must bring the end-effector there (docs/paper-reading.md §6: ω_n = 10 rad/s).
  for (const Vec3& target : {Vec3(1, 1, 0), Vec3(-2, -1, 0), Vec3(2, -2, 0)}) {
    ScenarioSpec spec = paper_scenario(1e6, target.x(), target.y());
    spec.schedule = NoUpdates{};
    spec.servoing.max_servos = 0;
    const ScenarioResult result = run_scenario(spec);
    ASSERT_EQ(result.movements.size(), 1u);
    EXPECT_LT(result.movements[0].error_m, 1e-3) << target.transpose();
    EXPECT_EQ(result.num_updates, 0);
    EXPECT_LT(result.base.max_displacement_m, 1e-5);
  }
}

TEST(ScenarioRunner, UpdatingLowersTheMeanErrorOnThePapersMassRatio3Grid) {
  double with_updates = 0, without = 0;
  int counted = 0;
  for (const Vec3& target : paper_grid()) {
    ScenarioSpec spec = paper_scenario(3.0, target.x(), target.y());
    spec.servoing.max_servos = 0;
    const ScenarioResult updated = run_scenario(spec);
    spec.schedule = NoUpdates{};
    const ScenarioResult plain = run_scenario(spec);
    if (!updated.movements[0].completed || !plain.movements[0].completed) continue;
    with_updates += updated.movements[0].error_m;
    without += plain.movements[0].error_m;
    ++counted;
  }
  ASSERT_GE(counted, 15);
  // §8.2: updating cuts the error by about an order of magnitude.
  EXPECT_LT(with_updates, 0.3 * without) << "mean with " << with_updates / counted << " m, without "
                                         << without / counted << " m";
}

TEST(ScenarioRunner, ServoingBringsEveryMassRatio25TargetWithinTheTolerance) {
  for (const Vec3& target : paper_grid()) {
    const ScenarioResult result = run_scenario(paper_scenario(25.0, target.x(), target.y()));
    EXPECT_EQ(result.termination, Termination::Reached) << target.transpose() << ": " << result.message;
    EXPECT_LE(result.final_error_m, 0.01) << target.transpose();
    EXPECT_LE(result.servos(), 5);
  }
}

TEST(ScenarioRunner, TargetOutsideTheWorkspaceEndsAsUnreachableAtTheFirstMovement) {
  const ScenarioResult result = run_scenario(paper_scenario(3.0, 4.5, 0.5));
  EXPECT_EQ(result.termination, Termination::Unreachable);
  EXPECT_EQ(result.termination_movement, 0);
  EXPECT_FALSE(result.message.empty());
}

TEST(ScenarioRunner, JointLimitsEndTheRunWithJointLimit) {
  // docs/paper-reading.md §4: keeping the elbow branch makes θ1 pass 180° for upper-left
  // targets.
  ScenarioSpec spec = paper_scenario(3.0, -2.0, 1.0);
  for (LinkSpec& link : spec.model.links) {
    link.limits.position_min = -std::numbers::pi;
    link.limits.position_max = std::numbers::pi;
  }
  spec.ik.enforce_joint_limits = true;
  const ScenarioResult result = run_scenario(spec);
  EXPECT_EQ(result.termination, Termination::JointLimit) << result.message;
}

TEST(ScenarioRunner, ReplannedTrajectoriesStartAtTheMeasuredStateAndEndAtRest) {
  ScenarioSpec spec = paper_scenario(3.0, 0.0, 1.0);
  spec.servoing.max_servos = 0;
  spec.record.trajectory = true;
  spec.record.sample_period_s = spec.control_period_s;  // every control tick
  const ScenarioResult result = run_scenario(spec);
  ASSERT_GT(result.num_updates, 3);
  const auto& updates = result.movements[0].update_times_s;
  int checked = 0;
  for (const ScenarioSample& s : result.trajectory) {
    for (double t_update : updates) {
      if (std::abs(s.time_s - t_update) > 1e-9) continue;
      // Right after an update the desired state is the measured one (docs/paper-reading.md §5).
      EXPECT_LT((s.joint_desired - s.q.tail(2)).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((s.joint_velocity_desired - s.v.tail(2)).cwiseAbs().maxCoeff(), 1e-12);
      ++checked;
    }
  }
  EXPECT_EQ(checked, static_cast<int>(updates.size()));
  // At the end of the movement the plan is at rest.
  EXPECT_LT(result.trajectory.back().joint_velocity_desired.cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ScenarioRunner, TheFinalErrorIsConvergedInTheIntegrationStep) {
  for (const Vec3& target : {Vec3(0, 1, 0), Vec3(2, 2, 0), Vec3(-1, -2, 0)}) {
    ScenarioSpec spec = paper_scenario(3.0, target.x(), target.y());
    spec.servoing.max_servos = 0;
    const ScenarioResult coarse = run_scenario(spec);
    spec.integrator.substeps = 2;
    const ScenarioResult fine = run_scenario(spec);
    ASSERT_TRUE(coarse.movements[0].completed && fine.movements[0].completed);
    EXPECT_LT(std::abs(coarse.movements[0].error_m - fine.movements[0].error_m), 1e-4)
        << target.transpose();
  }
}

TEST(ScenarioRunner, ARunIsAPureFunctionOfItsSpec) {
  const ScenarioSpec spec = paper_scenario(3.0, 1.0, 2.0);
  const ScenarioResult a = run_scenario(spec);
  const ScenarioResult b = run_scenario(spec);
  ASSERT_EQ(a.movements.size(), b.movements.size());
  for (std::size_t i = 0; i < a.movements.size(); ++i) {
    EXPECT_EQ(a.movements[i].error_m, b.movements[i].error_m);  // bitwise
    EXPECT_EQ(a.movements[i].update_times_s, b.movements[i].update_times_s);
  }
  EXPECT_EQ(a.energy_J, b.energy_J);
}

TEST(ScenarioRunner, PaperRuleTurnsOvercompensationOnAfterALargeFirstMiss) {
  ScenarioSpec spec = paper_scenario(3.0, 1.0, 2.0);
  spec.schedule = NoUpdates{};  // a large first miss (well over 25 % of the 4 m arm)
  const ScenarioResult result = run_scenario(spec);
  ASSERT_GE(result.movements.size(), 2u);
  ASSERT_GT(result.movements[0].error_m, 1.0);
  EXPECT_FALSE(result.movements[0].eoc);
  EXPECT_TRUE(result.movements[1].eoc);
  spec.eoc.mode = EocMode::Off;
  EXPECT_FALSE(run_scenario(spec).movements[1].eoc);
}

TEST(ScenarioRunner, IndicesAreConsistent) {
  const ScenarioResult result = run_scenario(paper_scenario(3.0, -1.0, 1.0));
  int updates = 0;
  double energy = 0;
  for (const MovementResult& m : result.movements) {
    updates += static_cast<int>(m.update_times_s.size());
    energy += m.energy_J;
    EXPECT_GT(m.energy_J, 0.0);
    for (double t : m.update_times_s) {
      EXPECT_GT(t, m.start_time_s);
      EXPECT_LT(t, m.start_time_s + m.duration_s);
    }
  }
  EXPECT_EQ(updates, result.num_updates);
  EXPECT_DOUBLE_EQ(energy, result.energy_J);
  EXPECT_EQ(result.errors_cm().size(), result.movements.size());
  EXPECT_GT(result.base.max_displacement_m, 0.0);
  EXPECT_GE(result.base.max_displacement_m, result.base.final_displacement_m);
  EXPECT_GT(result.base.peak_linear_acceleration_m_s2, 0.0);
}

TEST(ScenarioRunner, BadScenariosAreRejectedWithTheFieldPath) {
  auto field_of = [](const std::function<void(ScenarioSpec&)>& corrupt) -> std::string {
    ScenarioSpec spec;
    corrupt(spec);
    try {
      run_scenario(spec);
    } catch (const SpecError& e) {
      return e.field();
    }
    return "<accepted>";
  };
  EXPECT_EQ(field_of([](ScenarioSpec& s) { s.controller.omega_n = 0; }), "controller.omega_n");
  EXPECT_EQ(field_of([](ScenarioSpec& s) { s.controller.omega_n = NAN; }), "controller.omega_n");
  EXPECT_EQ(field_of([](ScenarioSpec& s) { s.model.links[0].body.mass_kg = -3; }),
            "model.links[0].body.mass_kg");
  EXPECT_EQ(field_of([](ScenarioSpec& s) { s.movement_time_s = -1; }), "movement_time_s");
  EXPECT_EQ(field_of([](ScenarioSpec& s) { s.servoing.max_servos = -1; }), "servoing.max_servos");
  EXPECT_EQ(field_of([](ScenarioSpec& s) { s.eoc.gain = 1.5; }), "eoc.gain");
  EXPECT_EQ(field_of([](ScenarioSpec& s) { s.target_m.x() = INFINITY; }), "target_m");
  EXPECT_EQ(field_of([](ScenarioSpec& s) { s.q0 = VecX::Zero(3); }), "initial_state.q");
  EXPECT_EQ(field_of([](ScenarioSpec& s) { s.schedule = FixedUpdates{80, -2.5, 96}; }),
            "schedule.every_percent");
  EXPECT_EQ(field_of([](ScenarioSpec& s) { s.integrator.substeps = 0; }), "integrator.substeps");
}

}  // namespace
}  // namespace floatarm::core
