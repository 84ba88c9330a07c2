#pragma once
// A sweep's aggregates (study::aggregate over the stored points) for
// GET /sweeps/{id}, computed at most once per second while the sweep runs and
// once for good when it has ended, so a dashboard polling a 100 000-point
// sweep does not re-aggregate it on every request. Thread-safe.

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>

#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/service/sweep_grids.hpp"
#include "floatarm/server/store/store.hpp"

namespace floatarm::server::service {

class AggregatesCache {
 public:
  // {"points": finished points aggregated, ...codec::aggregates_to_json}
  codec::Json get(store::Store& store, SweepGrids& grids, const store::SweepRow& sweep);

 private:
  struct Entry {
    std::uint64_t finished = 0;
    std::chrono::steady_clock::time_point computed;
    codec::Json aggregates;
  };
  static constexpr std::size_t kCapacity = 64;
  static constexpr std::chrono::milliseconds kRefresh{1000};

  std::mutex mutex_;
  std::map<std::int64_t, Entry> entries_;
};

}  // namespace floatarm::server::service
