#pragma once
// Independent joint PD/PID servo (paper §6, eqs 28–40) with torque saturation and the
// τ_update offset applied after trajectory updates (§6, Fig. 5; docs/paper-reading.md §6).
//
// Units: per joint, q in rad (revolute) or m (prismatic); torque in N·m or N; nominal
// inertia in kg·m² or kg. Gains are per joint: K_p in N·m/rad, K_v in N·m·s/rad,
// K_I in N·m/(rad·s) (N/m, N·s/m, N/(m·s) for prismatic joints).
//
// The per-step calls allocate nothing when given vectors or contiguous blocks; an Eigen
// expression (q_f * 2, a + b) bound to Eigen::Ref<const VecX> is evaluated into a heap
// temporary by Eigen, so evaluate such inputs once outside the loop.

#include "floatarm/core/types.hpp"

namespace floatarm::core {

// What happens to the torque at a trajectory update.
enum class UpdateOffsetMode {
  // docs/paper-reading.md §6: the trajectory is replanned from the measured state (zero
  // error right after the update), so a constant offset equal to the last torque applied
  // before the update is added until the next update or the end of the movement.
  LastTorque,
  // The trajectory is replanned from the previous desired state, the error carries over
  // and no offset is added.
  None,
};

struct ServoGains {
  VecX kp;  // (n) proportional gains
  VecX kv;  // (n) derivative gains
  VecX ki;  // (n) integral gains (0 = PD, the paper's choice)
};

// Gains from the closed-loop error dynamics s² + K_v s + K_p (eqs 33–36), per unit inertia,
// scaled by each joint's nominal inertia J: K_p = J ω_n² (eq 35), K_v = J 2ζω_n (eq 36),
// K_I = J ki_per_unit. ζ = 1 is critical damping (eq 37); choose ω_n < ω_r / 2 (eq 40).
// omega_n_rad_s > 0, zeta >= 0, ki_per_unit >= 0 (1/s³), nominal_inertia > 0 (n).
ServoGains gains_from_natural_frequency(double omega_n_rad_s, double zeta,
                                        const Eigen::Ref<const VecX>& nominal_inertia,
                                        double ki_per_unit = 0.0);

// The servo's mutable state, owned by the simulation (sized once by JointServo::make_state).
struct JointServoState {
  VecX integral;     // (n) ε of eq 31, ∫ e dt, rad·s or m·s
  VecX offset;       // (n) τ_update, N·m or N
  VecX last_torque;  // (n) the torque of the latest step(), after saturation
};

class JointServo {
 public:
  // torque_max: (n) saturation limits > 0, +inf for none; empty means no limits.
  // Throws SpecError for size mismatches, negative or non-finite gains, torque_max <= 0.
  explicit JointServo(ServoGains gains, VecX torque_max = VecX(),
                      UpdateOffsetMode offset_mode = UpdateOffsetMode::LastTorque);

  Eigen::Index num_joints() const { return gains_.kp.size(); }
  const ServoGains& gains() const { return gains_; }
  const VecX& torque_max() const { return torque_max_; }
  UpdateOffsetMode offset_mode() const { return offset_mode_; }

  // A zeroed state of the right size (allocates; call once per simulation).
  JointServoState make_state() const;
  // Zeroes a state in place (no allocation when it already has the right size).
  void reset(JointServoState& state) const;

  // τ = sat(K_v ė + K_p e + K_I ε + τ_update) (eq 32) with e = q_d − q (eq 28),
  // ė = q̇_d − q̇ (eq 29). Does not change the state or allocate. All inputs (n); throws
  // SpecError for an input or a state of another size.
  void torque(const JointServoState& state, const Eigen::Ref<const VecX>& q_desired,
              const Eigen::Ref<const VecX>& qd_desired, const Eigen::Ref<const VecX>& q,
              const Eigen::Ref<const VecX>& qd, Eigen::Ref<VecX> tau) const;

  // One control step of dt_s >= 0: tau = torque(...), remembered as last_torque, then
  // ε += e dt (eq 31, the torque held over the step). Does not allocate. Throws SpecError
  // for a negative or non-finite dt_s and as torque().
  void step(JointServoState& state, const Eigen::Ref<const VecX>& q_desired,
            const Eigen::Ref<const VecX>& qd_desired, const Eigen::Ref<const VecX>& q,
            const Eigen::Ref<const VecX>& qd, double dt_s, Eigen::Ref<VecX> tau) const;

  // step() without its checks, for a control loop whose sizes and period were checked once
  // when it was set up (the scenario runner, every control period); assert()ed in debug
  // builds.
  void step_unchecked(JointServoState& state, const Eigen::Ref<const VecX>& q_desired,
                      const Eigen::Ref<const VecX>& qd_desired, const Eigen::Ref<const VecX>& q,
                      const Eigen::Ref<const VecX>& qd, double dt_s, Eigen::Ref<VecX> tau) const;

  // Call right after the trajectory is replanned. LastTorque: τ_update = last_torque (it
  // replaces the previous offset, which last_torque already contains) and ε = 0 (its
  // contribution is now inside the offset). None: the state is unchanged.
  void on_trajectory_update(JointServoState& state) const;

 private:
  void check_sizes(const JointServoState& state, Eigen::Index q_desired, Eigen::Index qd_desired,
                   Eigen::Index q, Eigen::Index qd, Eigen::Index tau) const;
  bool sized_for(const JointServoState& state) const;
  void torque_unchecked(const JointServoState& state, const Eigen::Ref<const VecX>& q_desired,
                        const Eigen::Ref<const VecX>& qd_desired, const Eigen::Ref<const VecX>& q,
                        const Eigen::Ref<const VecX>& qd, Eigen::Ref<VecX> tau) const;

  ServoGains gains_;
  VecX torque_max_;  // (n), +inf where unlimited
  UpdateOffsetMode offset_mode_;
};

}  // namespace floatarm::core
