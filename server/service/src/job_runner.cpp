#include "floatarm/server/service/job_runner.hpp"

#include <exception>

#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/scenario_documents.hpp"

namespace floatarm::server::service {

store::JobOutcome run_job(const std::string& spec_json, const ServiceLimits& limits) {
  store::JobOutcome outcome;
  try {
    core::ScenarioSpec spec = codec::decode_scenario(spec_json);
    spec.record.trajectory = true;  // the dashboard replays every job
    const core::ScenarioResult result = core::run_scenario(spec);
    outcome.state = store::State::Succeeded;
    outcome.summary_json = codec::encode_job_summary(result);
    outcome.result_json = codec::encode_scenario_result(result);
    outcome.trajectory_json =
        codec::encode_trajectory(spec, result, limits.max_trajectory_samples);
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
