#pragma once
// What one scenario run produces: the termination reason and the paper's
// performance indices (§9, eq 41): ACC_e after every movement, EN_j, NUM_u and
// DIST_b, plus the update instants and, when asked, the sampled trajectory.

#include <cstddef>
#include <string>
#include <vector>

#include "floatarm/core/types.hpp"

namespace floatarm::core {

enum class Termination {
  Reached,           // error within the tolerance
  MaxServos,         // the servo limit was used up
  Unreachable,       // the target left the workspace at an IK solve (§7, §10)
  JointLimit,        // an IK solution needed a joint beyond its limits (§10)
  NumericalFailure,  // the integration produced a non-finite state
  Stopped,           // a stop was requested, or the next movement would pass the
                     // simulated-time budget (RunLimits, scenario_runner.hpp)
};

std::string to_string(Termination termination);

struct MovementResult {
  int index = 0;                 // 0 = the first movement, k = the k-th servo
  double start_time_s = 0.0;     // scenario time at the start
  double duration_s = 0.0;       // after velocity time scaling
  double error_m = 0.0;          // |p_ee − p_d| at the end (ACC_e); NaN if the movement failed
  bool completed = true;         // false when it ended early (unreachable, joint limit, numerics)
  bool eoc = false;              // overcompensation used in this movement
  double delta_e_percent = 0.0;  // required end-effector travel, % of arm length (Δe)
  std::vector<double> update_times_s;  // scenario time of each update performed
  double energy_J = 0.0;         // EN_j of this movement
};

struct BaseDisturbance {
  double final_displacement_m = 0.0;   // |R(end) − R(0)|
  double max_displacement_m = 0.0;     // max_t |R(t) − R(0)|
  double final_rotation_rad = 0.0;     // rotation angle between base attitudes at 0 and end
  double max_rotation_rad = 0.0;
  double peak_linear_acceleration_m_s2 = 0.0;     // max over control periods of |Δṙ|/Δt
  double peak_angular_acceleration_rad_s2 = 0.0;  // max of |Δω|/Δt
};

struct ScenarioSample {
  double time_s = 0.0;
  VecX q;                  // nq: base pose and joints
  VecX v;                  // nv
  VecX joint_desired;      // n, q_d
  VecX joint_velocity_desired;  // n
  VecX torque;             // n, applied over the next control period
  Vec3 end_effector_m;     // inertial frame
  int movement = 0;
};

struct ScenarioResult {
  Termination termination = Termination::Reached;
  int termination_movement = 0;  // index of the movement where the run ended
  std::string message;
  std::vector<MovementResult> movements;
  double final_error_m = 0.0;
  double energy_J = 0.0;         // EN_j = ∫ Σ|τ_i q̇_i| dt over all movements
  int num_updates = 0;           // NUM_u over all movements
  BaseDisturbance base;
  double simulated_time_s = 0.0;
  // When spec.record.trajectory: evenly spaced from t = 0, the last state at the end, at
  // most spec.record.max_samples of them (RecordSpec).
  std::vector<ScenarioSample> trajectory;
  // Samples at the requested spacing before any was dropped for the cap (the last included).
  std::size_t trajectory_samples_taken = 0;

  int servos() const { return movements.empty() ? 0 : static_cast<int>(movements.size()) - 1; }
  // Error after each movement in cm, as the paper's tables print it (61:30:17:12:1).
  std::vector<double> errors_cm() const;
};

}  // namespace floatarm::core
