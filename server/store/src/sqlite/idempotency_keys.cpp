// The idempotency_keys table (migration 3): one row per key, purged lazily by
// the next submission under a key once older than that submission's ttl.
#include "idempotency_keys.hpp"

namespace floatarm::server::store {

std::optional<KeyUse> find_key(sqlite::Connection& connection, const std::string& key,
                               TimeMs ttl_ms, TimeMs now) {
  auto query = connection.prepare(
      "SELECT kind, request_hash, unit_id, created_ms FROM idempotency_keys "
      "WHERE key = ?1 AND created_ms >= ?2");
  query->bind(1, key).bind(2, now - ttl_ms);
  if (!query->step()) return std::nullopt;
  KeyUse use;
  use.kind = query->column_text(0);
  use.request_hash = query->column_text(1);
  use.id = query->column_int64(2);
  use.created_ms = query->column_int64(3);
  return use;
}

std::optional<KeyUse> purge_and_find_key(sqlite::Connection& connection, const IdempotencyKey& key,
                                         TimeMs now) {
  auto purge = connection.prepare("DELETE FROM idempotency_keys WHERE created_ms < ?1");
  purge->bind(1, now - key.ttl_ms).run();
  return find_key(connection, key.key, key.ttl_ms, now);
}

void record_key(sqlite::Connection& connection, const IdempotencyKey& key, std::int64_t id,
                TimeMs now) {
  auto insert = connection.prepare(
      "INSERT INTO idempotency_keys (key, kind, request_hash, unit_id, created_ms) "
      "VALUES (?1, ?2, ?3, ?4, ?5)");
  insert->bind(1, key.key).bind(2, key.kind).bind(3, key.request_hash).bind(4, id).bind(5, now);
  insert->run();
}

}  // namespace floatarm::server::store
