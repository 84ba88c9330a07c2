#pragma once
// A list of unrelated scenarios run on the sweep runner's pool (run_sweep), for
// work that is not one grid: the paper reproduction. A sweep's points differ
// only along its axes, so the scenarios are grouped: those that differ only in
// target_m, schedule and the numeric fields of field_registry.hpp share one
// zipped sweep (targets, schedules and the fields that vary as axes); the
// groups run one after another, each on every core.
//
// Each result is core::run_scenario of its scenario, bit for bit: every point
// is a pure function of its scenario, and each point's scenario is checked to
// be the one asked for (canonical_bytes) before anything runs.

#include <cstdint>
#include <functional>
#include <vector>

#include "floatarm/core/scenario.hpp"
#include "floatarm/core/scenario_result.hpp"

namespace floatarm::study {

struct ScenarioBatchOptions {
  unsigned threads = 0;  // sweep workers; 0 = one per core
  // (done, total) after every scenario, from the calling thread.
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;
};

// The results in the order of `scenarios`. An invalid scenario (checked before
// anything runs), or one whose run throws, stops the batch with a
// std::runtime_error naming its index and the error.
std::vector<core::ScenarioResult> run_scenarios(const std::vector<core::ScenarioSpec>& scenarios,
                                                const ScenarioBatchOptions& options = {});

}  // namespace floatarm::study
