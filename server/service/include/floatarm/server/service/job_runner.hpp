#pragma once
// One job: the stored scenario run once, with its trajectory recorded, and
// what the store keeps of it (summary, full result, decimated trajectory).

#include <string>

#include "floatarm/server/service/service_limits.hpp"
#include "floatarm/server/store/store.hpp"

namespace floatarm::server::service {

// Never throws: a scenario that cannot run is a failed outcome with its field.
store::JobOutcome run_job(const std::string& spec_json, const ServiceLimits& limits);

}  // namespace floatarm::server::service
