#include "floatarm/server/service/job_runner.hpp"

#include <algorithm>
#include <exception>

#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/scenario_documents.hpp"

namespace floatarm::server::service {

JobRun run_job(const std::string& spec_json, const ServiceLimits& limits,
               const core::CancellationToken* stop) {
  JobRun run;
  store::JobOutcome& outcome = run.outcome;
  try {
    core::ScenarioSpec spec = codec::decode_scenario(spec_json);
    spec.record.trajectory = true;  // the dashboard replays every job
    spec.record.max_samples = std::max<std::size_t>(2, limits.max_trajectory_samples);  // held while it runs
    const core::ScenarioResult result =
        core::run_scenario(spec, core::RunLimits{stop, limits.max_simulated_time_s});
    if (stop != nullptr && stop->cancelled() && result.termination == core::Termination::Stopped) {
      run.stopped = true;
      return run;
    }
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
  return run;
}

}  // namespace floatarm::server::service
