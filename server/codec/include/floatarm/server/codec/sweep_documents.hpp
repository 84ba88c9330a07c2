#pragma once
// Sweeps and their points as the text and rows the store keeps, for callers
// that see no JSON library (the service). Decoders throw ParseError or
// core::SpecError (naming the field; kind OverLimit for a sweep over its own
// max_points).

#include <cstdint>
#include <string>
#include <string_view>

#include "floatarm/server/store/rows.hpp"
#include "floatarm/study/sweep_grid.hpp"
#include "floatarm/study/sweep_runner.hpp"
#include "floatarm/study/sweep_spec.hpp"

namespace floatarm::server::codec {

// A sweep document as `floatarm sweep` reads it (docs/sweep-format.md; its
// "threads" is the CLI's and is not kept), submitted to a server that runs at
// most `max_points` points per sweep: an axis's list longer than that is
// refused while the text is parsed (OverLimit, naming the list), and the
// document may hold request_limits(max_points) values at most.
study::SweepSpec decode_sweep_submission(std::string_view text, std::uint64_t max_points);
// The stored form: every field written out, and read back.
std::string encode_sweep(const study::SweepSpec& sweep);
study::SweepSpec decode_sweep(std::string_view text);

// A point between the study layer and the store: its row at submission (the
// columns queries filter on), its outcome (the whole scenario result as
// encode_scenario_result writes it), and a stored row as the same PointResult
// again, so the study layer's aggregates run unchanged on what was stored.
store::NewPoint new_point(const study::SweepPoint& point);
store::PointOutcome point_outcome(const study::PointResult& result);
study::PointResult point_result(const study::SweepGrid& grid, const store::PointRow& row);

}  // namespace floatarm::server::codec
