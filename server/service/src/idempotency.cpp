#include "idempotency.hpp"

#include <string>

#include "floatarm/server/service/service_error.hpp"
#include "floatarm/study/canonical_spec.hpp"

namespace floatarm::server::service {
namespace {

constexpr std::size_t kMaxKeyLength = 255;

bool visible_ascii(std::string_view text) {
  for (const char c : text) {
    if (c < '!' || c > '~') return false;
  }
  return true;
}

}  // namespace

std::optional<store::IdempotencyKey> request_key(std::optional<std::string_view> key,
                                                 std::string_view kind, std::string_view body,
                                                 store::TimeMs ttl_ms) {
  if (!key) return std::nullopt;
  const std::string header(kIdempotencyKeyHeader);
  const std::string rule = "; a key is 1 to " + std::to_string(kMaxKeyLength) +
                           " visible ASCII characters (no spaces or control characters)";
  if (key->empty())
    throw ServiceError(ErrorKind::Malformed, header + ": the key is empty" + rule, header);
  if (key->size() > kMaxKeyLength) {
    throw ServiceError(
        ErrorKind::Malformed,
        header + ": the key is " + std::to_string(key->size()) + " characters long" + rule, header);
  }
  if (!visible_ascii(*key)) {
    throw ServiceError(ErrorKind::Malformed,
                       header + ": the key holds a character that is not visible ASCII" + rule,
                       header);
  }
  return store::IdempotencyKey{std::string(*key), std::string(kind), study::sha256_hex(body),
                               ttl_ms};
}

codec::Submitted replay(store::Store& store, const store::KeyUse& use,
                        const store::IdempotencyKey& key) {
  if (use.kind != key.kind || use.request_hash != key.request_hash) {
    const std::string header(kIdempotencyKeyHeader);
    const std::string other =
        use.kind != key.kind ? "a submission to /" + use.kind : "a request with another body";
    throw ServiceError(ErrorKind::Invalid,
                       header + ": this key was used for " + other +
                           "; a retry must repeat its request exactly, and a new request needs "
                           "a new key",
                       header);
  }
  codec::Submitted submitted{use.kind, use.id, std::nullopt, true};
  if (use.kind == "sweeps") {
    if (const auto sweep = store.sweep(use.id)) submitted.total_points = sweep->total_points;
  }
  return submitted;
}

std::optional<codec::Submitted> earlier_submission(
    store::Store& store, const std::optional<store::IdempotencyKey>& key) {
  if (!key) return std::nullopt;
  const std::optional<store::KeyUse> use = store.key_use(key->key, key->ttl_ms);
  if (!use) return std::nullopt;
  return replay(store, *use, *key);
}

}  // namespace floatarm::server::service
