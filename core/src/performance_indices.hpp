#pragma once
// The paper's performance indices (§9, eq 41), measured along a run:
//   ACC_e   the end-effector accuracy in the inertial frame: the error after each movement;
//   EN_j    the energy the joints expend, ∫ Σ|τ_i q̇_i| dt;
//   NUM_u   the number of inverse-kinematics updates;
//   DIST_b  the base disturbance: its displacement, rotation and peak accelerations.
// Accuracy comes first; the number of updates, the energy and the disturbance are
// "considered but not strictly adhered to" (§9.1).

#include "floatarm/core/robot_model.hpp"
#include "floatarm/core/scenario_result.hpp"
#include "floatarm/core/types.hpp"

namespace floatarm::core::detail {

// ACC_e: |p_ee(q) − p_d|, inertial frame, m.
double end_effector_error_m(const RobotModel& model, const VecX& q, const Vec3& target_m);

// EN_j and DIST_b period by period; the totals at the end of the run.
class PerformanceIndices {
 public:
  // DIST_b is measured from the base pose at q_start (nq).
  PerformanceIndices(const RobotModel& model, const VecX& q_start);

  // Before each control period: the state q (nq), v (nv) it starts from.
  void begin_period(const VecX& q, const VecX& v);
  // After it, in state q, v with `torque` (n) held over dt_s: EN_j of `movement` and DIST_b.
  void end_period(const VecX& q, const VecX& v, const VecX& torque, double dt_s,
                  MovementResult& movement);

  // In the final state q: ACC_e of the run, the final DIST_b, and EN_j and NUM_u summed
  // over result.movements.
  void finish(const VecX& q, const Vec3& target_m, ScenarioResult& result) const;

 private:
  double rotation_from_start(const VecX& q) const;  // rad

  const RobotModel& model_;
  Pose base_start_;
  BaseDisturbance base_;
  VecX joints_before_;  // (n) joint positions at the start of the period
  VecX v_before_;       // (nv) velocities at the start of the period
};

}  // namespace floatarm::core::detail
