// `floatarm simulate`: an open-loop torque profile applied to the free-floating system.

#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "errors.hpp"
#include "floatarm/core/open_loop.hpp"
#include "floatarm/server/codec/csv.hpp"
#include "floatarm/server/codec/json_open_loop.hpp"
#include "floatarm/server/codec/json_results.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "input_output.hpp"

namespace floatarm::server::cli {
namespace {

int run(const ParsedArguments& args) {
  if (args.flag("--csv") && args.flag("--json"))
    throw UsageError("--csv and --json exclude each other");
  const codec::OpenLoopInput input =
      codec::open_loop_input_from_json(read_json(args.positionals()[0]));
  const core::RobotModel& model = input.model.model;
  const core::OpenLoopResult result = core::simulate_open_loop(model, input.spec);
  std::string text;
  if (args.flag("--csv")) {
    std::ostringstream csv;
    codec::write_trajectory_csv(csv, model, result.samples);
    text = csv.str();
  } else {
    text = codec::format_json(codec::open_loop_result_to_json(model, result));
  }
  write_text(args.value("--output"), text);
  if (result.status != core::SimulationStatus::Completed) {
    // The samples up to the failure are written; the exit code says the run did not complete.
    std::cerr << "error: numerical failure: " << result.message << '\n';
    return kExitFailure;
  }
  return kExitOk;
}

constexpr OptionSpec kOptions[] = {
    {"--json", "", "print the result as JSON (the default)"},
    {"--csv", "", "print the samples as CSV, one header row with units"},
    {"--output", "FILE", "write the result to FILE instead of standard output"},
};

}  // namespace

const Command& simulate_command() {
  static const Command command{
      "simulate",
      "apply an open-loop joint-torque profile and print the sampled trajectory",
      "simulate [--json | --csv] [--output FILE] <input.json>",
      "Reads {\"model\": {...}, \"q0\", \"v0\", \"torque_profile\": [{\"time_s\", \"torque\"}],\n"
      "\"duration_s\", \"control_period_s\", \"integrator\", \"sample_every\"} (docs/cli.md;\n"
      "\"-\" reads standard input), integrates the free-floating dynamics with the torques held\n"
      "over each control period, and prints every sample: time, q, v, torque, end-effector,\n"
      "centre of mass, momentum, kinetic energy and joint work.",
      kOptions,
      1,
      run};
  return command;
}

}  // namespace floatarm::server::cli
