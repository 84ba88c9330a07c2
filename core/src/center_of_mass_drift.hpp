#pragma once
// A check that the simulation still resolves the motion. No external force acts on the
// system, so its centre of mass moves at the initial momentum over the total mass. A drift
// beyond 1e-4 of the arm length (0.4 mm for the paper's arm; the default step keeps it near
// 1e-7) means the integration no longer resolves the motion, typically a servo too stiff
// for the control rate: the run reports it instead of returning physics that did not happen.

#include <optional>

#include "floatarm/core/robot_model.hpp"
#include "floatarm/core/types.hpp"
#include "movement_stop.hpp"

namespace floatarm::core::detail {

class CenterOfMassDrift {
 public:
  // Control periods between two checks (each evaluates the centre of mass).
  static constexpr long kCheckEvery = 10;

  // The line the centre of mass follows from the initial state q0 (nq), v0 (nv).
  CenterOfMassDrift(const RobotModel& model, const VecX& q0, const VecX& v0);

  // A NumericalFailure when the centre of mass at q (nq) is too far off that line at t_s.
  std::optional<Stop> check(const VecX& q, double t_s) const;

 private:
  const RobotModel& model_;
  Vec3 com_start_;     // m, inertial frame
  Vec3 com_velocity_;  // m/s
};

}  // namespace floatarm::core::detail
