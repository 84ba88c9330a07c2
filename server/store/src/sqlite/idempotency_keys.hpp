#pragma once
// Idempotency keys inside a submission's transaction (store.hpp, "submissions"):
// the earlier use of a key, and the key stored with the unit it created.
#include <cstdint>
#include <optional>

#include "floatarm/server/store/rows.hpp"
#include "sqlite_connection.hpp"

namespace floatarm::server::store {

// Purges every key older than key.ttl_ms, then returns the use of key.key if it is stored.
std::optional<KeyUse> purge_and_find_key(sqlite::Connection& connection, const IdempotencyKey& key,
                                         TimeMs now);

// Stores `key` as used for unit `id` (after purge_and_find_key found none).
void record_key(sqlite::Connection& connection, const IdempotencyKey& key, std::int64_t id,
                TimeMs now);

// The use of `key` if it is younger than `ttl_ms`, as the connection sees it.
std::optional<KeyUse> find_key(sqlite::Connection& connection, const std::string& key,
                               TimeMs ttl_ms, TimeMs now);

}  // namespace floatarm::server::store
