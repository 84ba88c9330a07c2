#pragma once
// What the Store's source files share: the pool, and helpers that run inside
// a caller's transaction.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "checkpointer.hpp"
#include "connection_pool.hpp"
#include "floatarm/server/store/store.hpp"
#include "group_commit.hpp"
#include "sqlite_connection.hpp"

namespace floatarm::server::store {

struct Store::Impl {
  explicit Impl(std::string file) : path(std::move(file)), pool(path), writes(pool) {}
  std::string path;
  int version = 0;
  ConnectionPool pool;
  // The hot path's writes: concurrent ones share a transaction (group_commit.hpp).
  GroupCommit writes;
  std::unique_ptr<Checkpointer> checkpointer;  // started once the schema is current
};

// Queued jobs + queued points + queued studies, as the connection sees them.
std::uint64_t count_queued_units(sqlite::Connection& connection);

// Page values as SQLite's signed integers (a limit past INT64_MAX means "all").
std::int64_t sql_limit(const Page& page);
std::int64_t sql_offset(const Page& page);

// Signed changes to a sweep's per-state point counters.
struct CountDelta {
  std::int64_t queued = 0, running = 0, succeeded = 0, failed = 0, cancelled = 0;
  bool empty() const {
    return queued == 0 && running == 0 && succeeded == 0 && failed == 0 && cancelled == 0;
  }
  void add(State state, std::int64_t n);
};
void apply_counts(sqlite::Connection& connection, std::int64_t sweep_id, const CountDelta& delta);

// Ends the sweep when no point is queued or running: cancelled if a cancel
// was requested, else succeeded. Returns true when it ended now.
bool settle_sweep(sqlite::Connection& connection, std::int64_t sweep_id, TimeMs now);

// Cancels one job or study (`table` is "jobs" or "studies", never user input):
// queued -> cancelled at once; running -> cancel_requested, which the worker
// honours when it finishes; final -> a conflict, nothing changed.
CancelResult cancel_unit(sqlite::Connection& connection, const std::string& table, std::int64_t id);

// "abandoned after N attempts (the server stopped while it ran)" as SQL.
inline constexpr const char* kAbandonedErrorSql =
    "'abandoned after ' || attempts || ' attempts (the server stopped while it ran)'";

}  // namespace floatarm::server::store
