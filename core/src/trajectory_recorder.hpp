#pragma once
// The sampled trajectory of a run (RecordSpec), bounded while the run goes on.
//
// Samples are taken every `every` control periods of the run (counted across
// movements, so they are evenly spaced in time), and the run's last state is
// always kept. With a cap of C samples, when the evenly spaced ones fill C − 1
// places every other one is dropped and the spacing doubles: the samples kept
// are still evenly spaced, start at t = 0, and never more than C are held, so a
// run's memory does not grow with its length (about 240 B per sample).

#include <cstddef>
#include <vector>

#include "floatarm/core/scenario_result.hpp"

namespace floatarm::core::detail {

class TrajectoryRecorder {
 public:
  // every >= 1 control periods; max_samples 0 = no cap, else >= 2.
  TrajectoryRecorder(long every, std::size_t max_samples);

  // Whether the control period `tick` of the run (0 = its first) is sampled.
  bool due(long tick) const { return tick % every_ == 0; }
  // The sample of the due tick `tick`.
  void add(ScenarioSample sample, long tick);
  // The state at the end of the latest movement: the run's last sample unless
  // another movement follows.
  void set_last(ScenarioSample sample) { last_ = std::move(sample); has_last_ = true; }

  // The samples in time order, the last state at the end.
  std::vector<ScenarioSample> finish();
  // How many samples the run took at the requested spacing, before any was
  // dropped, after `ticks` control periods (the last state included).
  std::size_t requested_samples(long ticks) const;

 private:
  void drop_every_other();

  long every_;
  std::size_t capacity_;  // evenly spaced samples held at most (0 = no cap)
  std::vector<ScenarioSample> samples_;
  ScenarioSample last_;
  bool has_last_ = false;
  long requested_every_;
};

}  // namespace floatarm::core::detail
