#pragma once
// The paper's controller (§4–6): inverse-kinematics updating. The IK is solved with the
// base taken as fixed where it is measured, a quintic per joint leads to the solution
// (time-scaled to the joint speed limits), a PD(ID) servo tracks it, and at the scheduled
// instants the base is measured again, the IK re-solved and each quintic replanned to the
// new solution, keeping the final time. The calls are those of controller_stage.hpp.

#include <cstddef>
#include <optional>
#include <vector>

#include "controller_stage.hpp"
#include "floatarm/core/joint_servo.hpp"
#include "floatarm/core/joint_trajectory.hpp"
#include "floatarm/core/robot_model.hpp"
#include "floatarm/core/scenario.hpp"

namespace floatarm::core::detail {

class IkUpdatingController {
 public:
  // `model` is built from spec.model; both outlive the controller. spec is validated.
  IkUpdatingController(const ScenarioSpec& spec, const RobotModel& model);

  // From the measured q (nq), v (nv): solve the IK for the (overcompensated) target with the
  // base held where it is (§4), stretch the movement to the joint speed limits (§5), plan a
  // quintic per joint from the measured joint state to the solution at rest (eqs 22–27) and
  // put the scheduled update instants (eqs 43–50) on control ticks.
  std::optional<Stop> begin_movement(const MovementRequest& request, const VecX& q, const VecX& v,
                                     MovementPlan& plan);

  // Control period `tick`: at an update tick, solve again from the measured state and replan
  // to the new solution (docs/paper-reading.md §5; sets `updated`); then the servo's torque (n) along the
  // trajectory (§6, eq 32).
  std::optional<Stop> control(long tick, const VecX& q, const VecX& v, VecX& torque, bool& updated);

  // After the last period: the desired state becomes the one at the movement's end.
  void end_movement();

  // (n) of the latest control() or end_movement().
  const VecX& q_desired() const { return q_desired_; }
  const VecX& qd_desired() const { return qd_desired_; }

 private:
  Vec3 ik_target(bool overcompensate, const VecX& q) const;
  std::optional<Stop> solve(bool overcompensate, const VecX& q, VecX& solution) const;
  double scaled_duration(double nominal_s, const VecX& q, const VecX& goal) const;

  const ScenarioSpec& spec_;
  const RobotModel& model_;
  double dt_;                    // control period, s
  double heuristic_mass_ratio_;  // the R_M the schedule is told
  JointServo servo_;
  JointServoState servo_state_;
  JointTrajectory trajectory_;
  double duration_s_ = 0.0;         // of the current movement
  std::vector<long> update_ticks_;  // ascending, in (0, periods)
  std::size_t next_update_ = 0;
  bool eoc_at_updates_ = false;
  VecX goal_;                                  // (n) the latest IK solution
  VecX q_desired_, qd_desired_, qdd_desired_;  // (n) sized once: no checks per tick
};

}  // namespace floatarm::core::detail
