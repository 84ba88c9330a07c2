#include "floatarm/server/service/aggregates_cache.hpp"

#include <algorithm>

#include "floatarm/server/codec/sweep_documents.hpp"

namespace floatarm::server::service {

AggregatesCache::Aggregated AggregatesCache::get(store::Store& store, SweepGrids& grids, const store::SweepRow& sweep) {
  const std::uint64_t finished = sweep.counts.succeeded + sweep.counts.failed;
  const auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(mutex_);
    if (const auto it = entries_.find(sweep.id); it != entries_.end()) {
      const Entry& e = it->second;
      const auto refresh = std::max<std::chrono::steady_clock::duration>(
          kRefresh, kRefreshPerComputeTime * e.took);
      if (e.finished == finished || (!store::is_final(sweep.state) && now - e.computed < refresh)) {
        return e.aggregated;
      }
    }
  }
  const auto grid = grids.get(sweep.id, sweep.spec_json);
  std::vector<study::PointResult> points;
  points.reserve(finished);
  store.visit_finished_points(
      sweep.id, [&](const store::PointRow& row) { points.push_back(codec::point_result(*grid, row)); });
  const Aggregated aggregated{
      std::make_shared<const study::SweepAggregates>(study::aggregate(*grid, points)), points.size()};
  std::lock_guard lock(mutex_);
  if (entries_.size() >= kCapacity && !entries_.contains(sweep.id)) entries_.erase(entries_.begin());
  entries_[sweep.id] = Entry{points.size(), now, std::chrono::steady_clock::now() - now, aggregated};
  return aggregated;
}

}  // namespace floatarm::server::service
