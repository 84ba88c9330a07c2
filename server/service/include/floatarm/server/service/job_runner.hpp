#pragma once
// One job: the stored scenario run once, with its trajectory recorded, and
// what the store keeps of it (summary, full result, decimated trajectory).

#include <string>

#include "floatarm/core/cancellation.hpp"
#include "floatarm/server/service/service_limits.hpp"
#include "floatarm/server/store/store.hpp"

namespace floatarm::server::service {

struct JobRun {
  // The run was stopped by `stop` (a cancel, a shutdown): there is no outcome,
  // and the job goes back to the store as it was (Store::release_job).
  bool stopped = false;
  store::JobOutcome outcome;
};

// Never throws: a scenario that cannot run is a failed outcome with its field.
// The run holds at most limits.max_trajectory_samples samples and is bounded
// by limits.max_simulated_time_s; `stop` is read between control periods.
JobRun run_job(const std::string& spec_json, const ServiceLimits& limits,
               const core::CancellationToken* stop = nullptr);

}  // namespace floatarm::server::service
