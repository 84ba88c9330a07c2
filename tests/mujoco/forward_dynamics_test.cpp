// floatarm's free-floating dynamics against MuJoCo's on the same models: the
// paper's planar system over its range of mass ratios, random planar arms with
// prismatic joints, and spatial bases with mixed arms. For each random state
// (q, v) and joint torque, floatarm's forward_dynamics must equal MuJoCo's qacc
// after mj_forward; the mass matrix (mj_fullM of qM), the bias forces
// (qfrc_bias) and the total momentum (mj_subtreeVel) are compared too.
//
// "Relative difference" of a computed quantity x against MuJoCo's x_mj is
//   max_k |x_k − x_mj,k| / max(1, max_k |x_mj,k|)
// (absolute for small quantities, relative for large ones). Each test prints
// the worst value it saw.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "floatarm/core/dynamics.hpp"
#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/open_loop.hpp"
#include "floatarm/core/paper_system.hpp"
#include "mujoco_reference.hpp"
#include "random_models.hpp"

namespace floatarm::core {
namespace {

using testing::MujocoModel;
using testing::random_configuration;
using testing::random_planar_spec;
using testing::random_spatial_spec;
using testing::random_vector;
using testing::uniform;

constexpr double kTolerance = 1e-8;

double relative_difference(const MatX& ours, const MatX& reference) {
  return (ours - reference).cwiseAbs().maxCoeff() / std::max(1.0, reference.cwiseAbs().maxCoeff());
}

std::string describe(const VecX& x) {
  std::ostringstream out;
  out.precision(17);
  out << '[';
  for (Eigen::Index i = 0; i < x.size(); ++i) out << (i ? ", " : "") << x(i);
  return out.str() + ']';
}

// The worst relative difference of one quantity, with the state that produced it.
struct Worst {
  double value = 0.0;
  std::string where;

  void update(double difference, const std::string& label, const VecX& q, const VecX& v,
              const VecX& torque) {
    // NaN counts as worse than anything, and stays.
    const bool worse =
        where.empty() || (std::isnan(difference) && !std::isnan(value)) || difference > value;
    if (!worse) return;
    value = difference;
    where = label + "\n  q = " + describe(q) + "\n  v = " + describe(v) +
            "\n  tau = " + describe(torque);
  }
};

struct Comparison {
  Worst qacc, qacc_spatial_algebra, mass_matrix, bias, momentum;
  int states = 0;
};

// Total momentum from MuJoCo: subtree of the base = the whole system. MuJoCo's
// subtree_angmom is about the subtree's CoM, so move it to the inertial origin.
Momentum mujoco_momentum(const MujocoModel& mj) {
  mj_subtreeVel(mj.model(), mj.data());
  const int base = 1;  // body 0 is the world
  const Eigen::Map<const Vec3> com(mj.data()->subtree_com + 3 * base);
  const Eigen::Map<const Vec3> com_velocity(mj.data()->subtree_linvel + 3 * base);
  const Eigen::Map<const Vec3> angular_about_com(mj.data()->subtree_angmom + 3 * base);
  Momentum h;
  h.linear = mj.model()->body_subtreemass[base] * com_velocity;
  h.angular = angular_about_com + com.cross(h.linear);
  return h;
}

// Compares floatarm and MuJoCo on `states` random states of `spec`.
void compare_on_random_states(const ModelSpec& spec, const std::string& label, int states,
                              std::mt19937_64& rng, Comparison& out) {
  const RobotModel model(spec);
  Workspace ws(model);
  const MujocoModel mj(spec);
  ASSERT_EQ(mj.model()->nq, model.nq()) << label;
  ASSERT_EQ(mj.model()->nv, model.nv()) << label;
  for (int trial = 0; trial < states; ++trial) {
    const VecX q = random_configuration(rng, model);
    const VecX v = random_vector(rng, model.nv(), 2.0);
    // Torques scaled by the inertia each joint drives, so accelerations are O(1) at any mass.
    VecX torque(model.num_links());
    for (int i = 0; i < model.num_links(); ++i) {
      torque(i) =
          uniform(rng, -3.0, 3.0) * model.nominal_joint_inertia()[static_cast<std::size_t>(i)];
    }
    mj.set_state(model, q, v, torque);
    mj_forward(mj.model(), mj.data());
    const VecX qacc_mj = mj.qacc();
    const std::string at = label + ", state " + std::to_string(trial);

    const VecX qacc = forward_dynamics(model, ws, q, v, torque);
    out.qacc.update(relative_difference(qacc, qacc_mj), at, q, v, torque);
    const VecX qacc_spatial = forward_dynamics(model, ws, q, v, torque, Algebra::Spatial);
    out.qacc_spatial_algebra.update(relative_difference(qacc_spatial, qacc_mj), at, q, v, torque);

    out.mass_matrix.update(relative_difference(mass_matrix(model, ws, q), mj.full_mass_matrix()),
                           at, q, v, torque);
    out.bias.update(relative_difference(bias_forces(model, ws, q, v), VecX(mj.qfrc_bias())), at, q,
                    v, torque);

    const Momentum ours = momentum(model, ws, q, v);
    const Momentum reference = mujoco_momentum(mj);
    VecX a(6), b(6);
    a << ours.linear, ours.angular;
    b << reference.linear, reference.angular;
    if (model.planar()) {
      // Out-of-plane angular momentum comes from I_xz, I_yz, which the MuJoCo copy
      // leaves out (mujoco_reference.hpp); it never enters planar dynamics.
      a(3) = a(4) = b(3) = b(4) = 0.0;
    }
    out.momentum.update(relative_difference(a, b), at, q, v, torque);
    ++out.states;
  }
}

void expect_agreement(const Comparison& c, const std::string& title) {
  std::printf(
      "[ %s ] %d states; worst relative difference to MuJoCo:\n"
      "    qacc %.3e (Automatic algebra), %.3e (Spatial algebra)\n"
      "    mass matrix %.3e, bias %.3e, momentum %.3e\n",
      title.c_str(), c.states, c.qacc.value, c.qacc_spatial_algebra.value, c.mass_matrix.value,
      c.bias.value, c.momentum.value);
  EXPECT_GT(c.states, 0);
  EXPECT_LE(c.qacc.value, kTolerance) << "qacc, worst at " << c.qacc.where;
  EXPECT_LE(c.qacc_spatial_algebra.value, kTolerance)
      << "qacc (Spatial algebra), worst at " << c.qacc_spatial_algebra.where;
  EXPECT_LE(c.mass_matrix.value, kTolerance) << "mass matrix, worst at " << c.mass_matrix.where;
  EXPECT_LE(c.bias.value, kTolerance) << "bias, worst at " << c.bias.where;
  EXPECT_LE(c.momentum.value, kTolerance) << "momentum, worst at " << c.momentum.where;
}

TEST(MujocoForwardDynamics, PaperSystemOverMassRatios) {
  std::mt19937_64 rng(11);
  Comparison c;
  for (double ratio :
       {0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0, 7.5, 10.0, 15.0, 20.0, 30.0, 50.0, 75.0, 100.0}) {
    compare_on_random_states(paper_model_spec(ratio), "paper system R_M = " + std::to_string(ratio),
                             200, rng, c);
  }
  expect_agreement(c, "paper system, R_M 0.5..100");
}

TEST(MujocoForwardDynamics, PaperSystemAtItsInitialConfiguration) {
  // The paper's start (base centre at (0, −1 m), θ = (45°, −90°)) at rest under a
  // shoulder torque: the state every scenario begins from.
  for (double ratio : {0.5, 3.0, 100.0}) {
    const RobotModel model(paper_model_spec(ratio));
    Workspace ws(model);
    const MujocoModel mj(model.spec());
    const VecX q = paper_initial_configuration(model);
    const VecX v = VecX::Zero(model.nv());
    const VecX torque = (VecX(2) << 500.0, -200.0).finished();
    mj.set_state(model, q, v, torque);
    mj_forward(mj.model(), mj.data());
    const VecX qacc = forward_dynamics(model, ws, q, v, torque);
    EXPECT_LE(relative_difference(qacc, VecX(mj.qacc())), kTolerance) << "R_M = " << ratio;
    // A torque on the arm must move the base the other way: not a trivially zero answer.
    EXPECT_GT(std::abs(mj.qacc()(2)), 1e-6) << "R_M = " << ratio;
  }
}

TEST(MujocoForwardDynamics, RandomPlanarArmsWithPrismaticJoints) {
  std::mt19937_64 rng(12);
  Comparison c;
  for (int links = 1; links <= 5; ++links) {
    for (int model_index = 0; model_index < 6; ++model_index) {
      const double ratio = std::exp(uniform(rng, std::log(0.2), std::log(100.0)));
      const ModelSpec spec = random_planar_spec(rng, links, ratio);
      if (links >= 3) {
        ASSERT_EQ(spec.links[2].joint, JointType::Prismatic)
            << "the generator should give prismatic joints";
      }
      compare_on_random_states(spec,
                               "planar, " + std::to_string(links) + " links, model " +
                                   std::to_string(model_index) + ", R_M = " + std::to_string(ratio),
                               100, rng, c);
    }
  }
  expect_agreement(c, "random planar, 1-5 links");
}

TEST(MujocoForwardDynamics, SpatialBaseWithMixedArms) {
  std::mt19937_64 rng(13);
  Comparison c;
  for (int links : {1, 3, 4, 6}) {
    for (int model_index = 0; model_index < 6; ++model_index) {
      const double ratio = std::exp(uniform(rng, std::log(0.2), std::log(100.0)));
      const ModelSpec spec = random_spatial_spec(rng, links, ratio);
      if (links >= 3) {
        ASSERT_EQ(spec.links[1].joint, JointType::Prismatic)
            << "the generator should give prismatic joints";
      }
      compare_on_random_states(spec,
                               "spatial, " + std::to_string(links) + " links, model " +
                                   std::to_string(model_index) + ", R_M = " + std::to_string(ratio),
                               200, rng, c);
    }
  }
  expect_agreement(c, "random spatial, 1-6 links");
}

TEST(MujocoForwardDynamics, MujocoCopyIsWhatTheTestAssumes) {
  // Guards the comparison itself: the copy has no gravity, contacts, damping or
  // armature that would make agreement a coincidence, and the planar base joints
  // come in the order x, y, Φ.
  std::mt19937_64 rng(14);
  const MujocoModel planar(paper_model_spec(3.0));
  const mjModel* m = planar.model();
  EXPECT_EQ(m->opt.gravity[0], 0.0);
  EXPECT_EQ(m->opt.gravity[1], 0.0);
  EXPECT_EQ(m->opt.gravity[2], 0.0);
  EXPECT_EQ(m->ngeom, 0);
  EXPECT_EQ(m->nu, 0);
  ASSERT_EQ(m->njnt, 5);
  EXPECT_EQ(m->jnt_type[0], mjJNT_SLIDE);
  EXPECT_EQ(m->jnt_type[1], mjJNT_SLIDE);
  EXPECT_EQ(m->jnt_type[2], mjJNT_HINGE);
  for (int j = 0; j < m->njnt; ++j) {
    EXPECT_EQ(m->jnt_limited[j], 0) << "joint " << j;
  }
  for (int i = 0; i < m->nv; ++i) {
    EXPECT_EQ(m->dof_damping[i], 0.0);
    EXPECT_EQ(m->dof_armature[i], 0.0);
    EXPECT_EQ(m->dof_frictionloss[i], 0.0);
  }
  // Body masses survive the compiler (no boundmass/settotalmass rewriting).
  EXPECT_DOUBLE_EQ(m->body_mass[1], 600.0);
  EXPECT_DOUBLE_EQ(m->body_mass[2], 100.0);
  const MujocoModel spatial(random_spatial_spec(rng, 3, 2.0));
  EXPECT_EQ(spatial.model()->jnt_type[0], mjJNT_FREE);
  EXPECT_EQ(spatial.model()->nq, 10);
  EXPECT_EQ(spatial.model()->nv, 9);
}

// 30 s of open-loop motion of the paper system under sinusoidal torques:
// floatarm's RK4 at the default control period against MuJoCo's RK4 at the same
// step (for slide and hinge joints both are the classical RK4 on [q, v]). Loose:
// the two differ by round-off, which the motion amplifies over 3000 steps. The
// torques are moderate on purpose: with several hundred N·m the arm spins
// through tens of turns, the motion becomes chaotic and a 1e-16 difference
// grows tenfold every second or two (seen: 0.3 after 30 s at R_M = 1).
TEST(MujocoForwardDynamics, ThirtySecondsOfOpenLoopMotionMatchMujocoRk4) {
  const double period = 0.01, duration = 30.0;
  for (double ratio : {0.5, 1.0, 3.0, 10.0, 100.0}) {
    const RobotModel model(paper_model_spec(ratio));
    const MujocoModel mj(model.spec(), period);
    auto torque_at = [](double t) {
      return (VecX(2) << 60.0 * std::sin(2 * std::numbers::pi * t / 10.0),
              -30.0 * std::sin(2 * std::numbers::pi * t / 6.0 + 0.5))
          .finished();
    };
    OpenLoopSpec spec;
    spec.q0 = paper_initial_configuration(model);
    spec.duration_s = duration;
    spec.control_period_s = period;
    spec.sample_every = 100;
    const int periods = static_cast<int>(std::lround(duration / period));
    for (int k = 0; k < periods; ++k)
      spec.torque_profile.push_back({k * period, torque_at(k * period)});
    const OpenLoopResult result = simulate_open_loop(model, spec);
    ASSERT_EQ(result.status, SimulationStatus::Completed) << result.message;

    mj_resetData(mj.model(), mj.data());
    mj.set_state(model, spec.q0, VecX::Zero(model.nv()), torque_at(0.0));
    std::size_t next_sample = 1;
    double worst = 0.0, travelled = 0.0;
    for (int k = 1; k <= periods; ++k) {
      mj.set_state(model, mj.qpos(), mj.qvel(), torque_at((k - 1) * period));
      mj_step(mj.model(), mj.data());
      if (next_sample < result.samples.size() &&
          std::abs(result.samples[next_sample].time_s - k * period) < 1e-9) {
        const TrajectorySample& s = result.samples[next_sample++];
        VecX ours(model.nq() + model.nv()), reference(model.nq() + model.nv());
        ours << s.q, s.v;
        reference << mj.qpos(), mj.qvel();
        worst = std::max(worst, relative_difference(ours, reference));
        travelled = std::max(travelled, (s.q - spec.q0).cwiseAbs().maxCoeff());
      }
    }
    EXPECT_EQ(next_sample, result.samples.size()) << "every sample should be compared";
    std::printf(
        "[ open loop R_M = %g ] worst relative state difference over 30 s: %.3e "
        "(largest coordinate excursion %.3g)\n",
        ratio, worst, travelled);
    EXPECT_GT(travelled, 0.1) << "the torques should move the system noticeably";
    EXPECT_LE(worst, 1e-6);
  }
}

}  // namespace
}  // namespace floatarm::core
