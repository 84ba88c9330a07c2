#pragma once
// The schedule bound's means per mass-ratio group, over the scenarios where
// every compared set's first movement ran to its end (schedule_bound.hpp).

#include <vector>

#include "floatarm/study/schedule_bound.hpp"

namespace floatarm::study::detail {

std::vector<MassRatioBound> summarise(const ScheduleBoundSpec& spec, const std::vector<ScenarioBound>& scenarios);

}  // namespace floatarm::study::detail
