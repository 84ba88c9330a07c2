#include "floatarm/server/service/service.hpp"

#include <thread>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/scenario_documents.hpp"
#include "floatarm/server/codec/study_documents.hpp"
#include "floatarm/server/codec/sweep_documents.hpp"
#include "floatarm/server/service/process_identity.hpp"
#include "floatarm/server/service/service_error.hpp"
#include "floatarm/study/sweep_runner.hpp"
#include "floatarm/study/sweep_spec.hpp"
#include "idempotency.hpp"
#include "request_body.hpp"
#include "time_budget.hpp"

namespace floatarm::server::service {
namespace {

void check_points(std::uint64_t points, std::uint64_t limit, const std::string& field) {
  if (points > limit) {
    throw ServiceError(ErrorKind::TooLarge,
                       field + ": " + std::to_string(points) +
                           " points exceed the server's limit of " + std::to_string(limit) +
                           " points per sweep",
                       field);
  }
}

codec::Submitted submitted(const std::string& collection, std::int64_t id,
                           std::optional<std::uint64_t> total_points = std::nullopt) {
  return codec::Submitted{collection, id, total_points};
}

// The grid of a decoded sweep. A field value its field cannot take (1.5 for an
// integer field) is found only when the axis is expanded: the user's error
// (422, naming the value), not the server's. `prefix` places the sweep in its
// document ("training" in a study). Call it after check_points: it expands
// every axis.
study::SweepGrid grid_of(const study::SweepSpec& spec, const std::string& prefix = "") {
  try {
    return study::SweepGrid(spec);
  } catch (const core::SpecError& e) {
    const core::SpecError placed = prefix.empty() ? e : e.prefixed(prefix);
    throw ServiceError(ErrorKind::Invalid, placed.what(), placed.field());
  }
}

[[noreturn]] void not_found(const std::string& kind, std::int64_t id) {
  throw ServiceError(ErrorKind::NotFound, "no " + kind + " with id " + std::to_string(id), "id");
}

// By value: the row comes out of a temporary optional.
template <class Row>
Row found(std::optional<Row> row, const std::string& kind, std::int64_t id) {
  if (!row) not_found(kind, id);
  return std::move(*row);
}

void check_cancel(const store::CancelResult& result, const std::string& kind, std::int64_t id) {
  if (!result.found) not_found(kind, id);
  if (result.conflict) {
    throw ServiceError(ErrorKind::Conflict,
                       kind + " " + std::to_string(id) + " already ended (" +
                           std::string(store::to_string(result.state)) + "): nothing to cancel",
                       "state");
  }
}

unsigned resolve_workers(std::optional<unsigned> workers) {
  return workers ? *workers : study::resolve_threads(0);
}

[[noreturn]] void queue_full(std::uint64_t queued, std::uint64_t units, std::uint64_t limit) {
  throw ServiceError(ErrorKind::QueueFull,
                     "the queue holds " + std::to_string(queued) + " units; " +
                         std::to_string(units) + " more would pass its limit of " +
                         std::to_string(limit) + ": retry when it has drained");
}

}  // namespace

Service::Service(store::Store& store, ServiceLimits limits)
    : store_(store), limits_(limits), pool_(store_, limits_, grids_) {
  limits_.workers = resolve_workers(limits_.workers);
}

Service::~Service() { stop(); }

store::RecoveryReport Service::start(const std::string& role) {
  // What dead processes held past their leases comes back now; what a live
  // one holds (another process on this store) stays its own.
  const store::RecoveryReport report = store_.expire_leases(limits_.max_attempts);
  process_ = this_process(role, *limits_.workers);
  pool_.start(*limits_.workers, process_);
  return report;
}

void Service::stop() { pool_.stop(); }

void Service::release_idle_memory() { store_.release_idle_memory(); }

codec::Submitted Service::admitted(const store::Admission& admission,
                                   const std::optional<store::IdempotencyKey>& key,
                                   const std::string& collection, std::uint64_t units,
                                   std::optional<std::uint64_t> total_points) {
  // A concurrent request under the same key inserted first.
  if (admission.key_used) return replay(store_, *admission.key_used, *key);
  if (!admission.id) queue_full(admission.queued, units, limits_.queue_limit);
  pool_.notify();
  return submitted(collection, *admission.id, total_points);
}

// Each submission: the key's earlier use is replayed before the body is decoded;
// the queue limit and the key are checked in the transaction that inserts.
codec::Submitted Service::submit_job(std::string_view body, Key idempotency_key) {
  const auto key = request_key(idempotency_key, "jobs", body, limits_.idempotency_key_ttl_ms);
  if (auto earlier = earlier_submission(store_, key)) return *earlier;
  const core::ScenarioSpec spec = decode_body(body, codec::decode_scenario);
  check_time_budget(spec, limits_.max_simulated_time_s);
  return admitted(store_.admit_job(codec::encode_scenario(spec), limits_.queue_limit, key), key,
                  "jobs", 1);
}

codec::Submitted Service::submit_sweep(std::string_view body, Key idempotency_key) {
  const auto key = request_key(idempotency_key, "sweeps", body, limits_.idempotency_key_ttl_ms);
  if (auto earlier = earlier_submission(store_, key)) return *earlier;
  const study::SweepSpec spec = decode_body(body, [&](std::string_view text) {
    return codec::decode_sweep_submission(text, limits_.max_sweep_points);
  });
  // Counted before the grid expands its axes (decoding validated the spec).
  check_points(study::point_count(spec), limits_.max_sweep_points, "axes");
  const study::SweepGrid grid = grid_of(spec);
  check_time_budget(grid, limits_.max_simulated_time_s);
  std::vector<store::NewPoint> points;
  points.reserve(grid.size());
  for (std::uint64_t i = 0; i < grid.size(); ++i) points.push_back(codec::new_point(grid.point(i)));
  return admitted(store_.admit_sweep(codec::encode_sweep(spec), points, limits_.queue_limit, key),
                  key, "sweeps", grid.size(), grid.size());
}

codec::Submitted Service::submit_study(std::string_view body, Key idempotency_key) {
  const auto key = request_key(idempotency_key, "studies", body, limits_.idempotency_key_ttl_ms);
  if (auto earlier = earlier_submission(store_, key)) return *earlier;
  const study::StudySpec spec = checked_study(body);
  const std::uint64_t maxeval = study::max_evaluations(spec);
  return admitted(store_.admit_study(codec::encode_study(spec), maxeval, limits_.queue_limit, key),
                  key, "studies", 1);
}

codec::StudyCost Service::study_cost(std::string_view body) const {
  const study::StudySpec spec = checked_study(body);
  codec::StudyCost cost;
  cost.evaluations = study::max_evaluations(spec);
  cost.training_points = study::point_count(spec.training);
  cost.validation_points = spec.validation ? study::point_count(*spec.validation) : 0;
  cost.max_sweep_points = limits_.max_sweep_points;
  return cost;
}

study::StudySpec Service::checked_study(std::string_view body) const {
  const study::StudySpec spec = decode_body(body, [&](std::string_view text) {
    return codec::decode_study_submission(text, limits_.max_sweep_points);
  });
  check_points(study::point_count(spec.training), limits_.max_sweep_points, "training.axes");
  check_time_budget(grid_of(spec.training, "training"), limits_.max_simulated_time_s, "training");
  if (spec.validation) {
    check_points(study::point_count(*spec.validation), limits_.max_sweep_points,
                 "validation.axes");
    check_time_budget(grid_of(*spec.validation, "validation"), limits_.max_simulated_time_s,
                      "validation");
  }
  return spec;
}

codec::Health Service::health() {
  return codec::Health{FLOATARM_VERSION, pool_.workers(), store_.queued_units(),
                       store_.running_units(), limits_.queue_limit};
}

// ------------------------------------------------------------------ jobs
store::JobRow Service::job(std::int64_t id) { return found(store_.job(id), "job", id); }

store::PageOf<store::JobRow> Service::jobs(std::optional<store::State> state, store::Page page) {
  return store_.jobs(state, page);
}

std::string Service::job_trajectory(std::int64_t id) {
  const store::JobRow row = found(store_.job(id), "job", id);
  if (row.state != store::State::Succeeded) {
    throw ServiceError(ErrorKind::Conflict,
                       "job " + std::to_string(id) + " is " +
                           std::string(store::to_string(row.state)) +
                           ": a trajectory exists once it succeeded",
                       "state");
  }
  std::optional<std::string> text = store_.job_trajectory(id);
  if (!text) {
    throw ServiceError(ErrorKind::NotFound, "job " + std::to_string(id) + " has no trajectory",
                       "id");
  }
  return std::move(*text);
}

store::JobRow Service::cancel_job(std::int64_t id) {
  check_cancel(store_.cancel_job(id), "job", id);
  pool_.cancel_job(id);  // a running job's scenario stops within milliseconds
  return job(id);
}

// ------------------------------------------------------------------ sweeps
codec::SweepDetail Service::sweep(std::int64_t id) {
  codec::SweepDetail detail;
  detail.row = found(store_.sweep(id), "sweep", id);
  const AggregatesCache::Aggregated aggregated = aggregates_.get(store_, grids_, detail.row);
  detail.aggregates = aggregated.aggregates;
  detail.points_aggregated = aggregated.points;
  return detail;
}

store::PageOf<store::SweepRow> Service::sweeps(std::optional<store::State> state,
                                               store::Page page,
                                               std::optional<std::int64_t> study) {
  if (study && *study < 1) {
    throw ServiceError(ErrorKind::Invalid, "study: must be a study's id (>= 1)", "study");
  }
  return store_.sweeps(state, page, study.value_or(0));
}

codec::SweepResults Service::sweep_results(std::int64_t id, const store::PointFilter& filter,
                                           store::Page page) {
  const store::SweepRow sweep = found(store_.sweep(id), "sweep", id);
  codec::SweepResults results;
  results.grid = grids_.get(id, sweep.spec_json);
  results.points = store_.points(id, filter, page);
  results.page = page;
  return results;
}

store::SweepRow Service::cancel_sweep(std::int64_t id) {
  check_cancel(store_.cancel_sweep(id), "sweep", id);
  pool_.cancel_sweep(id);  // its running points stop within milliseconds
  return found(store_.sweep(id), "sweep", id);
}

// ------------------------------------------------------------------ studies
store::StudyRow Service::study(std::int64_t id) { return found(store_.study(id), "study", id); }

std::vector<store::ProcessRow> Service::processes(bool include_stopped) {
  return store_.processes(include_stopped);
}

store::PageOf<store::StudyRow> Service::studies(std::optional<store::State> state,
                                                store::Page page) {
  return store_.studies(state, page);
}

codec::StudyEvaluations Service::study_evaluations(std::int64_t id, std::int64_t after,
                                                   std::uint64_t limit) {
  codec::StudyEvaluations out;
  out.study = found(store_.study(id), "study", id);
  out.items = store_.evaluations_after(id, after, limit);
  out.next_after = out.items.empty() ? after : static_cast<std::int64_t>(out.items.back().index);
  return out;
}

store::StudyRow Service::cancel_study(std::int64_t id) {
  check_cancel(store_.cancel_study(id), "study", id);
  pool_.cancel_study(id);
  return found(store_.study(id), "study", id);
}

}  // namespace floatarm::server::service
