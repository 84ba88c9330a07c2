#pragma once
// JSON <-> study::ScheduleBoundSpec and its result (docs/study.md, "How good
// can a schedule be"; `floatarm bound`):
//   {"grid": <sweep>, "num_updates": [1, 2, 3, 4, 6, 8],
//    "compare": [{"name": "paper"}, {"name": "refit", "coefficients": {"a0": ..}}],
//    "fit_family": true, "algorithm": "SBPLX", "maxeval": 80,
//    "family_maxeval": 120, "max_runs": 2000000, "threads": 0}
// Unknown fields are rejected; every error names its full path
// (`compare[1].coefficients.a0`, `num_updates[2]`, `grid.axes.mass_ratios`).
#include "floatarm/server/codec/json.hpp"
#include "floatarm/study/schedule_bound.hpp"

namespace floatarm::server::codec {

struct ScheduleBoundDocument {
  study::ScheduleBoundSpec bound;
  unsigned threads = 0;  // scenarios in parallel, 0 = one per core
};

// Decodes and validates (study::schedule_bound_cost, so an oversized bound is refused here).
ScheduleBoundDocument schedule_bound_document_from_json(const Json& document);
Json schedule_bound_spec_to_json(const study::ScheduleBoundSpec& spec);
Json schedule_bound_result_to_json(const study::ScheduleBoundResult& result);

}  // namespace floatarm::server::codec
