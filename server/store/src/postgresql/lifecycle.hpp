#pragma once
// The lifecycle jobs and studies share (rows.hpp: queued -> running -> final),
// written once over a table's description. Each call is one statement (so
// one round trip, atomic without an explicit transaction) unless it says
// otherwise; finishing and releasing are fenced on the Claim in the
// statement's WHERE clause.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "floatarm/server/store/rows.hpp"
#include "pg_connection.hpp"

namespace floatarm::server::store::pg {

// A table of units: its name (a constant, never user input) and the column
// lists its reader expects (columns.hpp).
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
using ReadRow = Row (*)(const Result&, int);

// The oldest queued unit becomes running under `worker` with a lease of
// `lease_ms`: the queue's one statement, FOR UPDATE SKIP LOCKED so that
// concurrent claimers take different rows without waiting for each other.
Result claim_oldest(Connection& connection, const UnitTable& table, const std::string& worker,
                    TimeMs lease_ms);

template <class Row>
std::optional<Row> first_row(const Result& result, ReadRow<Row> read) {
  if (result.rows() == 0) return std::nullopt;
  return read(result, 0);
}

Result read_by_id(Connection& connection, const char* table, const char* columns, std::int64_t id);

// Only the rows whose bigint `column` (never user input) equals `value`.
struct Scope {
  const char* column = nullptr;  // none: every row
  std::int64_t value = 0;
};

// Newest first; the page and the total come from one snapshot.
template <class Row>
PageOf<Row> read_page(Connection& connection, const char* table, const char* columns,
                      std::optional<State> state, Page page, ReadRow<Row> read,
                      Scope scope = {});

// How finish_unit left the unit.
enum class Finished {
  NotHeld,      // not running under that claim: nothing changed
  Cancelled,    // its cancel was requested and the table drops the outcome
  WithOutcome,  // the outcome is written
};

// Ends the unit running under `claim` with `outcome` (a job also sets its
// summary and stores its trajectory, in the same statement).
Finished finish_unit(Connection& connection, const UnitTable& table, std::int64_t id,
                     const Claim& claim, const UnitOutcome& outcome,
                     const std::string* summary_json = nullptr,
                     const std::string* trajectory_json = nullptr);

// Queued -> cancelled at once; running -> cancel_requested, which the worker
// honours when it finishes; final -> a conflict, nothing changed.
CancelResult cancel_unit(Connection& connection, const UnitTable& table, std::int64_t id);

// Back to queued with this attempt not counted, or cancelled if its cancel
// was requested; false unless it is running under `claim`.
bool release_unit(Connection& connection, const UnitTable& table, std::int64_t id,
                  const Claim& claim);

bool cancel_requested(Connection& connection, const UnitTable& table, std::int64_t id);

// Running units whose lease passed, each moved once even when processes
// expire at the same time (FOR UPDATE SKIP LOCKED).
struct Moved {
  std::uint64_t requeued = 0, abandoned = 0;
  // The units that ended (failed past max_attempts, or cancelled because
  // their cancel was requested), for what ends with them.
  std::vector<std::int64_t> ended;
};
Moved expire_units(Connection& connection, const UnitTable& table, int max_attempts);

// "lease expired after N attempts (last held by W)" as SQL over a row's
// attempts and worker, for units and points alike.
inline constexpr const char* kLeaseExpiredErrorSql =
    "'lease expired after ' || attempts || ' attempts (last held by ' || worker || ')'";

// ------------------------------------------------------------------ template definitions
template <class Row>
PageOf<Row> read_page(Connection& connection, const char* table, const char* columns,
                      std::optional<State> state, Page page, ReadRow<Row> read,
                      Scope scope) {
  Transaction snapshot(connection, Transaction::Mode::Snapshot);
  PageOf<Row> result;
  const std::string where = state ? " WHERE state = $1" : " WHERE $1::text IS NULL";
  // The scope's value is the last parameter of each statement.
  auto scoped = [&](int parameter) {
    return scope.column ? std::string(" AND ") + scope.column + " = $" + std::to_string(parameter) +
                              "::bigint"
                        : std::string();
  };
  Params params;
  if (state) params.add(std::string(to_string(*state))); else params.add_null();
  constexpr auto kMax = static_cast<std::uint64_t>(INT64_MAX);
  params.add(static_cast<std::int64_t>(page.limit > kMax ? kMax : page.limit))
      .add(static_cast<std::int64_t>(page.offset > kMax ? kMax : page.offset));
  if (scope.column) params.add(scope.value);
  const Result rows = connection.exec(std::string("SELECT ") + columns + " FROM " + table + where +
                                          scoped(4) +
                                          " ORDER BY id DESC LIMIT $2::bigint OFFSET $3::bigint",
                                      params);
  for (int i = 0; i < rows.rows(); ++i) result.items.push_back(read(rows, i));
  Params count_params;
  if (state) count_params.add(std::string(to_string(*state))); else count_params.add_null();
  if (scope.column) count_params.add(scope.value);
  const Result count = connection.exec(
      std::string("SELECT COUNT(*) FROM ") + table + where + scoped(2), count_params);
  result.total = count.uint64(0, 0);
  snapshot.commit();
  return result;
}

}  // namespace floatarm::server::store::pg
