#include "endpoint_correction.hpp"

namespace floatarm::core::detail {

Vec3 overcompensated_target(const Vec3& desired_m, const Vec3& end_effector_m, double gain) {
  return desired_m + gain * (desired_m - end_effector_m);
}

EndpointOvercompensation::EndpointOvercompensation(const EocSpec& spec, double arm_length_m)
    : spec_(spec), arm_length_m_(arm_length_m), on_(spec.mode == EocMode::Always) {}

void EndpointOvercompensation::after_movement(int index, double error_m) {
  if (index == 0 && spec_.mode == EocMode::PaperRule &&
      error_m > spec_.threshold_fraction * arm_length_m_) {
    on_ = true;
  }
}

double EndpointServoing::nominal_duration_s(int index) const {
  return index > 0 ? spec_.servoing.movement_time_s : spec_.movement_time_s;
}

const UpdateSchedule& EndpointServoing::schedule(int index) const {
  return index > 0 && spec_.servoing.own_schedule ? spec_.servoing.schedule : spec_.schedule;
}

std::string EndpointServoing::limit_message() const {
  return "the error is above the tolerance after " + std::to_string(spec_.servoing.max_servos) +
         " servos";
}

}  // namespace floatarm::core::detail
