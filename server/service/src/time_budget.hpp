#pragma once
// The server's budget of simulated time per scenario (ServiceLimits::
// max_simulated_time_s) at submission: a job, or a sweep or study any of whose
// scenarios can take longer (core::check_simulated_time), is refused before it
// is queued, a 422 naming the field of the document the user wrote.

#include <string>

#include "floatarm/core/scenario.hpp"
#include "floatarm/study/sweep_grid.hpp"

namespace floatarm::server::service {

// Throws ServiceError(Invalid) with the field (`servoing.max_servos`).
void check_time_budget(const core::ScenarioSpec& spec, double budget_s);

// Every point of the grid. `prefix` places the sweep in its document
// ("training" in a study); the field is `base.<path>` when the base sets it,
// `axes.fields[k]` when an axis does.
void check_time_budget(const study::SweepGrid& grid, double budget_s, const std::string& prefix = "");

}  // namespace floatarm::server::service
