#pragma once
// Sweep grids decoded once per sweep, not once per point: the stored spec is
// parsed the first time a sweep's point is claimed or queried. Thread-safe.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "floatarm/study/sweep_grid.hpp"

namespace floatarm::server::service {

class SweepGrids {
 public:
  // Throws what decoding throws (a stored spec is valid, so only on corruption).
  std::shared_ptr<const study::SweepGrid> get(std::int64_t sweep_id, const std::string& spec_json);

 private:
  static constexpr std::size_t kCapacity = 64;  // grids hold axes, not points: small
  std::mutex mutex_;
  std::map<std::int64_t, std::shared_ptr<const study::SweepGrid>> grids_;
};

}  // namespace floatarm::server::service
