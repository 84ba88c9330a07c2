#pragma once
// The API's responses as text (docs/api.md, server/http/openapi.json): one
// function per resource, JSON unless it says CSV. The HTTP layer sends what
// these return; it sees no JSON library.

#include <string>
#include <vector>

#include "floatarm/server/codec/resources.hpp"
#include "floatarm/server/store/rows.hpp"

namespace floatarm::server::codec {

// {"error": <message>, "field": <path> | null}, every error's body.
std::string error_document(const std::string& message, const std::string& field);

std::string submitted_document(const Submitted& submitted);
// {"evaluations", "training_points", "validation_points", "scenarios",
//  "report_scenarios", "max_sweep_points"}
std::string study_cost_document(const StudyCost& cost);
std::string health_document(const Health& health);

// GET /workers: {"backend", "lease_s", "items": [{"id", "host", "pid", "role",
// "threads", "version", "started_at", "heartbeat_at", "stopped_at", "status":
// "running" | "stopped" | "silent" (no heartbeat for a lease: it died or hangs;
// what it held is taken back), "holds": {"jobs", "points", "studies"}}]}.
// `now_ms` is the server's clock, against which "silent" is judged.
std::string workers_document(const std::vector<store::ProcessRow>& processes, const std::string& backend,
                             store::TimeMs lease_ms, store::TimeMs now_ms);

// {"coefficients": [{"name", "symbol", "paper", "lower", "upper", "unit",
// "equation", "meaning"}], "algorithms": [{"name", "nlopt", "kind": "local" |
// "global", "stochastic", "min_dimension", "description"}], "default_algorithm"},
// in the tables' order.
std::string coefficients_document(const CoefficientTables& tables);

// `detail`: with the scenario and the full result (GET /jobs/{id}).
std::string job_document(const store::JobRow& row, bool detail);
std::string jobs_document(const store::PageOf<store::JobRow>& jobs, const store::Page& page);

std::string sweep_document(const SweepDetail& sweep);  // with its spec and aggregates
std::string sweep_document(const store::SweepRow& row);
std::string sweeps_document(const store::PageOf<store::SweepRow>& sweeps, const store::Page& page);
std::string sweep_results_document(const SweepResults& results);
std::string sweep_results_csv(const SweepResults& results);

// `detail`: with the spec, the coefficients (paper, start, bounds, best), the
// best evaluation and the result (GET /studies/{id}).
std::string study_document(const store::StudyRow& row, bool detail);
std::string studies_document(const store::PageOf<store::StudyRow>& studies,
                             const store::Page& page);
std::string study_evaluations_document(const StudyEvaluations& evaluations);

}  // namespace floatarm::server::codec
