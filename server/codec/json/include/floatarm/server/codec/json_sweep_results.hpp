#pragma once
// A sweep's results as JSON and CSV, shared by `floatarm sweep` and the HTTP
// API: the aggregates (overall, per axis value, the paper's target tables),
// one point, and the one-row-per-point CSV (docs/sweep-format.md).

#include <string>
#include <vector>

#include "floatarm/server/codec/json.hpp"
#include "floatarm/study/aggregates.hpp"
#include "floatarm/study/sweep_grid.hpp"
#include "floatarm/study/sweep_runner.hpp"

namespace floatarm::server::codec {

Json aggregates_to_json(const study::SweepAggregates& aggregates);
Json point_to_json(const study::SweepGrid& grid, const study::PointResult& point);
// "61:30:17:12:1": the error after each movement, cm, as the paper's tables print it.
std::string errors_text(const std::vector<double>& errors_cm);
std::string points_csv(const study::SweepGrid& grid, const std::vector<study::PointResult>& points);
// A result's cells of both points CSVs (this one and the API's):
// termination,errors_cm,final_error_m,servos,num_updates,energy_J.
std::string result_csv_cells(const core::ScenarioResult& result);

}  // namespace floatarm::server::codec
