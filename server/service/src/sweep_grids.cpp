#include "floatarm/server/service/sweep_grids.hpp"

#include "floatarm/server/codec/sweep_documents.hpp"

namespace floatarm::server::service {

std::shared_ptr<const study::SweepGrid> SweepGrids::get(std::int64_t sweep_id, const std::string& spec_json) {
  {
    std::lock_guard lock(mutex_);
    if (const auto it = grids_.find(sweep_id); it != grids_.end()) return it->second;
  }
  auto grid = std::make_shared<const study::SweepGrid>(codec::decode_sweep(spec_json));
  std::lock_guard lock(mutex_);
  if (grids_.size() >= kCapacity) grids_.erase(grids_.begin());  // the oldest sweep id
  grids_.emplace(sweep_id, grid);
  return grid;
}

}  // namespace floatarm::server::service
