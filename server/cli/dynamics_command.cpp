// `floatarm dynamics`: M(q) v̇ + N(q, v) = τ evaluated at the given states.

#include <iostream>
#include <string>

#include "commands.hpp"
#include "errors.hpp"
#include "floatarm/core/dynamics.hpp"
#include "floatarm/core/kinematics.hpp"
#include "floatarm/server/codec/json_dynamics.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "input_output.hpp"

namespace floatarm::server::cli {
namespace {

codec::StateDynamics evaluate(const core::RobotModel& model, core::Workspace& ws,
                              const codec::State& state, bool with_mass_matrix) {
  codec::StateDynamics result;
  result.acceleration = core::forward_dynamics(model, ws, state.q, state.v, state.joint_torque);
  result.bias = core::bias_forces(model, ws, state.q, state.v);
  if (with_mass_matrix) result.mass_matrix = core::mass_matrix(model, ws, state.q);
  result.kinetic_energy_J = core::kinetic_energy(model, ws, state.q, state.v);
  result.momentum = core::momentum(model, ws, state.q, state.v);
  result.center_of_mass_m = core::center_of_mass(model, state.q);
  result.end_effector_m = core::end_effector_position(model, state.q);
  return result;
}

int run(const ParsedArguments& args) {
  const codec::DynamicsInput input =
      codec::dynamics_input_from_json(read_json(args.positionals()[0]));
  const core::RobotModel& model = input.model.model;
  core::Workspace ws(model);
  std::vector<codec::StateDynamics> results;
  int failed = -1;  // first state whose accelerations are not finite
  for (std::size_t i = 0; i < input.states.size(); ++i) {
    results.push_back(evaluate(model, ws, input.states[i], args.flag("--mass-matrix")));
    if (failed < 0 && !results.back().acceleration.allFinite()) failed = static_cast<int>(i);
  }
  write_text(args.value("--output"),
             codec::format_json(codec::dynamics_output_to_json(model, results)));
  if (failed >= 0) {
    // The output is written; the exit code says a state could not be evaluated.
    std::cerr << "error: numerical failure: states[" << failed
              << "]: the accelerations are not finite (overflow or a singular mass matrix)\n";
    return kExitFailure;
  }
  return kExitOk;
}

constexpr OptionSpec kOptions[] = {
    {"--mass-matrix", "", "also print the mass matrix M(q) (nv x nv) of each state"},
    {"--output", "FILE", "write the result to FILE instead of standard output"},
};

}  // namespace

const Command& dynamics_command() {
  static const Command command{
      "dynamics",
      "evaluate the free-floating dynamics (v̇, N, energy, momentum) at given states",
      "dynamics [--mass-matrix] [--output FILE] <input.json>",
      "Reads {\"model\": {...}, \"states\": [{\"q\": [...], \"v\": [...], \"joint_torque\": "
      "[...]}]}\n"
      "(docs/model-format.md, docs/cli.md; \"-\" reads standard input) and prints, for each\n"
      "state, the accelerations v̇ (nv), the bias forces N(q, v) (nv), the kinetic energy (J),\n"
      "the total momentum (linear kg·m/s, angular kg·m²/s about the inertial origin), the\n"
      "system centre of mass and the end-effector position (m, inertial frame) as JSON.",
      kOptions,
      1,
      run};
  return command;
}

}  // namespace floatarm::server::cli
