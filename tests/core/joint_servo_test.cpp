#include "floatarm/core/joint_servo.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace floatarm::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

VecX vec(std::initializer_list<double> values) {
  VecX v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

// A single joint of inertia J driven by the servo towards a constant setpoint, integrated
// with classical RK4 and the torque evaluated at every stage (a continuous controller).
// Returns the position history at every step; an optional constant disturbance torque.
struct StepResponse {
  std::vector<double> t_s;
  std::vector<double> x;
};

StepResponse simulate(const JointServo& servo, double J, double setpoint, double t_end_s,
                      double h_s, double disturbance = 0.0) {
  const JointServoState state = servo.make_state();
  const VecX qd_des = VecX::Zero(1);
  const VecX q_des = VecX::Constant(1, setpoint);
  VecX q(1), qd(1), tau(1);
  auto accel = [&](double x, double v) {
    q[0] = x;
    qd[0] = v;
    servo.torque(state, q_des, qd_des, q, qd, tau);
    return (tau[0] + disturbance) / J;  // ẍ = τ / J
  };
  StepResponse r;
  double x = 0.0;
  double v = 0.0;
  const int n = static_cast<int>(std::lround(t_end_s / h_s));
  for (int k = 0; k <= n; ++k) {
    r.t_s.push_back(k * h_s);
    r.x.push_back(x);
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h_s * k1v, k2v = accel(x + 0.5 * h_s * k1x, k2x);
    const double k3x = v + 0.5 * h_s * k2v, k3v = accel(x + 0.5 * h_s * k2x, k3x);
    const double k4x = v + h_s * k3v, k4v = accel(x + h_s * k3x, k4x);
    x += h_s / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h_s / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  return r;
}

TEST(JointServo, GainsFromNaturalFrequency) {
  // K_p = J ω², K_v = J 2ζω (eqs 35–36), K_I = J ki.
  const auto g = gains_from_natural_frequency(3.0, 0.7, vec({2.0, 0.5}), 0.4);
  EXPECT_DOUBLE_EQ(g.kp[0], 18.0);
  EXPECT_DOUBLE_EQ(g.kp[1], 4.5);
  EXPECT_DOUBLE_EQ(g.kv[0], 8.4);
  EXPECT_DOUBLE_EQ(g.kv[1], 2.1);
  EXPECT_DOUBLE_EQ(g.ki[0], 0.8);
  EXPECT_DOUBLE_EQ(g.ki[1], 0.2);
  // ζ = 1: K_v = 2√K_p per unit inertia (eq 38).
  const auto c = gains_from_natural_frequency(5.0, 1.0, vec({4.0}));
  EXPECT_DOUBLE_EQ(c.kv[0] / 4.0, 2.0 * std::sqrt(c.kp[0] / 4.0));
  EXPECT_DOUBLE_EQ(c.ki[0], 0.0);  // PD by default, as in the paper
}

TEST(JointServo, TorqueIsEq32) {
  ServoGains g{vec({10.0, 4.0}), vec({3.0, 1.0}), vec({0.5, 0.0})};
  JointServo servo(g);
  auto s = servo.make_state();
  s.integral = vec({0.2, 7.0});
  VecX tau(2);
  servo.torque(s, vec({1.0, -1.0}), vec({0.5, 0.0}), vec({0.8, -0.5}), vec({0.1, 0.2}), tau);
  // Joint 0: 3·0.4 + 10·0.2 + 0.5·0.2 = 3.3. Joint 1: 1·(−0.2) + 4·(−0.5) + 0 = −2.2.
  EXPECT_DOUBLE_EQ(tau[0], 3.3);
  EXPECT_DOUBLE_EQ(tau[1], -2.2);
  // Zero errors, zero integral, zero offset: no torque.
  servo.reset(s);
  servo.torque(s, vec({1.0, 2.0}), vec({0.5, 0.0}), vec({1.0, 2.0}), vec({0.5, 0.0}), tau);
  EXPECT_EQ(tau.norm(), 0.0);
}

TEST(JointServo, SaturatesPerJoint) {
  JointServo servo(ServoGains{vec({100.0, 100.0}), vec({0.0, 0.0}), vec({0.0, 0.0})},
                   vec({5.0, kInf}));
  auto s = servo.make_state();
  VecX tau(2);
  const VecX zero = VecX::Zero(2);
  servo.torque(s, vec({1.0, 1.0}), zero, zero, zero, tau);
  EXPECT_DOUBLE_EQ(tau[0], 5.0);
  EXPECT_DOUBLE_EQ(tau[1], 100.0);
  servo.torque(s, vec({-1.0, -1.0}), zero, zero, zero, tau);
  EXPECT_DOUBLE_EQ(tau[0], -5.0);
  EXPECT_DOUBLE_EQ(tau[1], -100.0);
  // The offset is inside the saturation: 4 + 0.02·100 = 6 -> 5.
  s.offset = vec({4.0, 4.0});
  servo.torque(s, vec({0.02, 0.02}), zero, zero, zero, tau);
  EXPECT_DOUBLE_EQ(tau[0], 5.0);
  EXPECT_DOUBLE_EQ(tau[1], 6.0);
}

TEST(JointServo, LastTorqueOffsetIsHeldUntilTheNextUpdate) {
  JointServo servo(gains_from_natural_frequency(2.0, 1.0, vec({1.5}), 0.3), VecX(),
                   UpdateOffsetMode::LastTorque);
  auto s = servo.make_state();
  VecX tau(1);
  const VecX zero = VecX::Zero(1);
  // Tracking with an error for a few steps before the update.
  for (int k = 0; k < 5; ++k) servo.step(s, vec({0.1}), vec({0.05}), zero, zero, 0.01, tau);
  const double before = s.last_torque[0];
  EXPECT_EQ(before, tau[0]);
  EXPECT_GT(s.integral[0], 0.0);
  servo.on_trajectory_update(s);
  EXPECT_EQ(s.offset[0], before);
  EXPECT_EQ(s.integral[0], 0.0);  // now part of the offset, not counted twice
  // Right after the update the error is zero: the torque is the pre-update torque, not 0.
  for (int k = 0; k < 10; ++k) {
    servo.step(s, vec({0.3}), vec({0.2}), vec({0.3}), vec({0.2}), 0.01, tau);
    EXPECT_DOUBLE_EQ(tau[0], before);
  }
  // With an error, the PD torque comes on top of the held offset.
  servo.torque(s, vec({0.4}), zero, vec({0.3}), zero, tau);
  EXPECT_DOUBLE_EQ(tau[0], before + servo.gains().kp[0] * 0.1);
  // A second update replaces the offset with the latest applied torque.
  servo.step(s, vec({0.4}), zero, vec({0.3}), zero, 0.01, tau);
  const double second = tau[0];
  servo.on_trajectory_update(s);
  EXPECT_DOUBLE_EQ(s.offset[0], second);
  servo.torque(s, zero, zero, zero, zero, tau);
  EXPECT_DOUBLE_EQ(tau[0], second);
}

TEST(JointServo, NoOffsetModeLeavesTheStateAlone) {
  JointServo servo(gains_from_natural_frequency(2.0, 1.0, vec({1.0}), 0.3), VecX(),
                   UpdateOffsetMode::None);
  auto s = servo.make_state();
  VecX tau(1);
  const VecX zero = VecX::Zero(1);
  servo.step(s, vec({0.1}), zero, zero, zero, 0.1, tau);
  const double integral = s.integral[0];
  servo.on_trajectory_update(s);
  EXPECT_EQ(s.offset[0], 0.0);
  EXPECT_EQ(s.integral[0], integral);
  servo.torque(s, zero, zero, zero, zero, tau);
  EXPECT_DOUBLE_EQ(tau[0], servo.gains().ki[0] * integral);
}

TEST(JointServo, StepIntegratesTheError) {
  JointServo servo(ServoGains{vec({0.0}), vec({0.0}), vec({1.0})});
  auto s = servo.make_state();
  VecX tau(1);
  // ε̇ = e (eq 31): e = 0.5 for 4 steps of 0.25 s gives ε = 0.5; each torque uses ε before
  // its own step: 0, 0.125, 0.25, 0.375.
  for (int k = 0; k < 4; ++k) {
    servo.step(s, vec({0.5}), vec({0.0}), vec({0.0}), vec({0.0}), 0.25, tau);
    EXPECT_DOUBLE_EQ(tau[0], 0.125 * k);
  }
  EXPECT_DOUBLE_EQ(s.integral[0], 0.5);
}

TEST(JointServo, CriticallyDampedStepResponse) {
  // J ẍ = K_p (1 − x) − K_v ẋ with K_p = J ω², K_v = 2 J ω: the error obeys
  // e(t) = (1 + ω t) e^(−ω t) — monotone, no overshoot, 1 − 2/e of the way at t = 1/ω.
  const double J = 2.5;
  const double omega = 2.0;
  JointServo servo(gains_from_natural_frequency(omega, 1.0, vec({J})));
  const auto r = simulate(servo, J, 1.0, 10.0, 1e-3);
  for (std::size_t k = 0; k < r.x.size(); ++k) {
    const double t = r.t_s[k];
    EXPECT_NEAR(r.x[k], 1.0 - (1.0 + omega * t) * std::exp(-omega * t), 1e-10);
    EXPECT_LE(r.x[k], 1.0);  // no overshoot
    if (k > 0) {
      EXPECT_GE(r.x[k], r.x[k - 1]);
    }
  }
  const std::size_t k_char = static_cast<std::size_t>(std::lround(1.0 / omega / 1e-3));
  EXPECT_NEAR(r.x[k_char], 1.0 - 2.0 / std::numbers::e, 1e-10);
}

TEST(JointServo, CharacteristicTimeScalesAsOneOverOmega) {
  // Doubling ω_n halves the time to any fraction of the step.
  const double J = 0.7;
  const auto slow =
      simulate(JointServo(gains_from_natural_frequency(1.0, 1.0, vec({J}))), J, 1.0, 6.0, 1e-3);
  const auto fast =
      simulate(JointServo(gains_from_natural_frequency(2.0, 1.0, vec({J}))), J, 1.0, 3.0, 5e-4);
  ASSERT_EQ(slow.x.size(), fast.x.size());
  for (std::size_t k = 0; k < slow.x.size(); k += 100) EXPECT_NEAR(slow.x[k], fast.x[k], 1e-10);
}

TEST(JointServo, UnderdampedOvershootContrast) {
  // ζ = 0.5: the overshoot is e^(−πζ/√(1−ζ²)) ≈ 16.3 %, so ζ = 1 above is not a triviality.
  const double zeta = 0.5;
  const auto r = simulate(JointServo(gains_from_natural_frequency(2.0, zeta, vec({1.0}))), 1.0, 1.0,
                          10.0, 1e-3);
  const double peak = *std::max_element(r.x.begin(), r.x.end());
  EXPECT_NEAR(peak - 1.0, std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta)), 1e-6);
}

TEST(JointServo, IntegralTermRemovesAConstantDisturbance) {
  // Discrete control steps (zero-order hold) with step(): PD leaves e = −d / K_p, PID none.
  const double J = 1.0;
  const double d = 0.8;
  auto run = [&](double ki_per_unit) {
    JointServo servo(gains_from_natural_frequency(2.0, 1.0, vec({J}), ki_per_unit));
    auto s = servo.make_state();
    VecX q = VecX::Zero(1), qd = VecX::Zero(1), tau(1);
    const VecX q_des = VecX::Constant(1, 1.0), qd_des = VecX::Zero(1);
    const double dt = 1e-3;
    for (int k = 0; k < 60000; ++k) {
      servo.step(s, q_des, qd_des, q, qd, dt, tau);
      qd[0] += dt * (tau[0] + d) / J;  // semi-implicit Euler of J ẍ = τ + d
      q[0] += dt * qd[0];
    }
    return q[0];
  };
  EXPECT_NEAR(run(0.0), 1.0 + d / 4.0, 1e-6);  // K_p = J ω² = 4
  EXPECT_NEAR(run(1.0), 1.0, 1e-6);            // stable: K_v K_p = 16 > J K_I = 1 (Routh)
}

TEST(JointServo, InvalidParametersThrowNamingTheField) {
  auto expect_field = [](auto f, const std::string& field) {
    try {
      f();
      ADD_FAILURE() << "expected an exception naming " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_field([] { gains_from_natural_frequency(0.0, 1.0, vec({1.0})); }, "omega_n_rad_s");
  expect_field([] { gains_from_natural_frequency(1.0, -1.0, vec({1.0})); }, "zeta");
  expect_field(
      [] {
        gains_from_natural_frequency(1.0, 1.0, vec({1.0, 0.0}));
      },
      "nominal_inertia[1]");
  expect_field([] { gains_from_natural_frequency(1.0, 1.0, vec({1.0}), std::nan("")); },
               "ki_per_unit");
  expect_field([] { JointServo(ServoGains{vec({1.0}), vec({-1.0}), vec({0.0})}); }, "gains.kv[0]");
  expect_field([] { JointServo(ServoGains{vec({1.0}), vec({1.0}), vec({0.0, 0.0})}); }, "gains.ki");
  expect_field(
      [] {
        JointServo(ServoGains{vec({1.0}), vec({1.0}), vec({0.0})}, vec({0.0}));
      },
      "torque_max[0]");
  JointServo servo(ServoGains{vec({1.0}), vec({1.0}), vec({0.0})});
  auto s = servo.make_state();
  VecX tau(1);
  const VecX one = VecX::Ones(1);
  expect_field([&] { servo.step(s, one, one, one, one, -0.1, tau); }, "dt_s");
  expect_field([&] { servo.torque(s, VecX::Ones(2), one, one, one, tau); }, "q");
  JointServoState empty;
  expect_field([&] { servo.torque(empty, one, one, one, one, tau); }, "state");
}

}  // namespace
}  // namespace floatarm::core
