#pragma once
// JSON <-> study::SweepSpec (docs/sweep-format.md):
//   {"base": <scenario>, "axes": {"mass_ratios": <values>, "targets": <targets>,
//    "random": <random>, "schedules": [<schedule>...],
//    "fields": [{"path": .., "values": <values>}]},
//    "combination": "product" | "zip", "max_points": N}
// <values>: [v, ...] | {"from", "to", "step"} | {"from", "to", "count", "log"}.
// <random>: {"count": N, "seed": S, "mass_ratios": {"from", "to", "log"},
//   "targets": "workspace" | {"margin_fraction"} | {"r_min_m", "r_max_m"},
//   "joint_offsets": {"from", "to"}} (study/random_sampler.hpp).
// Unknown fields are rejected; every error is a core::SpecError naming the
// full field path (`axes.mass_ratios.step: must be > 0`). Decoding validates
// the sweep (study::point_count), so an oversized sweep is refused here.
#include <cstdint>
#include <string>

#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/study/sweep_spec.hpp"
#include "floatarm/study/values.hpp"

namespace floatarm::server::codec {

// A sweep document as `floatarm sweep` reads it: the sweep plus "threads"
// (0 = one per core).
struct SweepDocument {
  study::SweepSpec sweep;
  unsigned threads = 0;
};

study::Values values_from_json(const Json& values, const std::string& path);
Json values_to_json(const study::Values& values);

// Decodes and validates one sweep; `path` prefixes every error ("training").
study::SweepSpec sweep_from_json(const Json& sweep, const std::string& path = "");
Json sweep_to_json(const study::SweepSpec& sweep);

// The sweep plus "threads".
SweepDocument sweep_document_from_json(const Json& document);
Json sweep_document_to_json(const SweepDocument& document);

// Adds to `limits` the lists of the sweep at `prefix` ("", "training"): each
// axis's list (mass_ratios, targets, targets.x_m / y_m, schedules, a field's
// values) at most `max_points` long (an axis's every entry is at least one
// point: a longer list is a sweep over the limit, refused with 413 naming the
// list), and each listed target [x, y] or [x, y, z].
void add_sweep_limits(ParseLimits& limits, const std::string& prefix, std::uint64_t max_points);

// A non-negative integer no larger than `max` (2.0 is not an integer).
std::uint64_t read_unsigned(const Json& value, const std::string& path,
                            std::uint64_t max = (std::uint64_t{1} << 53));

}  // namespace floatarm::server::codec
