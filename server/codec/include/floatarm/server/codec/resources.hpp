#pragma once
// The API's resources as plain structs (docs/api.md): what the service
// returns beside the store's rows, and api_documents.hpp writes.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "floatarm/server/store/rows.hpp"
#include "floatarm/study/aggregates.hpp"
#include "floatarm/study/coefficients.hpp"
#include "floatarm/study/optimizer_spec.hpp"
#include "floatarm/study/sweep_grid.hpp"

namespace floatarm::server::codec {

// A submission accepted (202): where the new resource is.
struct Submitted {
  std::string collection;  // "jobs", "sweeps" or "studies"
  std::int64_t id = 0;
  std::optional<std::uint64_t> total_points;  // a sweep's
  bool replayed = false;  // the 202 of an earlier request under the same Idempotency-Key
  std::string location() const { return "/api/v1/" + collection + "/" + std::to_string(id); }
};

// What a study would cost (POST /api/v1/studies/cost): its evaluations, each
// a run of the training grid, and the reports' grids at the end.
struct StudyCost {
  std::uint64_t evaluations = 0;  // at most: maxeval per run, or the design's size
  std::uint64_t training_points = 0;
  std::uint64_t validation_points = 0;
  std::uint64_t max_sweep_points = 0;  // the server's per-submission budget
};

struct Health {
  std::string version;
  unsigned workers = 0;
  std::uint64_t queued = 0, running = 0, queue_limit = 0;
};

// The heuristic's coefficients a study may fit and the NLopt algorithms it may
// run: the study tables (GET /coefficients), and the algorithm a study runs
// when it names none.
struct CoefficientTables {
  std::span<const study::CoefficientInfo> coefficients;
  std::span<const study::AlgorithmInfo> algorithms;
  study::Algorithm default_algorithm = study::OptimizerSpec{}.algorithm;
};

// One sweep with its aggregates over the points finished so far.
struct SweepDetail {
  store::SweepRow row;
  std::shared_ptr<const study::SweepAggregates> aggregates;
  std::uint64_t points_aggregated = 0;
};

// A page of a sweep's points; the grid gives each point's field-axis values.
struct SweepResults {
  std::shared_ptr<const study::SweepGrid> grid;
  store::PageOf<store::PointRow> points;
  store::Page page;
};

// A study's evaluations after an index.
struct StudyEvaluations {
  store::StudyRow study;
  std::vector<store::EvaluationRow> items;
  std::int64_t next_after = -1;
};

}  // namespace floatarm::server::codec
