#include "floatarm/server/codec/json_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/robot_model.hpp"
#include "floatarm/server/codec/json_scenario.hpp"

namespace floatarm::server::codec {
namespace {

Json point_json(const core::Vec3& p) {
  return Json::array({number_or_null(p.x()), number_or_null(p.y()), number_or_null(p.z())});
}

// The sample indices kept: every `stride`-th, and always the last one.
std::vector<std::size_t> kept_samples(std::size_t count, std::size_t max_samples) {
  std::vector<std::size_t> kept;
  if (count == 0) return kept;
  const std::size_t cap = std::max<std::size_t>(2, max_samples);
  const std::size_t stride = count <= cap ? 1 : (count - 1 + cap - 2) / (cap - 1);
  for (std::size_t i = 0; i < count; i += stride) kept.push_back(i);
  if (kept.back() != count - 1) kept.push_back(count - 1);
  return kept;
}

// Base origin, each joint axis in chain order, then the end-effector.
Json arm_polyline(const core::RobotModel& model, const core::VecX& q) {
  // link_world_poses: [0] the base, [i + 1] link i at its joint axis.
  Json chain = Json::array();
  for (const core::Pose& body : core::link_world_poses(model, q)) chain.push_back(point_json(body.position));
  chain.push_back(point_json(core::end_effector_position(model, q)));
  return chain;
}

}  // namespace

Json trajectory_to_json(const core::ScenarioSpec& spec, const core::ScenarioResult& result,
                         std::size_t max_samples) {
  const core::RobotModel model(spec.model);
  Json document = Json::object();
  const std::vector<std::string> columns = scenario_trajectory_columns(model);
  document["columns"] = columns;
  Json rows = Json::array();
  Json chains = Json::array();
  const std::vector<std::size_t> kept = kept_samples(result.trajectory.size(), max_samples);
  for (const std::size_t k : kept) {
    const core::ScenarioSample& sample = result.trajectory[k];
    Json row = Json::array();
    for (const double value : scenario_trajectory_row(model, sample)) row.push_back(number_or_null(value));
    rows.push_back(std::move(row));
    const bool finite = sample.q.allFinite();
    chains.push_back(finite ? arm_polyline(model, sample.q) : Json::array());
  }
  document["rows"] = std::move(rows);
  document["chain_m"] = std::move(chains);
  document["target_m"] = point_json(spec.target_m);
  Json movements = Json::array();
  for (const core::MovementResult& m : result.movements) {
    movements.push_back({{"index", m.index},
                         {"start_time_s", m.start_time_s},
                         {"duration_s", m.duration_s},
                         {"error_m", number_or_null(m.error_m)},
                         {"completed", m.completed},
                         {"update_times_s", m.update_times_s}});
  }
  document["movements"] = std::move(movements);
  document["stored_samples"] = kept.size();
  // At the requested spacing, before the run's recorder dropped any (RecordSpec::max_samples).
  document["recorded_samples"] = std::max(result.trajectory_samples_taken, result.trajectory.size());
  return document;
}

}  // namespace floatarm::server::codec
