// `floatarm run`: one scenario of the paper's method, with a readable summary.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>

#include "commands.hpp"
#include "errors.hpp"
#include "floatarm/core/robot_model.hpp"
#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/server/codec/json_scenario.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "input_output.hpp"

namespace floatarm::server::cli {
namespace {

std::string schedule_name(const core::UpdateSchedule& schedule) {
  char text[128];
  if (std::holds_alternative<core::NoUpdates>(schedule)) return "no updates";
  if (const auto* s = std::get_if<core::SingleUpdate>(&schedule)) {
    std::snprintf(text, sizeof text, "one update at %g %%", s->at_percent);
  } else if (const auto* f = std::get_if<core::FixedUpdates>(&schedule)) {
    std::snprintf(text, sizeof text, "every %g %% from %g %% to %g %%", f->every_percent, f->start_percent,
                  f->until_percent);
  } else if (const auto* e = std::get_if<core::ExplicitUpdates>(&schedule)) {
    std::snprintf(text, sizeof text, "%zu updates at given instants", e->at_percent.size());
  } else {
    return "the paper's heuristic (eqs 43-50)";
  }
  return text;
}

std::string summary(const core::ScenarioSpec& spec, const core::ScenarioResult& r) {
  const core::RobotModel model(spec.model);
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "scenario: R_M = %.3g, target (%.1f, %.1f, %.1f) cm, %s\n", model.mass_ratio(),
                100 * spec.target_m.x(), 100 * spec.target_m.y(), 100 * spec.target_m.z(),
                schedule_name(spec.schedule).c_str());
  out << line;
  out << "termination: " << core::to_string(r.termination) << " in movement " << r.termination_movement + 1
      << " (" << r.servos() << (r.servos() == 1 ? " servo" : " servos") << ")";
  if (!r.message.empty()) out << ": " << r.message;
  out << "\n\n  movement   duration  updates  EOC  error after\n";
  for (const core::MovementResult& m : r.movements) {
    char error[32] = "- (stopped)";
    if (m.completed) std::snprintf(error, sizeof error, "%.2f cm", 100 * m.error_m);
    const std::string name = m.index == 0 ? "1 (first)" : std::to_string(m.index + 1) + " (servo)";
    std::snprintf(line, sizeof line, "  %-9s %7.1f s  %7zu  %-3s  %s\n", name.c_str(), m.duration_s,
                  m.update_times_s.size(), m.eoc ? "yes" : "no", error);
    out << line;
  }
  out << "\nACC_e  ";
  const std::vector<double> errors = r.errors_cm();
  for (std::size_t i = 0; i < errors.size(); ++i) {
    std::snprintf(line, sizeof line, "%s%.3g", i ? ":" : "", errors[i]);
    out << line;
  }
  std::snprintf(line, sizeof line,
                " cm (final %.3g cm)\nEN_j   %.1f J\nNUM_u  %d\nDIST_b base moved %.1f cm (max %.1f cm), "
                "turned %.2f deg (max %.2f deg); peak accelerations %.3g m/s^2, %.3g rad/s^2\n",
                100 * r.final_error_m, r.energy_J, r.num_updates, 100 * r.base.final_displacement_m,
                100 * r.base.max_displacement_m, r.base.final_rotation_rad * 180 / std::numbers::pi,
                r.base.max_rotation_rad * 180 / std::numbers::pi, r.base.peak_linear_acceleration_m_s2,
                r.base.peak_angular_acceleration_rad_s2);
  out << line;
  return out.str();
}

int run(const ParsedArguments& args) {
  core::ScenarioSpec spec = codec::scenario_from_json(read_json(args.positionals()[0]));
  const std::optional<std::string> trajectory_file = args.value("--trajectory");
  if (trajectory_file) spec.record.trajectory = true;
  const core::ScenarioResult result = core::run_scenario(spec);
  if (trajectory_file) {
    std::ostringstream csv;
    codec::write_scenario_trajectory_csv(csv, spec, result);
    write_text(trajectory_file, csv.str());
  }
  const std::string text = args.flag("--json")
                               ? codec::format_json(codec::scenario_result_to_json(result, spec.record.trajectory &&
                                                                                               !trajectory_file))
                               : summary(spec, result);
  write_text(args.value("--output"), text);
  return result.termination == core::Termination::NumericalFailure ? kExitFailure : kExitOk;
}

constexpr OptionSpec kOptions[] = {
    {"--json", "", "print the full result as JSON instead of the summary"},
    {"--trajectory", "FILE", "write the sampled trajectory to FILE as CSV"},
    {"--output", "FILE", "write the summary or JSON to FILE instead of standard output"},
};

}  // namespace

const Command& run_command() {
  static const Command command{
      "run",
      "run one scenario of the paper's method (updates, EOC, servoing) and print its indices",
      "run [--json] [--trajectory FILE] [--output FILE] <scenario.json>",
      "Reads a scenario (docs/scenario.md; every field has the paper's default, so {} is the\n"
      "paper's default case; \"-\" reads standard input), simulates the first movement with\n"
      "inverse-kinematics updates, then endpoint servoing until the tolerance, and prints the\n"
      "termination, the error after each movement (ACC_e), EN_j, NUM_u and DIST_b.\n"
      "Exit code 0 for any run that completed (reached, max_servos, unreachable, joint_limit),\n"
      "1 for a numerical failure, 2 for bad input.",
      kOptions,
      1,
      run};
  return command;
}

}  // namespace floatarm::server::cli
