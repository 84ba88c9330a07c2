#include "floatarm/server/service/point_summary.hpp"

#include "floatarm/server/codec/json_scenario.hpp"
#include "floatarm/server/codec/json_text.hpp"

namespace floatarm::server::service {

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
  outcome.result_json = codec::scenario_result_to_json(result.result, false).dump();
  outcome.wall_time_s = result.wall_time_s;
  outcome.cached = result.cached;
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
  result.result = codec::scenario_result_from_json(codec::parse_json(row.result_json));
  result.wall_time_s = row.wall_time_s;
  result.cached = row.cached;
  return result;
}

}  // namespace floatarm::server::service
