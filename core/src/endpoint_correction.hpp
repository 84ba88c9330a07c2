#pragma once
// Endpoint overcompensation (EOC) and endpoint servoing (EPS), paper §8.3 and §10: what
// follows a first, updated movement that leaves the end-effector outside the tolerance.
//
// EPS performs further, shorter movements, each planned and updated like the first,
// until the error is within the tolerance or the servo limit is used up (§8.3: "either a
// set number of EPS ... or a maximum allowed error"; §10: up to 5 servos of 6 s to 1 cm).
// EOC moves the inverse-kinematics target beyond the desired point, along the error that
// remains (§8.3), for the movements the rule of §10 picks.

#include <string>

#include "floatarm/core/scenario.hpp"
#include "floatarm/core/types.hpp"

namespace floatarm::core::detail {

// §8.3 (docs/paper-reading.md §9): p_ik = p_d + g (p_d − p_ee), all in the inertial frame,
// m; g in (0, 1].
Vec3 overcompensated_target(const Vec3& desired_m, const Vec3& end_effector_m, double gain);

// Which IK solves overcompensate (EocSpec), movement by movement.
class EndpointOvercompensation {
 public:
  EndpointOvercompensation(const EocSpec& spec, double arm_length_m);

  // The next movement overcompensates its first solve...
  bool at_movement_start() const { return on_; }
  // ... and the solves of its updates (EocApplication::EverySolve).
  bool at_updates() const { return on_ && spec_.apply_at == EocApplication::EverySolve; }

  // §10, EocMode::PaperRule: "if the end-effector error is greater than 25% of the total
  // manipulator length after the first movement, EOC is used for the remaining iterations".
  void after_movement(int index, double error_m);

 private:
  const EocSpec& spec_;
  double arm_length_m_;
  bool on_;
};

// The movements of a run: 0 is the first, 1..max_servos the endpoint servos (ServoingSpec).
class EndpointServoing {
 public:
  explicit EndpointServoing(const ScenarioSpec& spec) : spec_(spec) {}

  int num_movements() const { return 1 + spec_.servoing.max_servos; }
  // Before velocity time scaling, s.
  double nominal_duration_s(int index) const;
  const UpdateSchedule& schedule(int index) const;
  bool within_tolerance(double error_m) const { return error_m <= spec_.servoing.tolerance_m; }
  // Why the run ends when every servo is used and the error is still above the tolerance.
  std::string limit_message() const;

 private:
  const ScenarioSpec& spec_;
};

}  // namespace floatarm::core::detail
