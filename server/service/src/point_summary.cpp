#include "floatarm/server/service/point_summary.hpp"

#include <cmath>
#include <limits>

#include "floatarm/server/codec/json.hpp"

namespace floatarm::server::service {
namespace {

using codec::Json;

using codec::number_or_null;
double number_or_nan(const Json& value) {
  return value.is_number() ? value.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

core::Termination termination_from(const std::string& text) {
  for (const core::Termination t :
       {core::Termination::Reached, core::Termination::MaxServos, core::Termination::Unreachable,
        core::Termination::JointLimit, core::Termination::NumericalFailure}) {
    if (core::to_string(t) == text) return t;
  }
  return core::Termination::NumericalFailure;
}

}  // namespace

store::NewPoint new_point(const study::SweepPoint& point) {
  store::NewPoint row;
  row.index = point.index;
  row.mass_ratio = point.mass_ratio;
  row.target_x_m = point.target_m.x();
  row.target_y_m = point.target_m.y();
  row.target_z_m = point.target_m.z();
  row.schedule_index = point.schedule_index;
  return row;
}

store::PointOutcome point_outcome(const study::PointResult& result) {
  store::PointOutcome outcome;
  outcome.index = result.point.index;
  if (result.failed) {
    outcome.state = store::State::Failed;
    outcome.error = result.error;
    outcome.error_field = result.error_field;
    return outcome;
  }
  const core::ScenarioResult& r = result.result;
  store::PointSummary& s = outcome.summary;
  s.termination = core::to_string(r.termination);
  s.final_error_m = r.final_error_m;
  Json errors = Json::array();
  for (const double e : r.errors_cm()) errors.push_back(number_or_null(e));
  s.errors_cm_json = errors.dump();
  // What the aggregates read of each movement: ACC_e and whether it completed.
  Json movements = Json::array();
  for (const core::MovementResult& m : r.movements) {
    movements.push_back({{"error_m", number_or_null(m.error_m)}, {"completed", m.completed},
                         {"updates", m.update_times_s.size()}, {"energy_J", number_or_null(m.energy_J)}});
  }
  s.movements_json = movements.dump();
  s.servos = r.servos();
  s.num_updates = r.num_updates;
  s.energy_J = r.energy_J;
  s.wall_time_s = result.wall_time_s;
  s.cached = result.cached;
  return outcome;
}

study::PointResult rebuild_point_result(const study::SweepGrid& grid, const store::PointRow& row) {
  study::PointResult result;
  result.point = grid.point(row.index);
  if (row.state != store::State::Succeeded) {
    result.failed = true;
    result.error = row.error;
    result.error_field = row.error_field;
    return result;
  }
  const store::PointSummary& s = row.summary;
  core::ScenarioResult& r = result.result;
  r.termination = termination_from(s.termination);
  r.final_error_m = s.final_error_m;
  r.num_updates = s.num_updates;
  r.energy_J = s.energy_J;
  const Json movements = Json::parse(s.movements_json.empty() ? "[]" : s.movements_json);
  for (std::size_t i = 0; i < movements.size(); ++i) {
    core::MovementResult m;
    m.index = static_cast<int>(i);
    m.error_m = number_or_nan(movements[i].value("error_m", Json()));
    m.completed = movements[i].value("completed", true);
    m.energy_J = number_or_nan(movements[i].value("energy_J", Json()));
    r.movements.push_back(m);
  }
  result.wall_time_s = s.wall_time_s;
  result.cached = s.cached;
  return result;
}

}  // namespace floatarm::server::service
