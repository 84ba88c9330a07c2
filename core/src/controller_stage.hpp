#pragma once
// The controller stage of the scenario runner: what turns the measured state into joint
// torques during one movement. The runner (scenario_runner.cpp) owns the sequence of
// movements and the overcompensation (endpoint_correction.hpp), the physics, the indices
// (performance_indices.hpp) and the checks; a controller owns how the arm is driven to the
// target within a movement. The paper's inverse-kinematics updating
// (ik_updating_controller.hpp) is the one controller here. Another family (resolved-motion
// rate control through the generalized Jacobian, say) is another class with the same calls:
//
//   // At the movement's start, from the measured q (nq) and v (nv).
//   std::optional<Stop> begin_movement(const MovementRequest&, const VecX& q, const VecX& v,
//                                      MovementPlan& plan);
//   // Control period `tick` of the movement: the joint torque (n) held over it.
//   std::optional<Stop> control(long tick, const VecX& q, const VecX& v, VecX& torque,
//                               bool& updated);
//   // After the last period; the desired state becomes the one at the movement's end.
//   void end_movement();
//   // The desired joint position and velocity (n each) it servoes to, for the samples.
//   const VecX& q_desired() const;
//   const VecX& qd_desired() const;
//
// A Stop ends the run (an unreachable target, a joint limit); runtime outcomes are never
// exceptions.

#include "floatarm/core/update_schedule.hpp"
#include "movement_stop.hpp"

namespace floatarm::core::detail {

// What the runner asks of one movement.
struct MovementRequest {
  int index = 0;                             // 0 the first movement, k the k-th endpoint servo
  double nominal_duration_s = 0.0;           // before velocity time scaling (§5), s
  const UpdateSchedule* schedule = nullptr;  // when to update (§9.1, eqs 43–50)
  double delta_e_percent = 0.0;  // Δe: required end-effector travel, % of the arm (eq 44)
  bool eoc_at_start = false;     // overcompensate (§8.3) the movement's first target
  bool eoc_at_updates = false;   // ... and the targets of its updates
};

// What the controller planned: the movement's length in whole control periods.
struct MovementPlan {
  long periods = 0;         // control periods, >= 1
  double duration_s = 0.0;  // periods × the control period, s
};

}  // namespace floatarm::core::detail
