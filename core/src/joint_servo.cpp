#include "floatarm/core/joint_servo.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "field_checks.hpp"
#include "floatarm/core/spec_error.hpp"

namespace floatarm::core {
namespace {

using detail::indexed;

void check_gain_vector(const VecX& v, Eigen::Index n, const char* field) {
  if (v.size() != n) {
    throw SpecError(field, "must have one entry per joint (" + std::to_string(n) + ")");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(std::isfinite(v[i]) && v[i] >= 0.0)) {
      throw SpecError(indexed(field, i), "must be finite and >= 0");
    }
  }
}

}  // namespace

ServoGains gains_from_natural_frequency(double omega_n_rad_s, double zeta,
                                        const Eigen::Ref<const VecX>& nominal_inertia,
                                        double ki_per_unit) {
  if (!(std::isfinite(omega_n_rad_s) && omega_n_rad_s > 0.0)) {
    throw SpecError("omega_n_rad_s", "must be finite and > 0");
  }
  if (!(std::isfinite(zeta) && zeta >= 0.0)) throw SpecError("zeta", "must be finite and >= 0");
  if (!(std::isfinite(ki_per_unit) && ki_per_unit >= 0.0)) {
    throw SpecError("ki_per_unit", "must be finite and >= 0");
  }
  for (Eigen::Index i = 0; i < nominal_inertia.size(); ++i) {
    if (!(std::isfinite(nominal_inertia[i]) && nominal_inertia[i] > 0.0)) {
      throw SpecError(indexed("nominal_inertia", i), "must be finite and > 0");
    }
  }
  ServoGains g;
  g.kp = nominal_inertia * (omega_n_rad_s * omega_n_rad_s);  // eq 35
  g.kv = nominal_inertia * (2.0 * zeta * omega_n_rad_s);     // eq 36
  g.ki = nominal_inertia * ki_per_unit;
  return g;
}

JointServo::JointServo(ServoGains gains, VecX torque_max, UpdateOffsetMode offset_mode)
    : gains_(std::move(gains)), torque_max_(std::move(torque_max)), offset_mode_(offset_mode) {
  const Eigen::Index n = gains_.kp.size();
  check_gain_vector(gains_.kp, n, "gains.kp");
  check_gain_vector(gains_.kv, n, "gains.kv");
  check_gain_vector(gains_.ki, n, "gains.ki");
  if (torque_max_.size() == 0) {
    torque_max_ = VecX::Constant(n, std::numeric_limits<double>::infinity());
  }
  if (torque_max_.size() != n) {
    throw SpecError("torque_max",
                    "must be empty or have one entry per joint (" + std::to_string(n) + ")");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(torque_max_[i] > 0.0)) throw SpecError(indexed("torque_max", i), "must be > 0");
  }
}

JointServoState JointServo::make_state() const {
  const Eigen::Index n = num_joints();
  return JointServoState{VecX::Zero(n), VecX::Zero(n), VecX::Zero(n)};
}

void JointServo::reset(JointServoState& state) const {
  const Eigen::Index n = num_joints();
  state.integral.setZero(n);
  state.offset.setZero(n);
  state.last_torque.setZero(n);
}

bool JointServo::sized_for(const JointServoState& state) const {
  const Eigen::Index n = num_joints();
  return state.integral.size() == n && state.offset.size() == n && state.last_torque.size() == n;
}

void JointServo::check_sizes(const JointServoState& state, Eigen::Index q_desired,
                             Eigen::Index qd_desired, Eigen::Index q, Eigen::Index qd,
                             Eigen::Index tau) const {
  const Eigen::Index n = num_joints();
  if (!sized_for(state)) throw SpecError("state", "is not sized for this servo; use make_state()");
  if (q_desired != n || qd_desired != n || q != n || qd != n || tau != n) {
    throw SpecError("q", "q_desired, qd_desired, q, qd and tau must have one entry per joint (" +
                             std::to_string(n) + ")");
  }
}

void JointServo::torque(const JointServoState& state, const Eigen::Ref<const VecX>& q_desired,
                        const Eigen::Ref<const VecX>& qd_desired, const Eigen::Ref<const VecX>& q,
                        const Eigen::Ref<const VecX>& qd, Eigen::Ref<VecX> tau) const {
  check_sizes(state, q_desired.size(), qd_desired.size(), q.size(), qd.size(), tau.size());
  torque_unchecked(state, q_desired, qd_desired, q, qd, tau);
}

void JointServo::torque_unchecked(const JointServoState& state,
                                  const Eigen::Ref<const VecX>& q_desired,
                                  const Eigen::Ref<const VecX>& qd_desired,
                                  const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& qd,
                                  Eigen::Ref<VecX> tau) const {
  for (Eigen::Index i = 0; i < num_joints(); ++i) {
    const double e = q_desired[i] - q[i];        // eq 28
    const double e_dot = qd_desired[i] - qd[i];  // eq 29
    // Eq 32 plus the τ_update offset of Fig. 5, then the actuator limit.
    const double raw = gains_.kv[i] * e_dot + gains_.kp[i] * e + gains_.ki[i] * state.integral[i] +
                       state.offset[i];
    tau[i] = std::clamp(raw, -torque_max_[i], torque_max_[i]);
  }
}

void JointServo::step(JointServoState& state, const Eigen::Ref<const VecX>& q_desired,
                      const Eigen::Ref<const VecX>& qd_desired, const Eigen::Ref<const VecX>& q,
                      const Eigen::Ref<const VecX>& qd, double dt_s, Eigen::Ref<VecX> tau) const {
  if (!(dt_s >= 0.0 && std::isfinite(dt_s))) throw SpecError("dt_s", "must be finite and >= 0");
  check_sizes(state, q_desired.size(), qd_desired.size(), q.size(), qd.size(), tau.size());
  step_unchecked(state, q_desired, qd_desired, q, qd, dt_s, tau);
}

void JointServo::step_unchecked(JointServoState& state, const Eigen::Ref<const VecX>& q_desired,
                                const Eigen::Ref<const VecX>& qd_desired,
                                const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& qd,
                                double dt_s, Eigen::Ref<VecX> tau) const {
  assert(dt_s >= 0.0 && std::isfinite(dt_s) && sized_for(state));
  assert(q_desired.size() == num_joints() && qd_desired.size() == num_joints() &&
         q.size() == num_joints() && qd.size() == num_joints() && tau.size() == num_joints());
  torque_unchecked(state, q_desired, qd_desired, q, qd, tau);
  for (Eigen::Index i = 0; i < num_joints(); ++i) {
    state.last_torque[i] = tau[i];
    state.integral[i] += (q_desired[i] - q[i]) * dt_s;  // eq 31, ε̇ = e
  }
}

void JointServo::on_trajectory_update(JointServoState& state) const {
  if (offset_mode_ != UpdateOffsetMode::LastTorque) return;
  check_sizes(state, num_joints(), num_joints(), num_joints(), num_joints(), num_joints());
  state.offset = state.last_torque;  // τ_update: the last torque applied before the update
  state.integral.setZero();
}

}  // namespace floatarm::core
