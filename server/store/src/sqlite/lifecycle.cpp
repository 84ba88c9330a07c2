// The one lifecycle of jobs and studies (lifecycle.hpp).
#include "lifecycle.hpp"

#include <limits>

#include "columns.hpp"

namespace floatarm::server::store {
namespace {

std::int64_t clamp_to_int64(std::uint64_t value) {
  constexpr auto kMax = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  return static_cast<std::int64_t>(value > kMax ? kMax : value);
}

}  // namespace

std::int64_t sql_limit(const Page& page) { return clamp_to_int64(page.limit); }
std::int64_t sql_offset(const Page& page) { return clamp_to_int64(page.offset); }

Finished finish_unit(sqlite::Connection& connection, const UnitTable& table, std::int64_t id,
                     const Claim& claim, const UnitOutcome& outcome,
                     const char* extra_column, std::string_view extra_value) {
  bool cancel_requested = false;
  {
    // The fence: only the claim that holds the unit now writes its outcome.
    auto held = connection.prepare(
        std::string("SELECT cancel_requested FROM ") + table.name +
        " WHERE id = ?1 AND state = 'running' AND worker = ?2 AND attempts = ?3");
    held->bind(1, id).bind(2, claim.worker).bind(3, claim.attempt);
    if (!held->step()) return Finished::NotHeld;  // not ours any more: nothing changes
    cancel_requested = held->column_int(0) != 0;
  }
  const TimeMs now = now_ms();
  if (cancel_requested && table.cancel_drops_outcome) {
    auto cancel = connection.prepare(std::string("UPDATE ") + table.name +
                                     " SET state = 'cancelled', finished_ms = ?2, lease_expires_ms = 0 "
                                     "WHERE id = ?1");
    cancel->bind(1, id).bind(2, now).run();
    return Finished::Cancelled;
  }
  auto finish = connection.prepare(
      std::string("UPDATE ") + table.name +
      " SET state = ?2, finished_ms = ?3, error = ?4, error_field = ?5, result_json = ?6, "
      "lease_expires_ms = 0" +
      (extra_column ? std::string(", ") + extra_column + " = ?7" : std::string()) +
      " WHERE id = ?1");
  finish->bind(1, id)
      .bind(2, to_string(outcome.state))
      .bind(3, now)
      .bind(4, outcome.error)
      .bind(5, outcome.error_field)
      .bind(6, outcome.result_json);
  if (extra_column) finish->bind(7, extra_value);
  finish->run();
  return Finished::WithOutcome;
}

CancelResult cancel_check(sqlite::Connection& connection, const char* table, std::int64_t id) {
  CancelResult result;
  auto query = connection.prepare(std::string("SELECT state FROM ") + table + " WHERE id = ?1");
  query->bind(1, id);
  if (!query->step()) return result;
  result.found = true;
  result.state = read_state(*query, 0);
  result.conflict = is_final(result.state);
  return result;
}

CancelResult cancel_unit(sqlite::Connection& connection, const UnitTable& table,
                         std::int64_t id) {
  CancelResult result = cancel_check(connection, table.name, id);
  if (!result.found || result.conflict) return result;
  if (result.state == State::Queued) {
    auto cancel = connection.prepare(
        std::string("UPDATE ") + table.name +
        " SET state = 'cancelled', cancel_requested = 1, finished_ms = ?2 WHERE id = ?1");
    cancel->bind(1, id).bind(2, now_ms()).run();
    result.state = State::Cancelled;
  } else {
    // Running: a job's finish ends it cancelled; a study polls
    // cancel_requested between evaluations.
    auto request = connection.prepare(std::string("UPDATE ") + table.name +
                                      " SET cancel_requested = 1 WHERE id = ?1");
    request->bind(1, id).run();
  }
  return result;
}

bool release_unit(sqlite::Connection& connection, const UnitTable& table, std::int64_t id,
                  const Claim& claim) {
  sqlite::Transaction transaction(connection);
  {
    // A stop is not a failure: the attempt is given back. A unit whose
    // cancel was requested ends cancelled instead of waiting for a restart.
    auto release = connection.prepare(
        std::string("UPDATE ") + table.name +
        " SET "
        "state = CASE WHEN cancel_requested THEN 'cancelled' ELSE 'queued' END, "
        "attempts = CASE WHEN cancel_requested THEN attempts ELSE MAX(attempts - 1, 0) END, "
        "worker = CASE WHEN cancel_requested THEN worker ELSE '' END, "
        "started_ms = CASE WHEN cancel_requested THEN started_ms ELSE 0 END, "
        "finished_ms = CASE WHEN cancel_requested THEN ?3 ELSE 0 END, lease_expires_ms = 0 "
        "WHERE id = ?1 AND state = 'running' AND worker = ?2 AND attempts = ?4");
    release->bind(1, id).bind(2, claim.worker).bind(3, now_ms()).bind(4, claim.attempt).run();
  }
  if (connection.changes() == 0) return false;
  transaction.commit();
  return true;
}

bool cancel_requested(sqlite::Connection& connection, const UnitTable& table, std::int64_t id) {
  auto query = connection.prepare(std::string("SELECT cancel_requested FROM ") + table.name +
                                  " WHERE id = ?1");
  query->bind(1, id);
  return query->step() && query->column_int(0) != 0;
}

Moved expire_units(sqlite::Connection& connection, const UnitTable& table, int max_attempts,
                   TimeMs now) {
  Moved moved;
  const std::string name = table.name;
  const std::string expired = " WHERE state = 'running' AND lease_expires_ms < ?1";
  {
    // Its cancel was requested: the run that would have honoured it is gone.
    auto cancel = connection.prepare("UPDATE " + name +
                                     " SET state = 'cancelled', finished_ms = ?1, "
                                     "lease_expires_ms = 0" + expired +
                                     " AND cancel_requested = 1");
    cancel->bind(1, now).run();
  }
  {
    auto abandon = connection.prepare("UPDATE " + name + " SET state = 'failed', error = " +
                                      kAbandonedErrorSql +
                                      ", error_field = '', finished_ms = ?1, lease_expires_ms = 0" +
                                      expired + " AND attempts >= ?2");
    abandon->bind(1, now).bind(2, max_attempts).run();
    moved.abandoned = static_cast<std::uint64_t>(connection.changes());
  }
  {
    // The attempt stays counted: the run did not come back.
    auto requeue = connection.prepare("UPDATE " + name +
                                      " SET state = 'queued', worker = '', started_ms = 0, "
                                      "lease_expires_ms = 0" + expired);
    requeue->bind(1, now).run();
    moved.requeued = static_cast<std::uint64_t>(connection.changes());
  }
  return moved;
}

bool renew_unit(sqlite::Connection& connection, const UnitTable& table, std::int64_t id,
                const Claim& claim, TimeMs until) {
  auto renew = connection.prepare(
      std::string("UPDATE ") + table.name +
      " SET lease_expires_ms = ?4 WHERE id = ?1 AND state = 'running' AND worker = ?2 "
      "AND attempts = ?3");
  renew->bind(1, id).bind(2, claim.worker).bind(3, claim.attempt).bind(4, until).run();
  return connection.changes() > 0;
}

}  // namespace floatarm::server::store
