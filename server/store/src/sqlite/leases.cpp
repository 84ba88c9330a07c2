// Leases and the processes that hold them (store.hpp, "processes and
// leases"): heartbeats renew the leases of what a process runs, and any
// process takes back what a silent one held once its lease has passed. The
// machine's clock is the database's clock here: every process that shares a
// SQLite file runs on the machine that holds it.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "sqlite_store_impl.hpp"

namespace floatarm::server::store {
namespace {

// The expired points of one sweep; its counters and state follow.
Moved expire_sweep_points(sqlite::Connection& connection, std::int64_t sweep_id,
                          bool cancel_requested, int max_attempts, TimeMs now) {
  Moved moved;
  CountDelta delta;
  const std::string expired =
      " WHERE sweep_id = ?1 AND state = 'running' AND lease_expires_ms < ?2";
  // A sweep whose cancel was requested: its expired points end cancelled
  // whatever their attempts (as a unit's do), so only the others can fail.
  if (!cancel_requested) {
    auto abandon = connection.prepare(
        std::string("UPDATE sweep_points SET state = 'failed', error = ") + kAbandonedErrorSql +
        ", error_field = '', finished_ms = ?2, lease_expires_ms = 0" + expired +
        " AND attempts >= ?3");
    abandon->bind(1, sweep_id).bind(2, now).bind(3, max_attempts).run();
    moved.abandoned = static_cast<std::uint64_t>(connection.changes());
    delta.add(State::Running, -connection.changes());
    delta.add(State::Failed, connection.changes());
  }
  {
    // A cancelled sweep's queued points were cancelled already; its expired
    // running ones join them instead of queueing again.
    const State next = cancel_requested ? State::Cancelled : State::Queued;
    auto requeue = connection.prepare(
        "UPDATE sweep_points SET state = ?3, worker = '', started_ms = 0, finished_ms = ?4, "
        "lease_expires_ms = 0" + expired);
    requeue->bind(1, sweep_id)
        .bind(2, now)
        .bind(3, to_string(next))
        .bind(4, cancel_requested ? now : 0)
        .run();
    if (!cancel_requested) moved.requeued = static_cast<std::uint64_t>(connection.changes());
    delta.add(State::Running, -connection.changes());
    delta.add(next, connection.changes());
  }
  apply_counts(connection, sweep_id, delta);
  settle_sweep(connection, sweep_id, now);
  return moved;
}

// "host/pid/start#k" -> "host/pid/start".
std::string process_of(const std::string& worker) { return worker.substr(0, worker.rfind('#')); }

}  // namespace

void SqliteStore::register_process(const ProcessInfo& process) {
  impl_->writes.run([&](sqlite::Connection& connection) {
    auto upsert = connection.prepare(
        "INSERT INTO processes (id, host, pid, started_ms, role, threads, version, heartbeat_ms) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8) ON CONFLICT (id) DO UPDATE SET "
        "threads = excluded.threads, heartbeat_ms = excluded.heartbeat_ms, stopped_ms = 0");
    upsert->bind(1, process.id)
        .bind(2, process.host)
        .bind(3, process.pid)
        .bind(4, process.started_ms)
        .bind(5, process.role)
        .bind(6, static_cast<std::int64_t>(process.threads))
        .bind(7, process.version)
        .bind(8, now_ms())
        .run();
    return 0;
  });
}

void SqliteStore::unregister_process(const std::string& process_id) {
  impl_->writes.run([&](sqlite::Connection& connection) {
    auto stop = connection.prepare("UPDATE processes SET stopped_ms = ?2 WHERE id = ?1");
    stop->bind(1, process_id).bind(2, now_ms()).run();
    return 0;
  });
}

std::vector<LeaseStatus> SqliteStore::renew_leases(const std::string& process_id,
                                                   const std::vector<HeldUnit>& held) {
  return impl_->writes.run([&](sqlite::Connection& connection) {
    const TimeMs now = now_ms();
    const TimeMs until = now + impl_->lease_ms;
    {
      auto heartbeat = connection.prepare("UPDATE processes SET heartbeat_ms = ?2 WHERE id = ?1");
      heartbeat->bind(1, process_id).bind(2, now).run();
    }
    std::vector<LeaseStatus> statuses;
    statuses.reserve(held.size());
    for (const HeldUnit& unit : held) {
      LeaseStatus status;
      if (unit.kind == UnitKind::Point) {
        auto renew = connection.prepare(
            "UPDATE sweep_points SET lease_expires_ms = ?5 WHERE sweep_id = ?1 AND "
            "point_index = ?2 AND state = 'running' AND worker = ?3 AND attempts = ?4");
        renew->bind(1, unit.id)
            .bind(2, unit.index)
            .bind(3, unit.claim.worker)
            .bind(4, unit.claim.attempt)
            .bind(5, until)
            .run();
        status.held = connection.changes() > 0;
        auto cancel = connection.prepare("SELECT cancel_requested FROM sweeps WHERE id = ?1");
        cancel->bind(1, unit.id);
        status.cancel_requested = cancel->step() && cancel->column_int(0) != 0;
      } else {
        const UnitTable& table = unit.kind == UnitKind::Job ? kJobsTable : kStudiesTable;
        status.held = renew_unit(connection, table, unit.id, unit.claim, until);
        status.cancel_requested = cancel_requested(connection, table, unit.id);
      }
      statuses.push_back(status);
    }
    return statuses;
  });
}

RecoveryReport SqliteStore::expire_leases(int max_attempts) {
  auto connection = impl_->pool.acquire();
  const TimeMs now = now_ms();
  // Read first without the write lock: most calls find nothing expired.
  std::vector<std::int64_t> sweeps;
  {
    auto query = connection->prepare(
        "SELECT s.id FROM sweeps s WHERE s.state = 'running' AND "
        "s.running > 0 AND EXISTS (SELECT 1 FROM sweep_points p WHERE p.sweep_id = s.id AND "
        "p.state = 'running' AND p.lease_expires_ms < ?1)");
    query->bind(1, now);
    while (query->step()) sweeps.push_back(query->column_int64(0));
  }
  bool units_expired = false;
  for (const char* table : {"jobs", "studies"}) {
    auto query = connection->prepare(std::string("SELECT 1 FROM ") + table +
                                     " WHERE state = 'running' AND lease_expires_ms < ?1 LIMIT 1");
    query->bind(1, now);
    units_expired = units_expired || query->step();
  }
  RecoveryReport report;
  if (sweeps.empty() && !units_expired) return report;

  sqlite::Transaction transaction(*connection);
  const Moved jobs = expire_units(*connection, kJobsTable, max_attempts, now);
  report.jobs_requeued = jobs.requeued;
  report.jobs_abandoned = jobs.abandoned;
  const Moved studies = expire_units(*connection, kStudiesTable, max_attempts, now);
  report.studies_requeued = studies.requeued;
  report.studies_abandoned = studies.abandoned;
  // A study failed just now takes its grids with it, before their points
  // are looked at: an expired point of such a grid ends cancelled, not queued.
  if (studies.abandoned > 0) cancel_sweeps_of_stopped_studies(*connection, now);
  for (const std::int64_t sweep_id : sweeps) {
    bool cancel_requested = false;
    {
      auto flag = connection->prepare("SELECT cancel_requested FROM sweeps WHERE id = ?1");
      flag->bind(1, sweep_id);
      cancel_requested = flag->step() && flag->column_int(0) != 0;
    }
    const Moved points =
        expire_sweep_points(*connection, sweep_id, cancel_requested, max_attempts, now);
    report.points_requeued += points.requeued;
    report.points_abandoned += points.abandoned;
  }
  transaction.commit();
  return report;
}

std::vector<ProcessRow> SqliteStore::processes(bool include_stopped) {
  auto connection = impl_->pool.acquire();
  sqlite::Transaction snapshot(*connection, sqlite::Transaction::Mode::Deferred);
  std::vector<ProcessRow> rows;
  std::map<std::string, std::size_t> by_id;
  {
    auto query = connection->prepare(
        std::string("SELECT id, host, pid, started_ms, role, threads, version, heartbeat_ms, "
                    "stopped_ms FROM processes") +
        (include_stopped ? "" : " WHERE stopped_ms = 0") + " ORDER BY started_ms DESC LIMIT 1000");
    while (query->step()) {
      ProcessRow row;
      row.id = query->column_text(0);
      row.host = query->column_text(1);
      row.pid = query->column_int64(2);
      row.started_ms = query->column_int64(3);
      row.role = query->column_text(4);
      row.threads = static_cast<unsigned>(query->column_int64(5));
      row.version = query->column_text(6);
      row.heartbeat_ms = query->column_int64(7);
      row.stopped_ms = query->column_int64(8);
      by_id.emplace(row.id, rows.size());
      rows.push_back(std::move(row));
    }
  }
  // What each holds: the running rows (few), counted by their worker.
  const std::pair<const char*, std::uint64_t ProcessRow::*> held[] = {
      {"SELECT worker, COUNT(*) FROM jobs WHERE state = 'running' GROUP BY worker",
       &ProcessRow::jobs_held},
      {"SELECT worker, COUNT(*) FROM studies WHERE state = 'running' GROUP BY worker",
       &ProcessRow::studies_held},
      {"SELECT worker, COUNT(*) FROM sweep_points WHERE sweep_id IN (SELECT id FROM sweeps "
       "WHERE state = 'running') AND state = 'running' GROUP BY worker",
       &ProcessRow::points_held},
  };
  for (const auto& [sql, member] : held) {
    auto query = connection->prepare(sql);
    while (query->step()) {
      const auto found = by_id.find(process_of(query->column_text(0)));
      if (found != by_id.end()) rows[found->second].*member += query->column_uint64(1);
    }
  }
  snapshot.commit();
  return rows;
}

}  // namespace floatarm::server::store
