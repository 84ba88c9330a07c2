// Opening the SQLite store, the queue totals, and the sweep helpers every write shares.
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "idempotency_keys.hpp"
#include "migrations.hpp"
#include "sqlite_store_impl.hpp"

namespace floatarm::server::store {
namespace {

void create_parent_folder(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code error;
  std::filesystem::create_directories(parent, error);
  if (error) {
    throw std::runtime_error("cannot create the folder of the database: " + error.message() + " (" +
                             path + ")");
  }
}

}  // namespace

SqliteStore::SqliteStore(std::string path, const StoreOptions& options)
    : impl_(std::make_unique<Impl>(std::move(path), options.lease_ms)) {
  if (options.lease_ms <= 0) throw std::invalid_argument("the lease must be positive (lease_ms)");
  create_parent_folder(impl_->path);
  auto connection = impl_->pool.acquire();
  impl_->version = migrate(*connection);
  impl_->checkpointer = std::make_unique<Checkpointer>(impl_->path);
}

SqliteStore::~SqliteStore() = default;

const std::string& SqliteStore::path() const { return impl_->path; }

std::string SqliteStore::location() const { return impl_->path; }

int SqliteStore::schema_version() const { return impl_->version; }

std::string SqliteStore::backend() const { return "sqlite"; }

TimeMs SqliteStore::lease_ms() const { return impl_->lease_ms; }

void CountDelta::add(State state, std::int64_t n) {
  switch (state) {
    case State::Queued:
      queued += n;
      break;
    case State::Running:
      running += n;
      break;
    case State::Succeeded:
      succeeded += n;
      break;
    case State::Failed:
      failed += n;
      break;
    case State::Cancelled:
      cancelled += n;
      break;
  }
}

void apply_counts(sqlite::Connection& connection, std::int64_t sweep_id, const CountDelta& delta) {
  if (delta.empty()) return;
  auto update = connection.prepare(
      "UPDATE sweeps SET queued = queued + ?2, running = running + ?3, "
      "succeeded = succeeded + ?4, failed = failed + ?5, cancelled = cancelled + ?6 "
      "WHERE id = ?1");
  update->bind(1, sweep_id)
      .bind(2, delta.queued)
      .bind(3, delta.running)
      .bind(4, delta.succeeded)
      .bind(5, delta.failed)
      .bind(6, delta.cancelled)
      .run();
}

bool settle_sweep(sqlite::Connection& connection, std::int64_t sweep_id, TimeMs now) {
  auto update = connection.prepare(
      "UPDATE sweeps SET state = CASE WHEN cancel_requested THEN 'cancelled' ELSE 'succeeded' END, "
      "finished_ms = ?2 "
      "WHERE id = ?1 AND queued = 0 AND running = 0 AND state IN ('queued', 'running')");
  update->bind(1, sweep_id).bind(2, now).run();
  return connection.changes() > 0;
}

std::uint64_t count_queued_units(sqlite::Connection& connection) {
  // Two counter rows plus the sweeps that are not final: no count over a queue.
  auto query = connection.prepare(
      "SELECT (SELECT COALESCE(SUM(queued), 0) FROM queue_totals) + "
      "(SELECT COALESCE(SUM(queued), 0) FROM sweeps WHERE state IN ('queued', 'running'))");
  query->step();
  return query->column_uint64(0);
}

bool admissible(sqlite::Connection& connection, const std::optional<IdempotencyKey>& key,
                std::uint64_t units, std::uint64_t queue_limit, TimeMs now, Admission& admission) {
  if (key) {
    admission.key_used = purge_and_find_key(connection, *key, now);
    if (admission.key_used) return false;  // a replay takes no room in the queue
  }
  admission.queued = count_queued_units(connection);
  return units <= queue_limit && admission.queued <= queue_limit - units;
}

std::uint64_t SqliteStore::queued_units() {
  auto connection = impl_->pool.acquire();
  return count_queued_units(*connection);
}

std::uint64_t SqliteStore::running_units() {
  auto connection = impl_->pool.acquire();
  auto query = connection->prepare(
      "SELECT (SELECT COALESCE(SUM(running), 0) FROM queue_totals) + "
      "(SELECT COALESCE(SUM(running), 0) FROM sweeps WHERE state IN ('queued', 'running'))");
  query->step();
  return query->column_uint64(0);
}

// Two idle connections stay open (a reader and a submitter need not reopen
// theirs after a pause); the rest close.
void SqliteStore::release_idle_memory() { impl_->pool.release_idle_memory(2); }

}  // namespace floatarm::server::store
