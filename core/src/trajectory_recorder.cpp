#include "trajectory_recorder.hpp"

#include <utility>

namespace floatarm::core::detail {

TrajectoryRecorder::TrajectoryRecorder(long every, std::size_t max_samples)
    : every_(every), capacity_(max_samples == 0 ? 0 : max_samples - 1), requested_every_(every) {}

void TrajectoryRecorder::add(ScenarioSample sample, long tick) {
  if (capacity_ > 0 && samples_.size() == capacity_) {
    drop_every_other();
    if (!due(tick)) return;  // an odd multiple of the old spacing
  }
  samples_.push_back(std::move(sample));
}

// Keeps samples 0, 2, 4, ... (ticks that are multiples of twice the spacing).
void TrajectoryRecorder::drop_every_other() {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < samples_.size(); i += 2) samples_[kept++] = std::move(samples_[i]);
  samples_.resize(kept);
  every_ *= 2;
}

std::size_t TrajectoryRecorder::requested_samples(long ticks) const {
  const long grid = ticks > 0 ? (ticks - 1) / requested_every_ + 1 : 0;  // ticks 0, e, 2e, ... < ticks
  return static_cast<std::size_t>(grid) + (has_last_ ? 1 : 0);
}

std::vector<ScenarioSample> TrajectoryRecorder::finish() {
  std::vector<ScenarioSample> out = std::move(samples_);
  if (has_last_) out.push_back(std::move(last_));
  return out;
}

}  // namespace floatarm::core::detail
