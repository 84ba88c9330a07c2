#include "floatarm/server/service/job_runner.hpp"

#include <cmath>
#include <exception>

#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json_scenario.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/server/service/job_trajectory.hpp"

namespace floatarm::server::service {
namespace {

using codec::Json;

using codec::number_or_null;

// What list views show of a finished job.
Json job_summary(const core::ScenarioResult& result) {
  Json errors = Json::array();
  for (const double e : result.errors_cm()) errors.push_back(number_or_null(e));
  return {{"termination", core::to_string(result.termination)},
          {"final_error_m", number_or_null(result.final_error_m)},
          {"errors_cm", std::move(errors)},
          {"servos", result.servos()},
          {"num_updates", result.num_updates},
          {"energy_J", number_or_null(result.energy_J)}};
}

}  // namespace

store::JobOutcome run_job(const std::string& spec_json, const ServiceLimits& limits) {
  store::JobOutcome outcome;
  try {
    core::ScenarioSpec spec = codec::scenario_from_json(codec::parse_json(spec_json));
    spec.record.trajectory = true;  // the dashboard replays every job
    const core::ScenarioResult result = core::run_scenario(spec);
    outcome.state = store::State::Succeeded;
    outcome.summary_json = job_summary(result).dump();
    outcome.result_json = codec::scenario_result_to_json(result, false).dump();
    outcome.trajectory_json = trajectory_document(spec, result, limits.max_trajectory_samples).dump();
  } catch (const core::SpecError& e) {
    outcome.state = store::State::Failed;
    outcome.error = e.what();
    outcome.error_field = e.field();
  } catch (const std::exception& e) {
    outcome.state = store::State::Failed;
    outcome.error = e.what();
  }
  return outcome;
}

}  // namespace floatarm::server::service
