// Leases: renewed by the holder's heartbeat, expired by any process. Both
// use the database's clock; both are fenced on the claim (worker and
// attempt), so a renewal after the unit was taken back renews nothing.
#include <string>

#include "store_impl.hpp"

namespace floatarm::server::store {
namespace {

constexpr int kJobKind = 0, kPointKind = 1, kStudyKind = 2;

int kind_code(UnitKind kind) {
  switch (kind) {
    case UnitKind::Job: return kJobKind;
    case UnitKind::Point: return kPointKind;
    case UnitKind::Study: return kStudyKind;
  }
  return kJobKind;
}

// A unit table's renewal as a CTE over "held" (see renew_leases).
std::string renew_units_cte(const char* cte, const char* table, int kind) {
  return std::string(cte) + " AS (UPDATE " + table +
         " SET lease_expires_ms = clock.ms + $7::bigint FROM held, clock WHERE h_kind = " +
         std::to_string(kind) +
         " AND id = h_id AND state = 'running' AND worker = h_worker AND attempts = h_attempt "
         "RETURNING h_order, cancel_requested)";
}

}  // namespace

std::vector<LeaseStatus> PostgresStore::renew_leases(const std::string& process_id,
                                                     const std::vector<HeldUnit>& held) {
  pg::ArrayLiteral kinds, ids, indices, workers, attempts;
  for (const HeldUnit& unit : held) {
    kinds.add(kind_code(unit.kind));
    ids.add(unit.id);
    indices.add(unit.index);
    workers.add(unit.claim.worker);
    attempts.add(unit.claim.attempt);
  }
  const pg::Params params = pg::Params()
                                .add(process_id)
                                .add_array(kinds.finish())
                                .add_array(ids.finish())
                                .add_array(indices.finish())
                                .add_array(workers.finish())
                                .add_array(attempts.finish())
                                .add(std::int64_t{impl_->options.lease_ms});
  return impl_->run([&](pg::Connection& connection) {
    // The heartbeat and every held unit in one statement (one transaction):
    // one answer per held unit, in order. A point's cancel is its sweep's.
    const pg::Result renewed = connection.exec(
        std::string("WITH ") + kClockCte +
            ", beat AS (UPDATE processes SET heartbeat_ms = clock.ms FROM clock WHERE id = $1), "
            "held AS (SELECT * FROM unnest($2::int[], $3::bigint[], $4::bigint[], $5::text[], "
            "$6::int[]) WITH ORDINALITY AS h(h_kind, h_id, h_index, h_worker, h_attempt, "
            "h_order)), " +
            renew_units_cte("jobs_renewed", "jobs", kJobKind) + ", " +
            renew_units_cte("studies_renewed", "studies", kStudyKind) +
            ", points_renewed AS (UPDATE sweep_points p SET lease_expires_ms = clock.ms + "
            "$7::bigint FROM held, clock, sweeps s WHERE h_kind = " +
            std::to_string(kPointKind) +
            " AND p.sweep_id = h_id AND p.point_index = h_index AND p.state = 'running' "
            "AND p.worker = h_worker AND p.attempts = h_attempt AND s.id = p.sweep_id "
            "RETURNING h_order, s.cancel_requested), "
            "renewed AS (SELECT * FROM jobs_renewed UNION ALL SELECT * FROM studies_renewed "
            "UNION ALL SELECT * FROM points_renewed) "
            "SELECT renewed.h_order IS NOT NULL, COALESCE(renewed.cancel_requested, false) "
            "FROM held LEFT JOIN renewed ON renewed.h_order = held.h_order ORDER BY held.h_order",
        params);
    std::vector<LeaseStatus> statuses;
    statuses.reserve(static_cast<std::size_t>(renewed.rows()));
    for (int i = 0; i < renewed.rows(); ++i) {
      statuses.push_back(LeaseStatus{renewed.boolean(i, 0), renewed.boolean(i, 1)});
    }
    return statuses;
  });
}

RecoveryReport PostgresStore::expire_leases(int max_attempts) {
  RecoveryReport report;
  const pg::Moved jobs = impl_->run([&](pg::Connection& connection) {
    return pg::expire_units(connection, pg::kJobsTable, max_attempts);
  });
  report.jobs_requeued = jobs.requeued;
  report.jobs_abandoned = jobs.abandoned;
  const pg::Moved studies = impl_->run([&](pg::Connection& connection) {
    pg::Transaction transaction(connection);
    pg::Moved moved = pg::expire_units(connection, pg::kStudiesTable, max_attempts);
    // A study that ended here takes its evaluation grids with it, atomically.
    cancel_sweeps_of_studies(connection, moved.ended);
    transaction.commit();
    return moved;
  });
  report.studies_requeued = studies.requeued;
  report.studies_abandoned = studies.abandoned;

  // Points: the sweeps with an expired point are locked first (the order of
  // sweeps.cpp), then their expired points FOR UPDATE SKIP LOCKED and
  // rechecked on the locked version, then each sweep's counters and end.
  const pg::Result points = impl_->run([&](pg::Connection& connection) {
    return connection.exec(
        std::string("WITH ") + kClockCte +
            ", locked AS MATERIALIZED (SELECT s.id AS locked_id, s.cancel_requested AS cancelling "
            "FROM sweeps s, clock WHERE s.state = 'running' AND s.running > 0 AND EXISTS "
            "(SELECT 1 FROM sweep_points p WHERE p.sweep_id = s.id AND p.state = 'running' "
            "AND p.lease_expires_ms < clock.ms) ORDER BY s.id FOR NO KEY UPDATE OF s), "
            "expired AS MATERIALIZED (SELECT p.sweep_id AS e_sweep, p.point_index AS e_index "
            "FROM locked, sweep_points p, clock WHERE p.sweep_id = locked.locked_id "
            "AND p.state = 'running' AND p.lease_expires_ms < clock.ms "
            "FOR UPDATE OF p SKIP LOCKED), "
            "moved AS (UPDATE sweep_points SET "
            "state = CASE WHEN cancelling THEN 'cancelled' "
            "WHEN attempts >= $1::int THEN 'failed' ELSE 'queued' END, "
            "error = CASE WHEN NOT cancelling AND attempts >= $1::int THEN " +
            pg::kLeaseExpiredErrorSql + " ELSE error END, "
            "error_field = CASE WHEN NOT cancelling AND attempts >= $1::int THEN '' "
            "ELSE error_field END, "
            "worker = CASE WHEN cancelling OR attempts >= $1::int THEN worker ELSE '' END, "
            "started_ms = CASE WHEN cancelling OR attempts >= $1::int THEN started_ms ELSE 0 END, "
            "finished_ms = CASE WHEN cancelling OR attempts >= $1::int THEN clock.ms ELSE 0 END, "
            "lease_expires_ms = 0 FROM expired, locked, clock "
            "WHERE sweep_id = e_sweep AND point_index = e_index AND locked_id = e_sweep "
            "RETURNING sweep_id AS m_sweep, state AS m_state), "
            "delta AS (SELECT m_sweep, COUNT(*) AS n, "
            "COUNT(*) FILTER (WHERE m_state = 'queued') AS q, "
            "COUNT(*) FILTER (WHERE m_state = 'failed') AS f, "
            "COUNT(*) FILTER (WHERE m_state = 'cancelled') AS c FROM moved GROUP BY m_sweep), "
            "counted AS (UPDATE sweeps s SET running = s.running - d.n, queued = s.queued + d.q, "
            "failed = s.failed + d.f, cancelled = s.cancelled + d.c, "
            "state = CASE WHEN s.queued + d.q = 0 AND s.running - d.n = 0 "
            "THEN CASE WHEN s.cancel_requested THEN 'cancelled' ELSE 'succeeded' END "
            "ELSE s.state END, "
            "finished_ms = CASE WHEN s.queued + d.q = 0 AND s.running - d.n = 0 THEN clock.ms "
            "ELSE s.finished_ms END FROM delta d, clock WHERE s.id = d.m_sweep) "
            "SELECT COALESCE(SUM(q), 0), COALESCE(SUM(f), 0) FROM delta",
        pg::Params().add(max_attempts));
  });
  report.points_requeued = points.uint64(0, 0);
  report.points_abandoned = points.uint64(0, 1);
  if (report.jobs_requeued + report.points_requeued + report.studies_requeued > 0) {
    // Idle workers in every process take them now, not at their next poll.
    impl_->run([](pg::Connection& connection) { return connection.exec(kNotifyWork).rows(); });
  }
  return report;
}

}  // namespace floatarm::server::store
