#pragma once
// A job's stored trajectory as a Json value (scenario_documents.hpp has the
// document as text, what the service stores).

#include <cstddef>

#include "floatarm/core/scenario.hpp"
#include "floatarm/core/scenario_result.hpp"
#include "floatarm/server/codec/json.hpp"

namespace floatarm::server::codec {

// {"columns", "rows", "chain_m", "target_m", "movements", "stored_samples",
//  "recorded_samples"} with at most `max_samples` rows.
Json trajectory_to_json(const core::ScenarioSpec& spec, const core::ScenarioResult& result,
                        std::size_t max_samples);

}  // namespace floatarm::server::codec
