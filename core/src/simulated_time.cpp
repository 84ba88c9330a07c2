#include "floatarm/core/simulated_time.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "floatarm/core/spec_error.hpp"

namespace floatarm::core {
namespace {

// The movement time before velocity time scaling (§5): T = min(T_nominal, max_duration_s)
// (time_scaling.hpp), in whole control periods.
double planned_duration_s(double nominal_s, const ScenarioSpec& spec) {
  const double lower = std::min(nominal_s, spec.trajectory.max_movement_time_s);
  return static_cast<double>(movement_periods(lower, spec.control_period_s)) * spec.control_period_s;
}

bool speed_limited(const ScenarioSpec& spec) {
  if (std::isfinite(spec.trajectory.max_joint_velocity)) return true;
  return std::any_of(spec.model.links.begin(), spec.model.links.end(),
                     [](const LinkSpec& link) { return std::isfinite(link.limits.velocity_max); });
}

std::string seconds(double s) {
  std::ostringstream out;
  out.precision(6);
  out << s << " s";
  return out.str();
}

}  // namespace

long movement_periods(double duration_s, double control_period_s) {
  return std::max<long>(1, std::lround(duration_s / control_period_s));
}

SimulatedTimeBound simulated_time_bound(const ScenarioSpec& spec) {
  SimulatedTimeBound bound;
  bound.first_movement_s = planned_duration_s(spec.movement_time_s, spec);
  bound.servo_movement_s = planned_duration_s(spec.servoing.movement_time_s, spec);
  bound.servos = spec.servoing.max_servos;
  bound.total_s = bound.first_movement_s;
  for (int k = 0; k < bound.servos; ++k) bound.total_s += bound.servo_movement_s;
  bound.stretchable = speed_limited(spec);
  return bound;
}

void check_simulated_time(const ScenarioSpec& spec, double budget_s) {
  const SimulatedTimeBound bound = simulated_time_bound(spec);
  if (bound.total_s <= budget_s) return;
  std::ostringstream message;
  message << "the worst case simulates " << seconds(bound.total_s) << " (the first movement "
          << seconds(bound.first_movement_s) << " + " << bound.servos << " endpoint servos of "
          << seconds(bound.servo_movement_s) << ", §8.3, §10), more than the budget of "
          << seconds(budget_s) << " per scenario";
  std::string field;
  if (bound.first_movement_s > budget_s) {
    field = "movement_time_s";
  } else if (bound.first_movement_s + bound.servo_movement_s <= budget_s) {
    field = "servoing.max_servos";
    const auto fit = static_cast<long>((budget_s - bound.first_movement_s) / bound.servo_movement_s);
    message << ": at most " << fit << " servos of " << seconds(bound.servo_movement_s) << " fit";
  } else {
    field = "servoing.movement_time_s";
  }
  throw SpecError(field, message.str(), SpecError::Kind::OverLimit);
}

}  // namespace floatarm::core
