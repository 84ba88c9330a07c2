#include "time_budget.hpp"

#include <algorithm>
#include <array>
#include <string_view>

#include "floatarm/core/simulated_time.hpp"
#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/service/service_error.hpp"

namespace floatarm::server::service {
namespace {

// The scenario fields the bound depends on (core/simulated_time.hpp).
constexpr std::array<std::string_view, 5> kTimeFields = {
    "movement_time_s", "servoing.movement_time_s", "servoing.max_servos", "control_period_s",
    "trajectory.max_movement_time_s"};

bool is_time_field(std::string_view path) {
  return std::find(kTimeFields.begin(), kTimeFields.end(), path) != kTimeFields.end();
}

[[noreturn]] void refuse(const std::string& field, const core::SpecError& e) {
  throw ServiceError(ErrorKind::Invalid,
                     field + ": " + e.message() + " (the server's --max-simulated-time-s)", field);
}

}  // namespace

void check_time_budget(const core::ScenarioSpec& spec, double budget_s) {
  try {
    core::check_simulated_time(spec, budget_s);
  } catch (const core::SpecError& e) {
    refuse(e.field(), e);
  }
}

void check_time_budget(const study::SweepGrid& grid, double budget_s, const std::string& prefix) {
  if (grid.size() == 0) return;
  const std::vector<study::FieldAxis>& axes = grid.spec().axes.fields;
  const bool varies = std::any_of(axes.begin(), axes.end(),
                                  [](const study::FieldAxis& a) { return is_time_field(a.path); });
  // Without a time field on an axis every point takes the base's time: one check.
  const std::uint64_t points = varies ? grid.size() : 1;
  const std::string place = prefix.empty() ? "" : prefix + ".";
  for (std::uint64_t i = 0; i < points; ++i) {
    try {
      core::check_simulated_time(grid.scenario(i), budget_s);
    } catch (const core::SpecError& e) {
      for (std::size_t k = axes.size(); k-- > 0;) {  // the last axis setting it wins
        if (axes[k].path == e.field()) {
          refuse(place + "axes.fields[" + std::to_string(k) + "]", e);
        }
      }
      refuse(place + "base." + e.field(), e);
    }
  }
}

}  // namespace floatarm::server::service
