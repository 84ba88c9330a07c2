// Start-up recovery: rows a stopped process left `running` are queued again
// or, after too many attempts, failed, in one transaction.
#include <string>
#include <vector>

#include "sqlite_store_impl.hpp"

namespace floatarm::server::store {
namespace {

// The points of one sweep; its counters and state follow.
Moved recover_sweep(sqlite::Connection& connection, std::int64_t sweep_id, bool cancel_requested,
                    int max_attempts, TimeMs now) {
  Moved moved;
  CountDelta delta;
  {
    auto abandon = connection.prepare(
        std::string("UPDATE sweep_points SET state = 'failed', error = ") + kAbandonedErrorSql +
        ", error_field = '', finished_ms = ?2 "
        "WHERE sweep_id = ?1 AND state = 'running' AND attempts >= ?3");
    abandon->bind(1, sweep_id).bind(2, now).bind(3, max_attempts).run();
    moved.abandoned = static_cast<std::uint64_t>(connection.changes());
    delta.add(State::Running, -connection.changes());
    delta.add(State::Failed, connection.changes());
  }
  {
    // A cancelled sweep's queued points were cancelled already; its running
    // ones join them instead of queueing again.
    const State next = cancel_requested ? State::Cancelled : State::Queued;
    auto requeue = connection.prepare(
        "UPDATE sweep_points SET state = ?2, worker = '', started_ms = 0, finished_ms = ?3 "
        "WHERE sweep_id = ?1 AND state = 'running'");
    requeue->bind(1, sweep_id).bind(2, to_string(next)).bind(3, cancel_requested ? now : 0).run();
    if (!cancel_requested) moved.requeued = static_cast<std::uint64_t>(connection.changes());
    delta.add(State::Running, -connection.changes());
    delta.add(next, connection.changes());
  }
  apply_counts(connection, sweep_id, delta);
  settle_sweep(connection, sweep_id, now);
  return moved;
}

}  // namespace

RecoveryReport SqliteStore::recover(int max_attempts) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction transaction(*connection);
  const TimeMs now = now_ms();
  RecoveryReport report;

  const Moved jobs = recover_units(*connection, kJobsTable, max_attempts, now);
  report.jobs_requeued = jobs.requeued;
  report.jobs_abandoned = jobs.abandoned;

  const Moved studies = recover_units(*connection, kStudiesTable, max_attempts, now);
  report.studies_requeued = studies.requeued;
  report.studies_abandoned = studies.abandoned;

  // Sweeps with running points are the running ones (a few rows).
  std::vector<std::pair<std::int64_t, bool>> sweeps;
  {
    auto query = connection->prepare(
        "SELECT id, cancel_requested FROM sweeps WHERE state = 'running' AND running > 0");
    while (query->step()) sweeps.emplace_back(query->column_int64(0), query->column_int(1) != 0);
  }
  for (const auto& [sweep_id, cancel_requested] : sweeps) {
    const Moved points = recover_sweep(*connection, sweep_id, cancel_requested, max_attempts, now);
    report.points_requeued += points.requeued;
    report.points_abandoned += points.abandoned;
  }
  transaction.commit();
  return report;
}

}  // namespace floatarm::server::store
