// The idempotency_keys table: one row per key, purged lazily by the next
// submission under a key once older than that submission's ttl. Ages are
// measured by the database's clock, like every other time.
#include <string>

#include "store_impl.hpp"

namespace floatarm::server::store {
namespace {

KeyUse read_key_use(const pg::Result& result) {
  KeyUse use;
  use.kind = result.text(0, 0);
  use.request_hash = result.text(0, 1);
  use.id = result.int64(0, 2);
  use.created_ms = result.int64(0, 3);
  return use;
}

}  // namespace

std::optional<KeyUse> find_key(pg::Connection& connection, const std::string& key, TimeMs ttl_ms) {
  const pg::Result found = connection.exec(
      "SELECT kind, request_hash, unit_id, created_ms FROM idempotency_keys "
      "WHERE key = $1 AND created_ms >= " FLOATARM_PG_NOW_MS " - $2::bigint",
      pg::Params().add(key).add(std::int64_t{ttl_ms}));
  if (found.rows() == 0) return std::nullopt;
  return read_key_use(found);
}

std::optional<KeyUse> purge_and_find_key(pg::Connection& connection, const IdempotencyKey& key) {
  // One round trip: the purge is a data-modifying CTE; the lookup reads the
  // statement's snapshot, and an expired row would fail its age test anyway.
  const pg::Result found = connection.exec(
      std::string("WITH ") + kClockCte +
          ", purged AS (DELETE FROM idempotency_keys USING clock "
          "WHERE created_ms < clock.ms - $2::bigint) "
          "SELECT kind, request_hash, unit_id, created_ms FROM idempotency_keys, clock "
          "WHERE key = $1 AND created_ms >= clock.ms - $2::bigint",
      pg::Params().add(key.key).add(std::int64_t{key.ttl_ms}));
  if (found.rows() == 0) return std::nullopt;
  return read_key_use(found);
}

bool record_key(pg::Connection& connection, const IdempotencyKey& key, std::int64_t id) {
  const pg::Result inserted = connection.exec(
      "INSERT INTO idempotency_keys (key, kind, request_hash, unit_id, created_ms) "
      "VALUES ($1, $2, $3, $4::bigint, " FLOATARM_PG_NOW_MS ") "
      "ON CONFLICT (key) DO NOTHING RETURNING 1",
      pg::Params().add(key.key).add(key.kind).add(key.request_hash).add(id));
  return inserted.rows() == 1;
}

std::optional<KeyUse> PostgresStore::key_use(const std::string& key, TimeMs ttl_ms) {
  return impl_->run([&](pg::Connection& connection) { return find_key(connection, key, ttl_ms); });
}

}  // namespace floatarm::server::store
