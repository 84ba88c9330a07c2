#pragma once
// How a movement ends when it does not simply run to its end: the run's termination reason
// and a message for the user (scenario_result.hpp).

#include <string>

#include "floatarm/core/scenario_result.hpp"

namespace floatarm::core::detail {

struct Stop {
  Termination reason;
  std::string message;
};

}  // namespace floatarm::core::detail
