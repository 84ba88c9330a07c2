#pragma once
// What the SQLite store's source files share: the pool, the tables of the one
// lifecycle, and the sweep helpers that run inside a caller's transaction.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "checkpointer.hpp"
#include "columns.hpp"
#include "connection_pool.hpp"
#include "floatarm/server/store/sqlite_store.hpp"
#include "group_commit.hpp"
#include "lifecycle.hpp"
#include "sqlite_connection.hpp"

namespace floatarm::server::store {

struct SqliteStore::Impl {
  Impl(std::string file, TimeMs lease) : path(std::move(file)), lease_ms(lease), pool(path), writes(pool) {}
  std::string path;
  TimeMs lease_ms;  // of every claim (StoreOptions)
  int version = 0;
  ConnectionPool pool;
  // The hot path's writes: concurrent ones share a transaction (group_commit.hpp).
  GroupCommit writes;
  std::unique_ptr<Checkpointer> checkpointer;  // started once the schema is current
};

// The units of the one lifecycle (lifecycle.hpp).
inline constexpr UnitTable kJobsTable{"jobs", kJobColumns, kJobListColumns, true};
inline constexpr UnitTable kStudiesTable{"studies", kStudyColumns, kStudyColumns, false};

// Queued jobs + queued points + queued studies, as the connection sees them.
std::uint64_t count_queued_units(sqlite::Connection& connection);

// A submission's decision before it inserts (store.hpp, "submissions"): the
// earlier use of `key` (the caller writes nothing), else whether `units` more
// fit under `queue_limit`. Fills `admission` (key_used, queued); true when the
// unit may be inserted, with the key then stored by record_key
// (idempotency_keys.hpp).
bool admissible(sqlite::Connection& connection, const std::optional<IdempotencyKey>& key,
                std::uint64_t units, std::uint64_t queue_limit, TimeMs now, Admission& admission);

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

// Queued points cancelled at once and the cancel requested, so running ones
// end it cancelled; the sweep settles. In the caller's transaction; true
// when the sweep ended now.
bool cancel_sweep_points(sqlite::Connection& connection, std::int64_t sweep_id, TimeMs now);

// Cancels (cancel_sweep_points) every sweep of a study that is final or asked
// to cancel, while the sweep is neither final nor already cancelling: what a
// study's end means for its evaluation grids (store.hpp, study_sweep). In the
// caller's transaction.
void cancel_sweeps_of_stopped_studies(sqlite::Connection& connection, TimeMs now);

}  // namespace floatarm::server::store
