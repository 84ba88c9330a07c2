// Opening the PostgreSQL store, its identity, the queue totals and the
// admission of submissions every kind of unit shares.
#include <limits>
#include <stdexcept>

#include "migrations.hpp"
#include "store_impl.hpp"

namespace floatarm::server::store {
namespace {

// Admissions that count the queue take this transaction-scoped lock first, so
// they are decided one at a time and two cannot pass the limit together.
// Chosen over SERIALIZABLE with retries: an admission is a few short
// statements, a lock queue is fair and never aborts work already done, and
// the count itself reads a few counter rows. Claims and finishes do not take
// it (they only make room).
constexpr const char* kAdmissionLock = "SELECT pg_advisory_xact_lock(7215002)";

constexpr std::uint64_t kUnlimited = std::numeric_limits<std::uint64_t>::max();

}  // namespace

PostgresStore::PostgresStore(const StoreLocation& location, const StoreOptions& options)
    : impl_(std::make_unique<Impl>(location, options)) {
  if (options.lease_ms <= 0) {
    throw std::invalid_argument("PostgreSQL store: lease_ms must be positive");
  }
  impl_->version = impl_->run([](pg::Connection& connection) { return pg::migrate(connection); });
}

PostgresStore::~PostgresStore() = default;

std::string PostgresStore::location() const { return impl_->redacted; }
int PostgresStore::schema_version() const { return impl_->version; }
std::string PostgresStore::backend() const { return "postgresql"; }
TimeMs PostgresStore::lease_ms() const { return impl_->options.lease_ms; }

std::int64_t sql_limit(std::uint64_t limit) {
  constexpr auto kMax = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  return static_cast<std::int64_t>(limit > kMax ? kMax : limit);
}

std::uint64_t count_queued_units(pg::Connection& connection) {
  // Two counter rows plus the sweeps that are not final: no count over a queue.
  const pg::Result count = connection.exec(
      "SELECT (SELECT COALESCE(SUM(queued), 0) FROM queue_totals) + "
      "(SELECT COALESCE(SUM(queued), 0) FROM sweeps WHERE state IN ('queued', 'running'))");
  return count.uint64(0, 0);
}

std::uint64_t PostgresStore::queued_units() {
  return impl_->run([](pg::Connection& connection) { return count_queued_units(connection); });
}

std::uint64_t PostgresStore::running_units() {
  return impl_->run([](pg::Connection& connection) {
    const pg::Result count = connection.exec(
        "SELECT (SELECT COALESCE(SUM(running), 0) FROM queue_totals) + "
        "(SELECT COALESCE(SUM(running), 0) FROM sweeps WHERE state IN ('queued', 'running'))");
    return count.uint64(0, 0);
  });
}

// Two idle connections stay open; each further one is a server process.
void PostgresStore::release_idle_memory() { impl_->pool.release_idle(2); }

Admission admit(PostgresStore::Impl& impl, std::uint64_t units, std::uint64_t queue_limit,
                const std::optional<IdempotencyKey>& key,
                const std::function<std::int64_t(pg::Connection&)>& insert) {
  return impl.run([&](pg::Connection& connection) {
    Admission admission;
    {
      pg::Transaction transaction(connection);
      const bool limited = queue_limit != kUnlimited;
      // The lock before the count: each statement after it sees every
      // admission that held the lock before (READ COMMITTED).
      if (limited) connection.exec_script(kAdmissionLock);
      if (key) {
        admission.key_used = purge_and_find_key(connection, *key);
        if (admission.key_used) {
          transaction.commit();  // keeps the purge; a replay takes no room in the queue
          return admission;
        }
      }
      admission.queued = count_queued_units(connection);
      if (limited && (units > queue_limit || admission.queued > queue_limit - units)) {
        transaction.commit();  // refused: only the purge, if any
        return admission;
      }
      const std::int64_t id = insert(connection);
      if (!key || record_key(connection, *key, id)) {
        transaction.commit();
        admission.id = id;
        return admission;
      }
      // A concurrent submission under the key committed first: this one's
      // insert rolls back as the transaction ends, and its use is the answer.
    }
    admission.key_used = find_key(connection, key->key, key->ttl_ms);
    if (!admission.key_used) {
      throw std::runtime_error("PostgreSQL (" + impl.redacted + "): the idempotency key '" +
                               key->key + "' was taken and is gone again; retry");
    }
    return admission;
  });
}

}  // namespace floatarm::server::store
