// Sweeps and their points: submission, claims, results and cancellation.
// Every statement that moves points between states changes the sweep's
// counters in the same transaction.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "idempotency_keys.hpp"
#include "sqlite_store_impl.hpp"

namespace floatarm::server::store {
namespace {

// The sweep row and its points, queued (a sweep without points is done at
// once), in the caller's transaction; `study_id` 0 for a user's sweep.
std::int64_t insert_sweep_rows(sqlite::Connection& connection, const std::string& spec_json,
                               const std::vector<NewPoint>& points, TimeMs now,
                               std::int64_t study_id = 0, const std::string& grid_key = "") {
  std::int64_t id = 0;
  {
    auto insert = connection.prepare(
        "INSERT INTO sweeps (spec_json, total_points, created_ms, queued, study_id, grid_key) "
        "VALUES (?1, ?2, ?3, ?2, ?4, ?5) RETURNING id");
    insert->bind(1, spec_json)
        .bind(2, static_cast<std::uint64_t>(points.size()))
        .bind(3, now)
        .bind(4, study_id)
        .bind(5, grid_key);
    insert->step();
    id = insert->column_int64(0);
  }
  {
    auto insert = connection.prepare(
        "INSERT INTO sweep_points (sweep_id, point_index, mass_ratio, target_x_m, target_y_m, "
        "target_z_m, schedule_index) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
    for (const NewPoint& point : points) {
      insert->bind(1, id)
          .bind(2, point.index)
          .bind(3, point.mass_ratio)
          .bind(4, point.target_x_m)
          .bind(5, point.target_y_m)
          .bind(6, point.target_z_m)
          .bind(7, point.schedule_index)
          .run();
      insert->reset();
    }
  }
  settle_sweep(connection, id, now);
  return id;
}

}  // namespace

Admission SqliteStore::admit_sweep(const std::string& spec_json,
                                   const std::vector<NewPoint>& points, std::uint64_t queue_limit,
                                   const std::optional<IdempotencyKey>& key) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  const TimeMs now = now_ms();
  Admission admission;
  if (!admissible(*connection, key, points.size(), queue_limit, now, admission)) {
    transaction.commit();  // keeps the purge of expired keys; nothing else was written
    return admission;
  }
  const std::int64_t id = insert_sweep_rows(*connection, spec_json, points, now);
  if (key) record_key(*connection, *key, id, now);
  transaction.commit();
  admission.id = id;
  return admission;
}

std::vector<QueuedSweep> SqliteStore::queued_sweeps() {
  auto connection = impl_->pool.acquire();
  auto query = connection->prepare(
      "SELECT id, queued FROM sweeps WHERE state IN ('queued', 'running') AND queued > 0 "
      "AND cancel_requested = 0 ORDER BY id");
  std::vector<QueuedSweep> sweeps;
  while (query->step()) sweeps.push_back(QueuedSweep{query->column_int64(0), query->column_uint64(1)});
  return sweeps;
}

// Claims and results share their transaction with concurrent writers (group commit).
std::vector<PointRow> SqliteStore::claim_points(std::int64_t sweep_id, const std::string& worker,
                                                std::uint64_t limit) {
  if (limit == 0) return {};
  return impl_->writes.run([&](sqlite::Connection& connection) -> std::vector<PointRow> {
    const TimeMs now = now_ms();
    std::vector<PointRow> claimed;
    {
      // One statement, one index range on (sweep_id, state, point_index).
      auto claim = connection.prepare(
          std::string("UPDATE sweep_points SET state = 'running', attempts = attempts + 1, "
                      "worker = ?2, started_ms = ?3, lease_expires_ms = ?3 + ?5 "
                      "WHERE rowid IN (SELECT rowid FROM sweep_points WHERE sweep_id = ?1 "
                      "AND state = 'queued' ORDER BY point_index LIMIT ?4) RETURNING ") +
          kPointColumns);
      claim->bind(1, sweep_id)
          .bind(2, worker)
          .bind(3, now)
          .bind(4, static_cast<std::int64_t>(std::min<std::uint64_t>(limit, 1u << 20)))
          .bind(5, impl_->lease_ms);
      while (claim->step()) claimed.push_back(read_point(*claim));
    }
    if (claimed.empty()) return claimed;  // nothing written
    // RETURNING gives no order.
    std::sort(claimed.begin(), claimed.end(),
              [](const PointRow& a, const PointRow& b) { return a.index < b.index; });
    CountDelta delta;
    const auto n = static_cast<std::int64_t>(claimed.size());
    delta.add(State::Queued, -n);
    delta.add(State::Running, n);
    apply_counts(connection, sweep_id, delta);
    {
      auto start = connection.prepare(
          "UPDATE sweeps SET state = 'running', started_ms = ?2 WHERE id = ?1 AND state = "
          "'queued'");
      start->bind(1, sweep_id).bind(2, now).run();
    }
    return claimed;
  });
}

std::uint64_t SqliteStore::finish_points(std::int64_t sweep_id, const std::string& worker,
                                   const std::vector<PointOutcome>& outcomes) {
  for (const PointOutcome& outcome : outcomes) {
    if (outcome.state != State::Succeeded && outcome.state != State::Failed) {
      throw std::logic_error("finish_points: an outcome must be succeeded or failed");
    }
  }
  return impl_->writes.run([&](sqlite::Connection& connection) -> std::uint64_t {
    const TimeMs now = now_ms();
    CountDelta delta;
    {
      // Only a point running under this worker's claim changes (the fence):
      // a late, stale or repeated result is dropped.
      auto finish = connection.prepare(
          "UPDATE sweep_points SET state = ?4, finished_ms = ?5, error = ?6, error_field = ?7, "
          "result_json = ?8, wall_time_s = ?9, cached = ?10, lease_expires_ms = 0 "
          "WHERE sweep_id = ?1 AND point_index = ?2 AND state = 'running' AND worker = ?3 "
          "AND attempts = ?11");
      for (const PointOutcome& outcome : outcomes) {
        finish->bind(1, sweep_id)
            .bind(2, outcome.index)
            .bind(3, worker)
            .bind(4, to_string(outcome.state))
            .bind(5, now)
            .bind(6, outcome.error)
            .bind(7, outcome.error_field)
            .bind(8, outcome.result_json)
            .bind(9, outcome.wall_time_s)
            .bind(10, outcome.cached ? 1 : 0)
            .bind(11, outcome.attempt)
            .run();
        if (connection.changes() > 0) {
          delta.add(State::Running, -1);
          delta.add(outcome.state, 1);
        }
        finish->reset();
      }
    }
    const auto changed = static_cast<std::uint64_t>(-delta.running);
    if (changed == 0) return 0;
    apply_counts(connection, sweep_id, delta);
    settle_sweep(connection, sweep_id, now);
    return changed;
  });
}

bool cancel_sweep_points(sqlite::Connection& connection, std::int64_t sweep_id, TimeMs now) {
  CountDelta delta;
  {
    auto cancel = connection.prepare(
        "UPDATE sweep_points SET state = 'cancelled', finished_ms = ?2 "
        "WHERE sweep_id = ?1 AND state = 'queued'");
    cancel->bind(1, sweep_id).bind(2, now).run();
    const std::int64_t cancelled = connection.changes();
    delta.add(State::Queued, -cancelled);
    delta.add(State::Cancelled, cancelled);
  }
  apply_counts(connection, sweep_id, delta);
  {
    auto request = connection.prepare("UPDATE sweeps SET cancel_requested = 1 WHERE id = ?1");
    request->bind(1, sweep_id).run();
  }
  // Ends now unless points are running; their finish_points ends it later.
  return settle_sweep(connection, sweep_id, now);
}

void cancel_sweeps_of_stopped_studies(sqlite::Connection& connection, TimeMs now) {
  std::vector<std::int64_t> sweeps;
  {
    auto query = connection.prepare(
        "SELECT s.id FROM sweeps s JOIN studies t ON t.id = s.study_id "
        "WHERE s.study_id <> 0 AND s.state IN ('queued', 'running') AND s.cancel_requested = 0 "
        "AND (t.state IN ('succeeded', 'failed', 'cancelled') OR t.cancel_requested = 1)");
    while (query->step()) sweeps.push_back(query->column_int64(0));
  }
  for (const std::int64_t id : sweeps) cancel_sweep_points(connection, id, now);
}

CancelResult SqliteStore::cancel_sweep(std::int64_t id) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  CancelResult result = cancel_check(*connection, "sweeps", id);
  if (!result.found || result.conflict) return result;
  if (cancel_sweep_points(*connection, id, now_ms())) result.state = State::Cancelled;
  transaction.commit();
  return result;
}

std::int64_t SqliteStore::study_sweep(std::int64_t study_id, const std::string& grid_key,
                                      const std::string& spec_json,
                                      const std::vector<NewPoint>& points) {
  if (study_id <= 0) throw std::invalid_argument("study_sweep: a study's id is positive");
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);  // immediate: the lookup and insert are one
  {
    auto study = connection->prepare("SELECT 1 FROM studies WHERE id = ?1");
    study->bind(1, study_id);
    if (!study->step()) {
      throw std::invalid_argument("study_sweep: there is no study " + std::to_string(study_id));
    }
  }
  {
    auto existing = connection->prepare(
        "SELECT id FROM sweeps WHERE study_id = ?1 AND grid_key = ?2");
    existing->bind(1, study_id).bind(2, grid_key);
    if (existing->step()) return existing->column_int64(0);
  }
  const TimeMs now = now_ms();
  const std::int64_t id = insert_sweep_rows(*connection, spec_json, points, now, study_id, grid_key);
  // A grid asked for by a study that has stopped meanwhile is cancelled at once.
  cancel_sweeps_of_stopped_studies(*connection, now);
  transaction.commit();
  return id;
}

bool SqliteStore::release_point(std::int64_t sweep_id, std::uint64_t index, const Claim& claim) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  const TimeMs now = now_ms();
  State next = State::Queued;
  {
    auto sweep = connection->prepare("SELECT cancel_requested FROM sweeps WHERE id = ?1");
    sweep->bind(1, sweep_id);
    if (sweep->step() && sweep->column_int(0) != 0) next = State::Cancelled;
  }
  {
    // A stop is not a failure: the attempt is given back (as release_unit does).
    const bool cancelled = next == State::Cancelled;
    auto release = connection->prepare(
        "UPDATE sweep_points SET state = ?4, "
        "attempts = CASE WHEN ?5 THEN attempts ELSE MAX(attempts - 1, 0) END, "
        "worker = CASE WHEN ?5 THEN worker ELSE '' END, "
        "started_ms = CASE WHEN ?5 THEN started_ms ELSE 0 END, finished_ms = ?6, "
        "lease_expires_ms = 0 "
        "WHERE sweep_id = ?1 AND point_index = ?2 AND state = 'running' AND worker = ?3 "
        "AND attempts = ?7");
    release->bind(1, sweep_id)
        .bind(2, index)
        .bind(3, claim.worker)
        .bind(7, claim.attempt)
        .bind(4, to_string(next))
        .bind(5, cancelled ? 1 : 0)
        .bind(6, cancelled ? now : 0)
        .run();
  }
  if (connection->changes() == 0) return false;
  CountDelta delta;
  delta.add(State::Running, -1);
  delta.add(next, 1);
  apply_counts(*connection, sweep_id, delta);
  settle_sweep(*connection, sweep_id, now);
  transaction.commit();
  return true;
}

}  // namespace floatarm::server::store
