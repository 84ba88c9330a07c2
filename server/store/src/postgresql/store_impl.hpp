#pragma once
// What the PostgreSQL store's source files share: the pool, the database's
// clock as SQL, the retry of transactions that lost a race, the admission of
// submissions, and the lifecycle of jobs and studies (lifecycle.hpp).
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "columns.hpp"
#include "connection_pool.hpp"
#include "floatarm/server/store/postgres_store.hpp"
#include "lifecycle.hpp"
#include "pg_connection.hpp"

namespace floatarm::server::store {

// The database's clock in ms since the epoch. Leases, heartbeats and every
// stored time use it, never the caller's clock, so processes on machines
// whose clocks disagree still agree on when a lease passed. A statement that
// needs one value for several columns reads it once in a MATERIALIZED CTE
// ("clock"), as clock_timestamp() moves during a statement.
#define FLOATARM_PG_NOW_MS "(extract(epoch from clock_timestamp()) * 1000)::bigint"
inline constexpr const char* kClockCte = "clock AS MATERIALIZED (SELECT " FLOATARM_PG_NOW_MS " AS ms)";

struct PostgresStore::Impl {
  Impl(const StoreLocation& where, const StoreOptions& store_options)
      : redacted(where.redacted), conninfo(where.text), options(store_options),
        pool(where.text, where.redacted) {}

  // Runs `work` on a pooled connection, again (up to 5 times) when
  // PostgreSQL aborted it as a deadlock or serialization failure, which
  // leaves nothing written. Any other error propagates: a broken connection
  // is dropped by the pool as the lease ends, and the caller's next call
  // connects anew.
  template <class Work>
  auto run(Work&& work) -> decltype(work(std::declval<pg::Connection&>())) {
    for (int attempt = 1;; ++attempt) {
      auto connection = pool.acquire();
      try {
        return work(*connection);
      } catch (const pg::Error& error) {
        if (!error.retryable() || attempt >= 5) throw;
      }
    }
  }

  std::string redacted;
  std::string conninfo;  // as given (may hold a password: never printed)
  StoreOptions options;
  pg::ConnectionPool pool;
  int version = 0;
  // The LISTEN connection of wait_for_work, its own (notifications.cpp).
  std::mutex listener_mutex;
  std::unique_ptr<pg::Connection> listener;
};

// The channel submissions and requeues NOTIFY, and the statement that does
// (delivered when its transaction commits, to every process listening).
inline constexpr const char* kWorkChannel = "floatarm_work";
inline constexpr const char* kNotifyWork = "SELECT pg_notify('floatarm_work', '')";

// The units of the one lifecycle (lifecycle.hpp).
namespace pg {
// In namespace pg: the SQLite backend has tables of these names in namespace
// store, and two inline variables of one name are one variable to the linker.
inline constexpr UnitTable kJobsTable{"jobs", kJobColumns, kJobListColumns, true};
inline constexpr UnitTable kStudiesTable{"studies", kStudyColumns, kStudyColumns, false};
}  // namespace pg

// Page values as PostgreSQL's BIGINT (a limit past INT64_MAX means "all").
std::int64_t sql_limit(std::uint64_t limit);

// Queued jobs + queued points + queued studies, as the connection sees them.
std::uint64_t count_queued_units(pg::Connection& connection);

// A submission (store.hpp, "submissions"): in one transaction, the key's
// earlier use (nothing written), else `units` more counted against
// `queue_limit` (refused: nothing written), else `insert` runs and returns
// the new unit's id and the key is stored with it. Of concurrent
// submissions under one key exactly one inserts (the key's primary key, ON
// CONFLICT DO NOTHING; the others roll back and get its use).
Admission admit(PostgresStore::Impl& impl, std::uint64_t units, std::uint64_t queue_limit,
                const std::optional<IdempotencyKey>& key,
                const std::function<std::int64_t(pg::Connection&)>& insert);

// What a study's stop (final, or asked to cancel) means for its evaluation
// grids (store.hpp, study_sweep): each sweep of these studies that is not
// final and not already cancelling is cancelled as cancel_sweep cancels one
// (sweeps.cpp), in the caller's transaction, which has locked the studies'
// rows. Returns how many sweeps changed.
std::uint64_t cancel_sweeps_of_studies(pg::Connection& connection,
                                       const std::vector<std::int64_t>& study_ids);

// The stored use of `key` younger than `ttl_ms` (idempotency_keys.cpp).
std::optional<KeyUse> find_key(pg::Connection& connection, const std::string& key, TimeMs ttl_ms);
// Old keys purged, then the use of `key`, in the caller's transaction.
std::optional<KeyUse> purge_and_find_key(pg::Connection& connection, const IdempotencyKey& key);
// False when another submission stored the key first (nothing inserted).
bool record_key(pg::Connection& connection, const IdempotencyKey& key, std::int64_t id);

}  // namespace floatarm::server::store
