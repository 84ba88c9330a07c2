// The one lifecycle of jobs and studies (lifecycle.hpp).
#include "lifecycle.hpp"

#include "store_impl.hpp"

namespace floatarm::server::store::pg {

Result claim_oldest(Connection& connection, const UnitTable& table, const std::string& worker,
                    TimeMs lease_ms) {
  const std::string name = table.name;
  return connection.exec(
      std::string("WITH ") + kClockCte +
          ", picked AS MATERIALIZED (SELECT id AS picked_id FROM " + name +
          " WHERE state = 'queued' ORDER BY id LIMIT 1 FOR UPDATE SKIP LOCKED) "
          "UPDATE " + name +
          " SET state = 'running', attempts = attempts + 1, worker = $1, started_ms = clock.ms, "
          "lease_expires_ms = clock.ms + $2::bigint FROM picked, clock WHERE id = picked.picked_id "
          "RETURNING " + table.columns,
      Params().add(worker).add(std::int64_t{lease_ms}));
}

Result read_by_id(Connection& connection, const char* table, const char* columns,
                  std::int64_t id) {
  return connection.exec(std::string("SELECT ") + columns + " FROM " + table + " WHERE id = $1",
                         Params().add(id));
}

Finished finish_unit(Connection& connection, const UnitTable& table, std::int64_t id,
                     const Claim& claim, const UnitOutcome& outcome,
                     const std::string* summary_json, const std::string* trajectory_json) {
  const std::string name = table.name;
  // A column keeps its value when the cancel drops the outcome.
  const auto outcome_value = [&](const char* column, const char* parameter) {
    return table.cancel_drops_outcome ? std::string("CASE WHEN cancel_requested THEN ") + column +
                                            " ELSE " + parameter + " END"
                                      : std::string(parameter);
  };
  std::string sql = "WITH finished AS (UPDATE " + name + " SET state = " +
                    (table.cancel_drops_outcome
                         ? std::string("CASE WHEN cancel_requested THEN 'cancelled' ELSE $4 END")
                         : std::string("$4")) +
                    ", finished_ms = " FLOATARM_PG_NOW_MS ", error = " +
                    outcome_value("error", "$5") + ", error_field = " +
                    outcome_value("error_field", "$6") + ", result_json = " +
                    outcome_value("result_json", "$7") + ", lease_expires_ms = 0";
  if (summary_json) sql += ", summary_json = " + outcome_value("summary_json", "$8");
  sql += " WHERE id = $1 AND worker = $2 AND attempts = $3::int AND state = 'running' "
         "RETURNING id, state)";
  if (trajectory_json) {
    // The trajectory goes with the outcome it belongs to, in this statement.
    sql += ", trajectory AS (INSERT INTO job_trajectories (job_id, body) "
           "SELECT id, $9 FROM finished WHERE state <> 'cancelled' AND $9 <> '' "
           "ON CONFLICT (job_id) DO UPDATE SET body = EXCLUDED.body)";
  }
  sql += " SELECT state FROM finished";
  Params params;
  params.add(id)
      .add(claim.worker)
      .add(claim.attempt)
      .add(std::string(to_string(outcome.state)))
      .add(outcome.error)
      .add(outcome.error_field)
      .add(outcome.result_json);
  if (summary_json) params.add(*summary_json);
  if (trajectory_json) params.add(*trajectory_json);
  const Result finished = connection.exec(sql, params);
  if (finished.rows() == 0) return Finished::NotHeld;  // not this claim's any more
  const bool cancelled =
      table.cancel_drops_outcome && read_state(finished, 0, 0) == State::Cancelled &&
      outcome.state != State::Cancelled;
  return cancelled ? Finished::Cancelled : Finished::WithOutcome;
}

CancelResult cancel_unit(Connection& connection, const UnitTable& table, std::int64_t id) {
  const std::string name = table.name;
  const std::string sql =
      std::string("WITH ") + kClockCte + ", changed AS (UPDATE " + name +
      " SET cancel_requested = true, "
      "state = CASE WHEN state = 'queued' THEN 'cancelled' ELSE state END, "
      "finished_ms = CASE WHEN state = 'queued' THEN clock.ms ELSE finished_ms END "
      "FROM clock WHERE id = $1 AND state IN ('queued', 'running') RETURNING state) "
      "SELECT (SELECT state FROM changed), (SELECT state FROM " + name + " WHERE id = $1)";
  for (;;) {
    const Result result = connection.exec(sql, Params().add(id));
    CancelResult cancel;
    if (!result.is_null(0, 0)) {
      cancel.found = true;
      cancel.state = read_state(result, 0, 0);
      return cancel;
    }
    if (result.is_null(0, 1)) return cancel;  // no such unit
    cancel.found = true;
    cancel.state = read_state(result, 0, 1);
    cancel.conflict = is_final(cancel.state);
    // Not final in this statement's snapshot but not changed either: it
    // finished meanwhile. The next statement sees that.
    if (cancel.conflict) return cancel;
  }
}

bool release_unit(Connection& connection, const UnitTable& table, std::int64_t id,
                  const Claim& claim) {
  // A stop is not a failure: the attempt is given back. A unit whose cancel
  // was requested ends cancelled instead of waiting for a restart.
  const Result released = connection.exec(
      std::string("UPDATE ") + table.name +
          " SET state = CASE WHEN cancel_requested THEN 'cancelled' ELSE 'queued' END, "
          "attempts = CASE WHEN cancel_requested THEN attempts ELSE GREATEST(attempts - 1, 0) END, "
          "worker = CASE WHEN cancel_requested THEN worker ELSE '' END, "
          "started_ms = CASE WHEN cancel_requested THEN started_ms ELSE 0 END, "
          "finished_ms = CASE WHEN cancel_requested THEN " FLOATARM_PG_NOW_MS " ELSE 0 END, "
          "lease_expires_ms = 0 "
          "WHERE id = $1 AND worker = $2 AND attempts = $3::int AND state = 'running' RETURNING 1",
      Params().add(id).add(claim.worker).add(claim.attempt));
  return released.rows() == 1;
}

bool cancel_requested(Connection& connection, const UnitTable& table, std::int64_t id) {
  const Result result = connection.exec(
      std::string("SELECT cancel_requested FROM ") + table.name + " WHERE id = $1",
      Params().add(id));
  return result.rows() == 1 && result.boolean(0, 0);
}

Moved expire_units(Connection& connection, const UnitTable& table, int max_attempts) {
  const std::string name = table.name;
  // Rows a finisher or another expirer holds are skipped: that one moves
  // them (or finishes them in time). The lease is tested again on the locked
  // row version, so a renewal committed meanwhile keeps its unit.
  const Result moved = connection.exec(
      std::string("WITH ") + kClockCte +
          ", expired AS MATERIALIZED (SELECT id AS expired_id FROM " + name +
          ", clock WHERE state = 'running' AND lease_expires_ms < clock.ms "
          "ORDER BY id FOR UPDATE OF " + name + " SKIP LOCKED), "
          "moved AS (UPDATE " + name +
          " SET state = CASE WHEN cancel_requested THEN 'cancelled' "
          "WHEN attempts >= $1::int THEN 'failed' ELSE 'queued' END, "
          "error = CASE WHEN NOT cancel_requested AND attempts >= $1::int THEN " +
          kLeaseExpiredErrorSql + " ELSE error END, "
          "error_field = CASE WHEN NOT cancel_requested AND attempts >= $1::int THEN '' "
          "ELSE error_field END, "
          "worker = CASE WHEN cancel_requested OR attempts >= $1::int THEN worker ELSE '' END, "
          "started_ms = CASE WHEN cancel_requested OR attempts >= $1::int THEN started_ms "
          "ELSE 0 END, "
          "finished_ms = CASE WHEN cancel_requested OR attempts >= $1::int THEN clock.ms "
          "ELSE 0 END, "
          "lease_expires_ms = 0 FROM expired, clock WHERE id = expired.expired_id "
          "RETURNING id, state) "
          "SELECT COUNT(*) FILTER (WHERE state = 'queued'), "
          "COUNT(*) FILTER (WHERE state = 'failed'), "
          "COALESCE(array_agg(id ORDER BY id) FILTER (WHERE state <> 'queued'), '{}') FROM moved",
      Params().add(max_attempts));
  return Moved{moved.uint64(0, 0), moved.uint64(0, 1), moved.int64_array(0, 2)};
}

}  // namespace floatarm::server::store::pg
