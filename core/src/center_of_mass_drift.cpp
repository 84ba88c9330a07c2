#include "center_of_mass_drift.hpp"

#include <string>

#include "floatarm/core/dynamics.hpp"
#include "floatarm/core/kinematics.hpp"

namespace floatarm::core::detail {

CenterOfMassDrift::CenterOfMassDrift(const RobotModel& model, const VecX& q0, const VecX& v0)
    : model_(model), com_start_(center_of_mass(model, q0)) {
  Workspace ws(model);
  com_velocity_ = momentum(model, ws, q0, v0).linear / model.total_mass_kg();
}

std::optional<Stop> CenterOfMassDrift::check(const VecX& q, double t_s) const {
  const Vec3 expected = com_start_ + com_velocity_ * t_s;
  const double drift = (center_of_mass(model_, q) - expected).norm();
  if (drift <= 1e-4 * model_.arm_length_m()) return std::nullopt;
  return Stop{Termination::NumericalFailure,
              "the system centre of mass drifted " + std::to_string(drift) +
                  " m by t = " + std::to_string(t_s) +
                  " s: the integration does not resolve the motion (servo too stiff for the "
                  "control period, or step too large)"};
}

}  // namespace floatarm::core::detail
