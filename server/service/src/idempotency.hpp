#pragma once
// Submissions under an Idempotency-Key (docs/api.md, "Idempotent
// submissions"): the header's value checked, the key a submission stores, and
// the earlier use of a key turned into its 202 again, or refused when the key
// was used for another request.
#include <optional>
#include <string_view>

#include "floatarm/server/codec/resources.hpp"
#include "floatarm/server/store/store.hpp"

namespace floatarm::server::service {

inline constexpr std::string_view kIdempotencyKeyHeader = "Idempotency-Key";

// Nothing without a key. `kind` is the collection ("jobs", "sweeps",
// "studies"); the body is hashed. A key that is not 1 to 255 visible ASCII
// characters is Malformed, naming the header.
std::optional<store::IdempotencyKey> request_key(std::optional<std::string_view> key,
                                                 std::string_view kind, std::string_view body,
                                                 store::TimeMs ttl_ms);

// The submission `use` made, replayed for a request under the same key: the
// same resource, marked replayed. Invalid, naming the header, when `use` was
// for another kind or another body.
codec::Submitted replay(store::Store& store, const store::KeyUse& use,
                        const store::IdempotencyKey& key);

// The replay of the key's earlier use, read before the body is decoded; none
// when there is no key or it is new.
std::optional<codec::Submitted> earlier_submission(store::Store& store,
                                                   const std::optional<store::IdempotencyKey>& key);

}  // namespace floatarm::server::service
