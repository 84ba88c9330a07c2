#include "floatarm/server/service/service.hpp"

#include <thread>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json_scenario.hpp"
#include "floatarm/server/codec/json_study.hpp"
#include "floatarm/server/codec/json_sweep.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/server/service/job_trajectory.hpp"
#include "floatarm/server/service/point_summary.hpp"
#include "floatarm/server/service/service_error.hpp"
#include "floatarm/server/service/views.hpp"
#include "floatarm/study/sweep_runner.hpp"
#include "request_body.hpp"

namespace floatarm::server::service {
namespace {

using codec::Json;

void check_points(std::uint64_t points, std::uint64_t limit, const std::string& field) {
  if (points > limit) {
    throw ServiceError(ErrorKind::TooLarge,
                       field + ": " + std::to_string(points) +
                           " points exceed the server's limit of " + std::to_string(limit) +
                           " points per sweep",
                       field);
  }
}

Submitted submitted(const std::string& kind, std::int64_t id, Json extra = Json::object()) {
  Submitted s;
  s.id = id;
  s.location = "/api/v1/" + kind + "/" + std::to_string(id);
  s.body = {{"id", id}, {"state", "queued"}, {"url", s.location}};
  for (auto& [key, value] : extra.items()) s.body[key] = value;
  return s;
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

unsigned resolve_workers(unsigned workers) { return study::resolve_threads(workers); }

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

store::RecoveryReport Service::start() {
  const store::RecoveryReport report = store_.recover(limits_.max_attempts);
  pool_.start(limits_.workers);
  return report;
}

void Service::stop() { pool_.stop(); }

void Service::check_queue_room(std::uint64_t units) {
  const std::uint64_t queued = store_.queued_units();
  if (queued + units > limits_.queue_limit) queue_full(queued, units, limits_.queue_limit);
}

Submitted Service::submit_job(std::string_view body) {
  const core::ScenarioSpec spec =
      decode_body(body, [](const Json& j) { return codec::scenario_from_json(j); });
  // The queue limit is checked in the transaction that inserts the job.
  const store::Admission admission =
      store_.admit_job(codec::scenario_to_json(spec).dump(), limits_.queue_limit);
  if (!admission.id) queue_full(admission.queued, 1, limits_.queue_limit);
  pool_.notify();
  return submitted("jobs", *admission.id);
}

Submitted Service::submit_sweep(std::string_view body) {
  const study::SweepSpec spec = decode_body(
      body, [](const Json& j) { return codec::sweep_document_from_json(j).sweep; });
  const study::SweepGrid grid(spec);
  check_points(grid.size(), limits_.max_sweep_points, "axes");
  check_queue_room(grid.size());
  std::vector<store::NewPoint> points;
  points.reserve(grid.size());
  for (std::uint64_t i = 0; i < grid.size(); ++i) points.push_back(new_point(grid.point(i)));
  const std::int64_t id = store_.insert_sweep(codec::sweep_to_json(spec).dump(), points);
  pool_.notify();
  return submitted("sweeps", id, {{"total_points", grid.size()}});
}

Submitted Service::submit_study(std::string_view body) {
  const study::StudySpec spec = decode_body(
      body, [](const Json& j) { return codec::study_document_from_json(j).study; });
  check_points(study::SweepGrid(spec.training).size(), limits_.max_sweep_points, "training.axes");
  if (spec.validation) {
    check_points(study::SweepGrid(*spec.validation).size(), limits_.max_sweep_points,
                 "validation.axes");
  }
  check_queue_room(1);
  const auto maxeval =
      static_cast<std::uint64_t>(std::max(0, spec.optimizer.stopping.max_evaluations));
  const std::int64_t id = store_.insert_study(codec::study_to_json(spec).dump(), maxeval);
  pool_.notify();
  return submitted("studies", id);
}

Json Service::health() {
  return {{"status", "ok"},
          {"version", FLOATARM_VERSION},
          {"workers", pool_.workers()},
          {"queue",
           {{"queued", store_.queued_units()},
            {"running", store_.running_units()},
            {"limit", limits_.queue_limit}}}};
}

// ------------------------------------------------------------------ jobs
Json Service::job(std::int64_t id) { return job_json(found(store_.job(id), "job", id), true); }

Json Service::jobs(std::optional<store::State> state, store::Page page) {
  return page_json(store_.jobs(state, page), page,
                   [](const store::JobRow& r) { return job_json(r, false); });
}

Json Service::job_trajectory(std::int64_t id) {
  const store::JobRow row = found(store_.job(id), "job", id);
  if (row.state != store::State::Succeeded) {
    throw ServiceError(ErrorKind::Conflict,
                       "job " + std::to_string(id) + " is " +
                           std::string(store::to_string(row.state)) +
                           ": a trajectory exists once it succeeded",
                       "state");
  }
  const std::optional<std::string> text = store_.job_trajectory(id);
  if (!text)
    throw ServiceError(ErrorKind::NotFound, "job " + std::to_string(id) + " has no trajectory",
                       "id");
  return Json::parse(*text);
}

std::string Service::job_trajectory_csv(std::int64_t id) {
  return trajectory_csv(job_trajectory(id));
}

Json Service::cancel_job(std::int64_t id) {
  check_cancel(store_.cancel_job(id), "job", id);
  return job(id);
}

// ------------------------------------------------------------------ sweeps
Json Service::sweep(std::int64_t id) {
  const store::SweepRow row = found(store_.sweep(id), "sweep", id);
  Json out = sweep_json(row);
  out["spec"] = Json::parse(row.spec_json);
  out["aggregates"] = aggregates_.get(store_, grids_, row);
  return out;
}

Json Service::sweeps(std::optional<store::State> state, store::Page page) {
  return page_json(store_.sweeps(state, page), page,
                   [](const store::SweepRow& r) { return sweep_json(r); });
}

Json Service::sweep_results(std::int64_t id, const store::PointFilter& filter, store::Page page) {
  const store::SweepRow sweep = found(store_.sweep(id), "sweep", id);
  const auto grid = grids_.get(id, sweep.spec_json);
  const std::vector<study::FieldAxis>& fields = grid->spec().axes.fields;
  return page_json(store_.points(id, filter, page), page, [&](const store::PointRow& r) {
    Json point = point_json(r);
    // The values of the field axes (docs/sweep-format.md), from the grid.
    Json values = Json::object();
    const study::SweepPoint p = grid->point(r.index);
    for (std::size_t i = 0; i < fields.size() && i < p.field_values.size(); ++i)
      values[fields[i].path] = p.field_values[i];
    point["fields"] = std::move(values);
    return point;
  });
}

std::string Service::sweep_results_csv(std::int64_t id, const store::PointFilter& filter,
                                       store::Page page) {
  found(store_.sweep(id), "sweep", id);
  return points_csv(store_.points(id, filter, page).items);
}

Json Service::cancel_sweep(std::int64_t id) {
  check_cancel(store_.cancel_sweep(id), "sweep", id);
  return sweep_json(found(store_.sweep(id), "sweep", id));
}

// ------------------------------------------------------------------ studies
Json Service::study(std::int64_t id) {
  return study_json(found(store_.study(id), "study", id), true);
}

Json Service::studies(std::optional<store::State> state, store::Page page) {
  return page_json(store_.studies(state, page), page,
                   [](const store::StudyRow& r) { return study_json(r, false); });
}

Json Service::study_evaluations(std::int64_t id, std::int64_t after, std::uint64_t limit) {
  const store::StudyRow row = found(store_.study(id), "study", id);
  const Json names = study_json(row, true)["coefficients"]["names"];
  Json items = Json::array();
  std::int64_t next_after = after;
  for (const store::EvaluationRow& e : store_.evaluations_after(id, after, limit)) {
    items.push_back(evaluation_json(e, names));
    next_after = static_cast<std::int64_t>(e.index);
  }
  return {{"items", std::move(items)},
          {"next_after", next_after},
          {"evaluations", row.evaluations},
          {"state", std::string(store::to_string(row.state))}};
}

Json Service::cancel_study(std::int64_t id) {
  check_cancel(store_.cancel_study(id), "study", id);
  pool_.cancel_study(id);
  return study_json(found(store_.study(id), "study", id), false);
}

}  // namespace floatarm::server::service
