// Sweeps and their points as text and rows (sweep_documents.hpp).
#include "floatarm/server/codec/sweep_documents.hpp"

#include <optional>
#include <utility>

#include "floatarm/server/codec/json_sweep.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/server/codec/scenario_documents.hpp"

namespace floatarm::server::codec {

study::SweepSpec decode_sweep_submission(std::string_view text, std::uint64_t max_points) {
  // Built once per thread and limit, not per request (a submission's decode
  // is a few microseconds; the limits' strings were a tenth of it).
  thread_local std::optional<std::pair<std::uint64_t, ParseLimits>> limits;
  if (!limits || limits->first != max_points) {
    limits.emplace(max_points, request_limits(static_cast<std::size_t>(max_points)));
    add_sweep_limits(limits->second, "", max_points);
  }
  return sweep_document_from_json(parse_json(text, limits->second)).sweep;
}

std::string encode_sweep(const study::SweepSpec& sweep) { return sweep_to_json(sweep).dump(); }

study::SweepSpec decode_sweep(std::string_view text) { return sweep_from_json(parse_json(text)); }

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
  outcome.result_json = encode_scenario_result(result.result);
  outcome.wall_time_s = result.wall_time_s;
  outcome.cached = result.cached;
  return outcome;
}

study::PointResult point_result(const study::SweepGrid& grid, const store::PointRow& row) {
  study::PointResult result;
  result.point = grid.point(row.index);
  if (row.state != store::State::Succeeded) {
    result.failed = true;
    result.error = row.error;
    result.error_field = row.error_field;
    return result;
  }
  result.result = decode_scenario_result(row.result_json);
  result.wall_time_s = row.wall_time_s;
  result.cached = row.cached;
  return result;
}

}  // namespace floatarm::server::codec
