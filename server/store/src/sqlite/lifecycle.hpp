#pragma once
// The lifecycle jobs and studies share (rows.hpp: queued -> running -> final),
// written once over a table's description: claiming the oldest queued unit,
// reading one or a page, finishing under the claiming worker, cancelling,
// releasing and recovering. Each runs inside the caller's transaction.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "floatarm/server/store/rows.hpp"
#include "sqlite_connection.hpp"

namespace floatarm::server::store {

// Page values as SQLite's signed integers (a limit past INT64_MAX means "all").
std::int64_t sql_limit(const Page& page);
std::int64_t sql_offset(const Page& page);

// "lease expired after N attempts (last held by W)" as SQL, for units and
// sweep points alike: the holder stopped renewing (it died, hung or lost the
// database) on its last allowed attempt.
inline constexpr const char* kAbandonedErrorSql =
    "'lease expired after ' || attempts || ' attempts (last held by ' || worker || ')'";

// A table of units: its name (never user input) and the column lists its
// reader expects (columns.hpp).
struct UnitTable {
  const char* name;
  const char* columns;       // a whole row
  const char* list_columns;  // a row as lists show it (may leave large columns out)
  // A run that returns after its cancel was requested ends cancelled and its
  // outcome is dropped (jobs); otherwise the run saw the request itself and
  // its outcome stands (studies end cancelled with their partial result).
  bool cancel_drops_outcome;
};

template <class Row>
using ReadRow = Row (*)(const sqlite::Statement&);

// The oldest queued unit becomes running under `worker` with a lease of
// `lease_ms`: one statement, so the row chosen is the row changed and two
// workers never hold the same unit. (SQLite's processes share one machine,
// so its clock is the database's clock.)
template <class Row>
std::optional<Row> claim_oldest(sqlite::Connection& connection, const UnitTable& table,
                                const std::string& worker, TimeMs lease_ms, ReadRow<Row> read) {
  auto claim = connection.prepare(
      std::string("UPDATE ") + table.name +
      " SET state = 'running', attempts = attempts + 1, worker = ?1, started_ms = ?2, "
      "lease_expires_ms = ?2 + ?3 "
      "WHERE id = (SELECT id FROM " + table.name +
      " WHERE state = 'queued' ORDER BY id LIMIT 1) RETURNING " + table.columns);
  claim->bind(1, worker).bind(2, now_ms()).bind(3, lease_ms);
  if (!claim->step()) return std::nullopt;
  return read(*claim);
}

template <class Row>
std::optional<Row> read_by_id(sqlite::Connection& connection, const char* table,
                              const char* columns, std::int64_t id, ReadRow<Row> read) {
  auto query = connection.prepare(std::string("SELECT ") + columns + " FROM " + table +
                                  " WHERE id = ?1");
  query->bind(1, id);
  if (!query->step()) return std::nullopt;
  return read(*query);
}

// Only the rows whose integer `column` (never user input) equals `value`.
struct Scope {
  const char* column = nullptr;  // none: every row
  std::int64_t value = 0;
};

// Newest first, in one read transaction: the page and the total come from
// the same snapshot. Serves sweeps too (they have id and state).
template <class Row>
PageOf<Row> read_page(sqlite::Connection& connection, const char* table, const char* columns,
                      std::optional<State> state, Page page, ReadRow<Row> read,
                      Scope scope = {}) {
  sqlite::Transaction snapshot(connection, sqlite::Transaction::Mode::Deferred);
  PageOf<Row> result;
  std::string where = state ? " WHERE state = ?1" : "";
  if (scope.column) where += std::string(state ? " AND " : " WHERE ") + scope.column + " = ?4";
  {
    auto query = connection.prepare(std::string("SELECT ") + columns + " FROM " + table + where +
                                    " ORDER BY id DESC LIMIT ?2 OFFSET ?3");
    if (state) query->bind(1, to_string(*state));
    query->bind(2, sql_limit(page)).bind(3, sql_offset(page));
    if (scope.column) query->bind(4, scope.value);
    while (query->step()) result.items.push_back(read(*query));
  }
  {
    auto count = connection.prepare(std::string("SELECT COUNT(*) FROM ") + table + where);
    if (state) count->bind(1, to_string(*state));
    if (scope.column) count->bind(4, scope.value);
    count->step();
    result.total = count->column_uint64(0);
  }
  snapshot.commit();
  return result;
}

// How finish_unit left the unit.
enum class Finished {
  NotHeld,      // not running under that claim: nothing changed
  Cancelled,    // its cancel was requested and the table drops the outcome
  WithOutcome,  // the outcome is written (state, error, result_json)
};

// Ends a unit running under `claim` with `outcome`, in the caller's
// transaction, in one UPDATE that also sets `extra_column` (a column only its
// kind has, a job's summary) to `extra_value` when one is named. The caller
// writes the rest of what its kind has (a job's trajectory) when the result
// is WithOutcome.
Finished finish_unit(sqlite::Connection& connection, const UnitTable& table, std::int64_t id,
                     const Claim& claim, const UnitOutcome& outcome,
                     const char* extra_column = nullptr, std::string_view extra_value = {});

// Where a cancel of row `id` of `table` (a unit table or sweeps) starts:
// not found, final (a conflict: nothing to change), or the state to act on.
CancelResult cancel_check(sqlite::Connection& connection, const char* table, std::int64_t id);

// Queued -> cancelled at once; running -> cancel_requested, which the worker
// honours when it finishes; final -> a conflict, nothing changed. In the
// caller's transaction.
CancelResult cancel_unit(sqlite::Connection& connection, const UnitTable& table, std::int64_t id);

// A unit interrupted by a clean shutdown: back to queued with this attempt not
// counted (it did not fail), or cancelled if its cancel was requested.
bool release_unit(sqlite::Connection& connection, const UnitTable& table, std::int64_t id,
                  const Claim& claim);

bool cancel_requested(sqlite::Connection& connection, const UnitTable& table, std::int64_t id);

// The table's running units whose lease passed before `now`: cancelled if
// their cancel was requested, failed past max_attempts, else queued again
// with the attempt counted. In the caller's transaction.
struct Moved {
  std::uint64_t requeued = 0, abandoned = 0;
};
Moved expire_units(sqlite::Connection& connection, const UnitTable& table, int max_attempts,
                   TimeMs now);

// The lease of a unit running under `claim` renewed to `until`; false when
// the claim no longer holds it.
bool renew_unit(sqlite::Connection& connection, const UnitTable& table, std::int64_t id,
                const Claim& claim, TimeMs until);

}  // namespace floatarm::server::store
