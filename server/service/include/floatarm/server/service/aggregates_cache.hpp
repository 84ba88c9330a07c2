#pragma once
// A sweep's aggregates (study::aggregate over the stored points) for
// GET /sweeps/{id}, computed once for good when the sweep has ended and, while
// it runs, again only when the last computation is older than a second and
// than ten times its own duration: reading and decoding the stored results
// of a 100 000-point sweep takes about 2 s (18 µs a point, BM_DecodeFinishedPoints
// in bench/store_bench.cpp), so a dashboard polling it keeps one core at most
// a tenth busy instead of all of it. Thread-safe.

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>

#include <memory>

#include "floatarm/server/service/sweep_grids.hpp"
#include "floatarm/server/store/store.hpp"
#include "floatarm/study/aggregates.hpp"

namespace floatarm::server::service {

class AggregatesCache {
 public:
  struct Aggregated {
    std::shared_ptr<const study::SweepAggregates> aggregates;
    std::uint64_t points = 0;  // finished points aggregated
  };
  Aggregated get(store::Store& store, SweepGrids& grids, const store::SweepRow& sweep);

 private:
  struct Entry {
    std::uint64_t finished = 0;
    std::chrono::steady_clock::time_point computed;
    std::chrono::steady_clock::duration took{};  // how long the computation took
    Aggregated aggregated;
  };
  static constexpr std::size_t kCapacity = 64;
  static constexpr std::chrono::milliseconds kRefresh{1000};
  static constexpr int kRefreshPerComputeTime = 10;

  std::mutex mutex_;
  std::map<std::int64_t, Entry> entries_;
};

}  // namespace floatarm::server::service
