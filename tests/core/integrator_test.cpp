// Invariants of the integrated free-floating motion: total momentum and the
// system centre of mass stay put, the change of kinetic energy equals the work
// of the joint torques, a 1e9 base does not move, and the default step is
// converged.

#include "floatarm/core/integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/open_loop.hpp"
#include "floatarm/core/paper_system.hpp"
#include "random_models.hpp"

namespace floatarm::core {
namespace {

// Arbitrary torques: a new random level every 0.5 s, up to ±amplitude, then a
// braking-free coast, so the arm swings, reverses and moves the base about.
std::vector<TorqueKnot> random_torque_profile(std::mt19937_64& rng, int joints, double duration_s,
                                              double amplitude) {
  std::vector<TorqueKnot> knots;
  for (double t = 0.0; t < duration_s; t += 0.5) {
    knots.push_back({t, testing::random_vector(rng, joints, amplitude)});
  }
  return knots;
}

struct InvariantErrors {
  double linear_momentum = 0;   // max |P(t) − P(0)| / momentum scale
  double angular_momentum = 0;  // max |L(t) − L(0)| / momentum scale
  double center_of_mass = 0;    // max |c(t) − c(0)| / arm length
  double energy_vs_work = 0;    // max |ΔK − W| / max K
};

InvariantErrors run_and_measure(const RobotModel& model, OpenLoopSpec spec) {
  const OpenLoopResult result = simulate_open_loop(model, spec);
  EXPECT_EQ(result.status, SimulationStatus::Completed) << result.message;
  const TrajectorySample& first = result.samples.front();
  // Momentum scale: the largest Σ|m_i v_i|-like magnitude seen, taken as the peak
  // kinetic energy's momentum equivalent √(2 K m_total) (kg·m/s) and with the arm
  // length for the angular one (kg·m²/s).
  double peak_energy = 0;
  for (const auto& s : result.samples) peak_energy = std::max(peak_energy, s.kinetic_energy_J);
  const double linear_scale = std::sqrt(2 * peak_energy * model.total_mass_kg());
  const double angular_scale = linear_scale * model.arm_length_m();
  InvariantErrors e;
  for (const auto& s : result.samples) {
    e.linear_momentum = std::max(e.linear_momentum, (s.momentum.linear - first.momentum.linear).norm() / linear_scale);
    e.angular_momentum = std::max(e.angular_momentum, (s.momentum.angular - first.momentum.angular).norm() / angular_scale);
    e.center_of_mass = std::max(e.center_of_mass, (s.center_of_mass_m - first.center_of_mass_m).norm() / model.arm_length_m());
    const double delta_k = s.kinetic_energy_J - first.kinetic_energy_J;
    e.energy_vs_work = std::max(e.energy_vs_work, std::abs(delta_k - s.joint_work_J) / peak_energy);
  }
  return e;
}

TEST(Integrator, PlanarMomentumCenterOfMassAndEnergyAreConservedOver30s) {
  std::mt19937_64 rng(11);
  for (double mass_ratio : {1.0, 3.0, 25.0}) {
    const RobotModel model(paper_model_spec(mass_ratio));
    OpenLoopSpec spec;
    spec.q0 = paper_initial_configuration(model);
    spec.duration_s = 30.0;
    spec.control_period_s = 0.01;
    spec.integrator.substeps = 10;  // 1 ms RK4 steps: the step stated for the 1e-9 bound
    spec.torque_profile = random_torque_profile(rng, 2, 30.0, 200.0);
    spec.sample_every = 10;
    const InvariantErrors e = run_and_measure(model, spec);
    std::printf("  [invariants R_M=%g] P %.2e  L %.2e  CoM %.2e  K-W %.2e\n", mass_ratio,
                e.linear_momentum, e.angular_momentum, e.center_of_mass, e.energy_vs_work);
    EXPECT_LT(e.linear_momentum, 1e-9) << "R_M=" << mass_ratio;
    EXPECT_LT(e.angular_momentum, 1e-9) << "R_M=" << mass_ratio;
    EXPECT_LT(e.center_of_mass, 1e-9) << "R_M=" << mass_ratio;
    EXPECT_LT(e.energy_vs_work, 1e-9) << "R_M=" << mass_ratio;
  }
}

TEST(Integrator, SpatialMomentumCenterOfMassAndEnergyAreConservedOver30s) {
  std::mt19937_64 rng(12);
  const RobotModel model(testing::random_spatial_spec(rng, 4, 5.0));
  OpenLoopSpec spec;
  spec.q0 = testing::random_configuration(rng, model);
  spec.v0 = testing::random_vector(rng, model.nv(), 0.2);  // not at rest: P and L nonzero
  spec.duration_s = 30.0;
  spec.control_period_s = 0.01;
  spec.integrator.substeps = 10;
  spec.torque_profile = random_torque_profile(rng, 4, 30.0, 30.0);
  spec.sample_every = 10;
  const InvariantErrors e = run_and_measure(model, spec);
  std::printf("  [invariants] P %.2e  L %.2e  CoM %.2e  K-W %.2e\n", e.linear_momentum,
              e.angular_momentum, e.center_of_mass, e.energy_vs_work);
  EXPECT_LT(e.linear_momentum, 1e-9);
  EXPECT_LT(e.angular_momentum, 1e-9);
  EXPECT_LT(e.energy_vs_work, 1e-9);
  // With an initial velocity the centre of mass drifts at P/m: check that instead.
  const OpenLoopResult result = simulate_open_loop(model, spec);
  const auto& first = result.samples.front();
  const auto& last = result.samples.back();
  const Vec3 expected = first.center_of_mass_m + first.momentum.linear / model.total_mass_kg() * last.time_s;
  EXPECT_LT((last.center_of_mass_m - expected).norm() / model.arm_length_m(), 1e-9);
}

TEST(Integrator, DefaultStepConservesMomentumToAboutOnePartInAMillion) {
  // The default (5 ms RK4, one step per control period) is what scenarios use;
  // state what it gives so nobody mistakes it for the 1 ms bound above.
  std::mt19937_64 rng(13);
  const RobotModel model(paper_model_spec(3.0));
  OpenLoopSpec spec;
  spec.q0 = paper_initial_configuration(model);
  spec.duration_s = 30.0;
  spec.torque_profile = random_torque_profile(rng, 2, 30.0, 200.0);
  const InvariantErrors e = run_and_measure(model, spec);
  std::printf("  [invariants] P %.2e  L %.2e  CoM %.2e  K-W %.2e\n", e.linear_momentum,
              e.angular_momentum, e.center_of_mass, e.energy_vs_work);
  EXPECT_LT(e.linear_momentum, 1e-6);
  EXPECT_LT(e.angular_momentum, 1e-6);
  EXPECT_LT(e.center_of_mass, 1e-6);
}

TEST(Integrator, HalvingTheStepMovesTheEndEffectorLessThanATenthOfAMillimetre) {
  std::mt19937_64 rng(14);
  const RobotModel model(paper_model_spec(3.0));
  OpenLoopSpec spec;
  spec.q0 = paper_initial_configuration(model);
  spec.duration_s = 30.0;
  spec.torque_profile = random_torque_profile(rng, 2, 30.0, 100.0);
  spec.sample_every = 100000;
  const Vec3 coarse = simulate_open_loop(model, spec).samples.back().end_effector_m;
  spec.integrator.substeps = 2;
  const Vec3 fine = simulate_open_loop(model, spec).samples.back().end_effector_m;
  EXPECT_LT((coarse - fine).norm(), 1e-4);
}

TEST(Integrator, Rk4AgreesWithAdaptiveDormandPrince) {
  std::mt19937_64 rng(15);
  const RobotModel model(paper_model_spec(3.0));
  OpenLoopSpec spec;
  spec.q0 = paper_initial_configuration(model);
  spec.duration_s = 10.0;
  spec.torque_profile = random_torque_profile(rng, 2, 10.0, 100.0);
  spec.sample_every = 100000;
  const VecX rk4 = simulate_open_loop(model, spec).samples.back().q;
  spec.integrator.kind = IntegratorKind::DormandPrince5;
  const VecX dopri = simulate_open_loop(model, spec).samples.back().q;
  EXPECT_LT((rk4 - dopri).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Integrator, HeavyBaseStaysPutAndTheArmMovesAsOnAFixedBase) {
  std::mt19937_64 rng(16);
  const RobotModel heavy(paper_model_spec(3.0e9));
  OpenLoopSpec spec;
  spec.q0 = paper_initial_configuration(heavy);
  spec.duration_s = 30.0;
  spec.torque_profile = random_torque_profile(rng, 2, 30.0, 200.0);
  spec.sample_every = 100;
  const OpenLoopResult result = simulate_open_loop(heavy, spec);
  for (const auto& s : result.samples) {
    EXPECT_LT((s.q.head<2>() - spec.q0.head<2>()).norm(), 1e-6) << "t=" << s.time_s;
    EXPECT_LT(std::abs(s.q(2) - spec.q0(2)), 1e-6) << "t=" << s.time_s;
  }
  // The arm must have moved substantially for the check to mean something.
  EXPECT_GT((result.samples.back().q.tail<2>() - spec.q0.tail<2>()).norm(), 0.5);
}

TEST(Integrator, InvalidOptionsAreRejectedWithTheField) {
  const RobotModel model(paper_model_spec());
  IntegratorOptions options;
  options.substeps = 0;
  try {
    Integrator integrator(model, options);
    FAIL() << "substeps = 0 accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.field(), "substeps");
  }
}

}  // namespace
}  // namespace floatarm::core
